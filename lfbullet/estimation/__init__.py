"""lfbullet.estimation."""
