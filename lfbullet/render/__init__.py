"""lfbullet.render."""
