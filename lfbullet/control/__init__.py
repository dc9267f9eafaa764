"""lfbullet.control."""
