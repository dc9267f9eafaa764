"""lfbullet.sim."""
