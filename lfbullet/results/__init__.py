"""A run's results document (results.json, trajectory.csv) and :func:`run`, one world to it."""
