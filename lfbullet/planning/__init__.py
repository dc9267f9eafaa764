"""lfbullet.planning."""
