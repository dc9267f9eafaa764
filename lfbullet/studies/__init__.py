"""lfbullet.studies."""
