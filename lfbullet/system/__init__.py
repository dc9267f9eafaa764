"""Process and file services every layer may use: bounded file reads and atomic writes, the
bundled data folders, output-folder locks, progress lines, quiet C output and parallel evaluation
of many independent simulations."""
