"""lfbullet: leader-follower and swarm robotics in pybullet with on-board-style controllers."""

__version__ = "0.1.0"
