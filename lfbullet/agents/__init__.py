"""On-board stacks that world files name in their ``agents`` block."""
