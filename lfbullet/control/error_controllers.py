"""A stack's error controller, chosen by name, and the rates it gives for an (e_d, e_θ) error."""

from __future__ import annotations

import numpy as np

from lfbullet.control.formation import ErrorController, ProportionalController
from lfbullet.control.fuzzy import FuzzyConfig, FuzzyController


def error_controller(
    controller: str, gains: ProportionalController, fuzzy: FuzzyConfig
) -> ErrorController:
    """``proportional`` (``gains``) or ``fuzzy`` (a Mamdani controller of ``fuzzy``)."""
    if controller == "fuzzy":
        return FuzzyController(fuzzy)
    if controller == "proportional":
        return gains
    raise ValueError(f"controller must be proportional or fuzzy, got {controller!r}")


def rates(controller: ErrorController, e_d: float, e_theta: float) -> tuple[float, float]:
    """One (e_d, e_θ) through an array controller, as two floats."""
    u_d, u_theta = controller(np.array([e_d]), np.array([e_theta]))
    return float(np.ravel(u_d)[0]), float(np.ravel(u_theta)[0])
