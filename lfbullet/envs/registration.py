"""Registering ``lfbullet/World-v0`` with Gymnasium: by entry-point string, so registering costs
an import of gymnasium and nothing of lfbullet.envs (imported by the first make)."""

from __future__ import annotations

import gymnasium

ENV_ID = "lfbullet/World-v0"
ENTRY_POINT = "lfbullet.envs.gym_env:WorldEnv"


def register_envs() -> None:
    """Register ``lfbullet/World-v0`` with Gymnasium (idempotent)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point=ENTRY_POINT)
