"""PSO variants as small strategy objects over the one swarm core (docs/algorithms.md §1–2).

Every variant reduces to the same vectorised update

    v ← a·v + b1·r1·(p − x) + b2·r2·(g − x)

so a variant only says how (a, b1, b2) depend on the schedule position s = t/T ∈ [0, 1], whether
r1, r2 are U(0, 1) or |N(0, 1)|, how large the velocity clamp is, and whether (and how) part of
the swarm is re-initialised. The core in :mod:`lfbullet.pso.swarm` does the arithmetic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Literal, Protocol


@dataclass(frozen=True, slots=True)
class Reinit:
    """Re-initialisation of a fraction of the swarm, never its best particle (docs/algorithms.md
    §1.3).

    Triggered when the best value has not improved by more than ``tol`` (relative) for
    ``stagnation_iters`` iterations (trigger 1), and, if ``on_change``, when re-evaluating the
    best position gives a value that differs by more than ``change_tol`` (relative) from the
    stored one (trigger 4; costs one extra evaluation per iteration).
    """

    fraction: float = 0.3
    stagnation_iters: int = 15
    tol: float = 1e-12
    on_change: bool = True
    change_tol: float = 1e-9

    def __post_init__(self) -> None:
        if not 0.0 < self.fraction <= 1.0:
            raise ValueError(f"Reinit.fraction must be in (0, 1], got {self.fraction}")
        if self.stagnation_iters < 1:
            raise ValueError("Reinit.stagnation_iters must be >= 1")


class Variant(Protocol):
    """What the swarm core needs from a variant."""

    @property
    def gaussian(self) -> bool: ...

    @property
    def vmax_frac(self) -> float | None: ...

    @property
    def reinit(self) -> Reinit | None: ...

    time_varying: ClassVar[bool]
    """False when coefficients() does not depend on s (the core then computes it once)."""

    def coefficients(self, s: float) -> tuple[float, float, float]:
        """(a, b1, b2) of the update at schedule position s = t/T in [0, 1]."""
        ...


@dataclass(frozen=True, slots=True)
class OPSO:
    """Kennedy & Eberhart 1995: w = 1, c1 = c2 = 2, velocity clamped to vmax_frac of the range."""

    c1: float = 2.0
    c2: float = 2.0
    vmax_frac: float | None = 0.2
    gaussian: bool = False
    reinit: Reinit | None = None
    time_varying: ClassVar[bool] = False

    def coefficients(self, s: float) -> tuple[float, float, float]:
        return 1.0, self.c1, self.c2


@dataclass(frozen=True, slots=True)
class GPSO:
    """Krohling 2004 Gaussian swarm: v = |N(0,1)|(p − x) + |N(0,1)|(g − x); no w, c or vmax."""

    vmax_frac: float | None = None
    gaussian: bool = True
    reinit: Reinit | None = None
    time_varying: ClassVar[bool] = False

    def coefficients(self, s: float) -> tuple[float, float, float]:
        return 0.0, 1.0, 1.0


def inertia_weight(
    s: float,
    w_max: float = 0.9,
    w_min: float = 0.4,
    schedule: Literal["linear", "nonlinear"] = "linear",
    exponent: float = 1.2,
) -> float:
    """Dynamic inertia weight (docs/algorithms.md §1.2 eq 21) at s = t/T: w_max at 0, w_min at 1.

    ``linear`` is Shi & Eberhart 1999; ``nonlinear`` is Chatterjee & Siarry 2006,
    w_min + (w_max − w_min)(1 − s)^exponent.
    """
    if schedule == "linear":
        return w_max - (w_max - w_min) * s
    if schedule == "nonlinear":
        return w_min + (w_max - w_min) * (1.0 - s) ** exponent
    raise ValueError(f"unknown inertia schedule {schedule!r}")


@dataclass(frozen=True, slots=True)
class DPSO:
    """Dynamic PSO (Tutuko et al. 2019 eqs 19–22 as reconstructed in docs/algorithms.md §1.2–1.3).

    Inertia w_max → w_min, TVAC learning factors c1 c1i → c1f (cognitive decreasing) and
    c2 c2i → c2f (social increasing), velocity clamp, and re-initialisation on stagnation or a
    detected change of the fitness landscape.
    """

    w_max: float = 0.9
    w_min: float = 0.4
    schedule: Literal["linear", "nonlinear"] = "linear"
    exponent: float = 1.2
    c1i: float = 2.5
    c1f: float = 0.5
    c2i: float = 0.5
    c2f: float = 2.5
    vmax_frac: float | None = 0.2
    gaussian: bool = False
    reinit: Reinit | None = Reinit()
    time_varying: ClassVar[bool] = True

    def learning_factors(self, s: float) -> tuple[float, float]:
        """TVAC (Ratnaweera 2004, ALGORITHMS eq 22) at s = t/T."""
        return self.c1i + (self.c1f - self.c1i) * s, self.c2i + (self.c2f - self.c2i) * s

    def coefficients(self, s: float) -> tuple[float, float, float]:
        c1, c2 = self.learning_factors(s)
        w = inertia_weight(s, self.w_max, self.w_min, self.schedule, self.exponent)
        return w, c1, c2


@dataclass(frozen=True, slots=True)
class GaussianInertia:
    """Gaussian PSO with inertia: v ← w(s)·v + |N(0,1)|(p − x) + |N(0,1)|(g − x), |v| ≤ vmax.

    Shi & Eberhart's (1998, 1999) inertia-weight update with w falling linearly from ``w_max``
    to ``w_min`` over the schedule, and Krohling's (2004) absolute standard-normal draws in place
    of c·U(0, 1) (no c1, c2). This is the Gaussian variant Tutuko et al. 2019 describes ("the
    inertial
    functions adjust the cognition and social components"); unlike Krohling's inertia-free
    form its velocity memory keeps a swarm moving when p = g = x. Not Secrest & Lamont's (2003)
    Gaussian PSO, whose exact step distribution we could not check.
    """

    w_max: float = 0.9
    w_min: float = 0.4
    vmax_frac: float | None = 0.2
    gaussian: bool = True
    reinit: Reinit | None = None
    time_varying: ClassVar[bool] = True

    def coefficients(self, s: float) -> tuple[float, float, float]:
        return inertia_weight(s, self.w_max, self.w_min), 1.0, 1.0


def constriction_factor(c1: float, c2: float, kappa: float = 1.0) -> float:
    """Clerc & Kennedy 2002: χ = 2κ / |2 − φ − sqrt(φ² − 4φ)|, φ = c1 + c2 > 4."""
    phi = c1 + c2
    if phi <= 4.0:
        raise ValueError(f"constriction needs c1 + c2 > 4, got {phi}")
    return 2.0 * kappa / abs(2.0 - phi - math.sqrt(phi * phi - 4.0 * phi))


@dataclass(frozen=True, slots=True)
class Constriction:
    """Clerc–Kennedy constriction, v ← χ[v + c1 r1 (p − x) + c2 r2 (g − x)] (docs/algorithms.md
    §2.3).

    ``k_on_old_velocity_only`` is the literal Li & Chen 2005 reading v ← K·v + c1 r1 (p − x) + …,
    which is not the stable Clerc setting; it is kept as an option to reproduce the paper.
    Use it with ``topology="ring"`` on the swarm for Li & Chen 2005.
    """

    c1: float = 2.05
    c2: float = 2.05
    kappa: float = 1.0
    k_on_old_velocity_only: bool = False
    vmax_frac: float | None = 0.5
    gaussian: bool = False
    reinit: Reinit | None = None
    time_varying: ClassVar[bool] = False

    @property
    def chi(self) -> float:
        return constriction_factor(self.c1, self.c2, self.kappa)

    def coefficients(self, s: float) -> tuple[float, float, float]:
        chi = self.chi
        if self.k_on_old_velocity_only:
            return chi, self.c1, self.c2
        return chi, chi * self.c1, chi * self.c2


VARIANTS: dict[str, type] = {
    "opso": OPSO,
    "gpso": GPSO,
    "gpso_inertia": GaussianInertia,
    "dpso": DPSO,
    "constriction": Constriction,
}
"""Variant classes by the names world files and scripts use."""
