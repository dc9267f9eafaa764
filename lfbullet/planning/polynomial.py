"""Fifth-order polynomial path planning with PSO (Li & Chen 2005;
docs/algorithms.md §6).

The path lives in a frame whose x axis runs from the start (x = 0) to the goal (x = L):
P(x) = a5 x⁵ + a4 x⁴ + a3 x³ + a2 x², and P(0) = P(L) = P'(0) = P'(L) = 0 leave a5 and a3 free
(a4 = −(3L²a5 + a3)/(2L), a2 = L(L²a5 − a3)/2). Equivalently P(x) = x²(x − L)²(a5 x + β) with
β = (L²a5 − a3)/(2L), the form used for evaluation so the boundary conditions hold exactly.
A particle is [a5, a3] with the cross points solved as perpendicular feet (default) or the
paper's [a5, a3, cross-point x per obstacle]; the fitness (§6.2) is vectorised over particles.
:func:`waypoints` maps a path to world coordinates for a path-following stack.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from lfbullet.pso.swarm import Swarm
from lfbullet.pso.variants import Constriction, Variant

PAPER_A5, PAPER_A3 = 0.0380, 1.2917
"""Li & Chen's published coefficients (Li & Chen 2005, Fig. 2)."""


def _beta(a5: np.ndarray, a3: np.ndarray, length: float) -> np.ndarray:
    return (length * length * a5 - a3) / (2.0 * length)


def path_y(a5, a3, length: float, x) -> np.ndarray:
    """P(x) for broadcastable a5, a3, x (factored form: exact zeros at 0 and L)."""
    return x * x * (x - length) ** 2 * (a5 * x + _beta(a5, a3, length))


def path_slope(a5, a3, length: float, x) -> np.ndarray:
    """P'(x) for broadcastable a5, a3, x."""
    u = x * (x - length)
    return 2.0 * u * (2.0 * x - length) * (a5 * x + _beta(a5, a3, length)) + u * u * a5


def path_curvature(a5, a3, length: float, x) -> np.ndarray:
    """P''(x) for broadcastable a5, a3, x (used by the cross-point Newton step)."""
    u, du = x * (x - length), 2.0 * x - length
    return 2.0 * (du * du + 2.0 * u) * (a5 * x + _beta(a5, a3, length)) + 4.0 * u * du * a5


def path_energy(a5, a3, length: float) -> np.ndarray:
    """F_path = ∫₀ᴸ P(x)² dx in closed form: L⁹(A²/2310 + Aβ/630 + β²/630), A = a5·L."""
    a, b = a5 * length, _beta(a5, a3, length)
    return length**9 * (a * a / 2310.0 + a * b / 630.0 + b * b / 630.0)


@dataclass(frozen=True, slots=True)
class PolynomialPath:
    """A boundary-condition-consistent quintic from (0, 0) to (length, 0) in the path frame."""

    a5: float
    a3: float
    length: float

    def coefficients(self) -> np.ndarray:
        """[a5, a4, a3, a2, a1, a0], highest power first (numpy.polyval order)."""
        L, a5, a3 = self.length, self.a5, self.a3
        return np.array([a5, -(3 * L * L * a5 + a3) / (2 * L), a3, L * (L * L * a5 - a3) / 2, 0, 0])

    def y(self, x) -> np.ndarray:
        return path_y(self.a5, self.a3, self.length, np.asarray(x, dtype=float))

    def slope(self, x) -> np.ndarray:
        return path_slope(self.a5, self.a3, self.length, np.asarray(x, dtype=float))

    def clearance(self, points: np.ndarray, samples: int = 4001) -> np.ndarray:
        """Minimum Euclidean distance (m) from each (M, 2) path-frame point to the curve."""
        x = np.linspace(0.0, self.length, samples)
        curve = np.stack([x, self.y(x)], axis=1)
        diff = np.asarray(points, dtype=float)[:, None, :] - curve[None, :, :]
        return np.sqrt((diff * diff).sum(axis=2)).min(axis=1)


@dataclass(frozen=True)
class LiChenProblem:
    """Fitness F = L1·F_path + L2·F_crosspoint + L3·F_obstacle over particles (docs/algorithms.md
    §6.2).

    ``obstacles`` are (M, 2) path-frame points. The cross-point residual vanishes when the
    obstacle–cross-point segment is normal to the path: ``product`` (o1 − c) + (o2 − P(c))P'(c)
    (default), ``cosine`` (the same over ρ·|(1, P')|) or the seed's ``ratio``
    1 + (o2 − P(c))/(o1 − c)·P'(c) (singular where c = o1). F_crosspoint = Σ|residual|^power.

    ``crosspoints`` says where the cross points come from:

    - ``foot`` (default): the particle is [a5, a3] and each cross point is the nearest point of
      the particle's path to its obstacle (the perpendicular foot, solved per particle by a
      grid search and safeguarded Newton steps), so the swarm searches only the two meaningful
      dimensions; F_crosspoint is then ~0 and the RECON squared form (power 2) is the default.
    - ``particle``: the paper's layout [a5, a3, cross-point x per obstacle], searched within
      ``cross_window`` of each obstacle's x. Default power 1 (an exact penalty): with power 2
      a cross point slid off its foot looks farther from its obstacle, the optimiser trades the
      residual against F_obstacle and lands ~20% below the paper's a5, a3. Even with power 1 the
      optimum sits where five kinks meet (three residuals, two active obstacle penalties) in a
      curved, narrow valley, and N = 20 particles collapse onto it slowly: 1 of 10 seeds meets
      the acceptance in 1200 iterations (see tests/unit/test_polynomial.py for ``foot``).
    """

    obstacles: np.ndarray
    length: float = 4.0
    rho_eff: float = 0.557
    mu: float = 1.0
    weights: tuple[float, float, float] = (1.0, 1.0, 1.0)
    crosspoint_form: Literal["product", "cosine", "ratio"] = "product"
    crosspoints: Literal["foot", "particle"] = "foot"
    a5_range: tuple[float, float] = (-1.0, 1.0)
    a3_range: tuple[float, float] = (-10.0, 10.0)
    cross_window: float = 1.0
    crosspoint_power: float | None = None
    """None: 2 with ``foot`` cross points, 1 with ``particle`` ones (see the class docstring)."""
    foot_samples: int = 65
    lower: np.ndarray = field(init=False, repr=False)
    upper: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.crosspoints not in ("foot", "particle"):
            raise ValueError(f"crosspoints must be 'foot' or 'particle', got {self.crosspoints!r}")
        obs = np.asarray(self.obstacles, dtype=float).reshape(-1, 2)
        object.__setattr__(self, "obstacles", obs)
        lo, hi = [self.a5_range[0], self.a3_range[0]], [self.a5_range[1], self.a3_range[1]]
        if self.crosspoints == "particle":
            lo += list(np.clip(obs[:, 0] - self.cross_window, 0.0, self.length))
            hi += list(np.clip(obs[:, 0] + self.cross_window, 0.0, self.length))
        object.__setattr__(self, "lower", np.array(lo))
        object.__setattr__(self, "upper", np.array(hi))
        if self.crosspoint_power is None:
            object.__setattr__(self, "crosspoint_power", 2.0 if self.crosspoints == "foot" else 1.0)

    @property
    def dims(self) -> int:
        return self.lower.size

    def crosspoints_of(self, X: np.ndarray) -> np.ndarray:
        """Cross-point x per particle and obstacle, (n, M), for particles X of shape (n, dims)."""
        if self.crosspoints == "particle":
            return X[:, 2:]
        return self.feet(X[:, 0], X[:, 1])

    def feet(self, a5: np.ndarray, a3: np.ndarray, newton_steps: int = 4) -> np.ndarray:
        """x of the nearest path point to each obstacle, (n, M), for (n,) a5 and a3.

        The best of ``foot_samples`` grid points, then Newton steps on d/dx ½ρ², each kept
        inside the grid cell either side (so it cannot jump to another branch).
        """
        L = self.length
        a5, a3 = np.asarray(a5, dtype=float)[:, None], np.asarray(a3, dtype=float)[:, None]
        grid = np.linspace(0.0, L, self.foot_samples)
        ox, oy = self.obstacles[:, 0], self.obstacles[:, 1]
        y = path_y(a5[:, :, None], a3[:, :, None], L, grid)  # (n, 1, G)
        d2 = (ox[:, None] - grid) ** 2 + (oy[:, None] - y) ** 2  # (n, M, G)
        c = grid[d2.argmin(axis=2)]
        h = L / (self.foot_samples - 1)
        lo, hi = np.maximum(c - h, 0.0), np.minimum(c + h, L)
        for _ in range(newton_steps):
            dy = oy - path_y(a5, a3, L, c)
            slope = path_slope(a5, a3, L, c)
            g = (c - ox) - dy * slope
            gp = 1.0 + slope * slope - dy * path_curvature(a5, a3, L, c)
            step = np.divide(g, gp, out=np.zeros_like(g), where=gp > 0.0)
            c = np.clip(c - step, lo, hi)
        return c

    def terms(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(F_path, F_crosspoint, F_obstacle), each (n,), for particles X of shape (n, dims)."""
        a5, a3, c = X[:, :1], X[:, 1:2], self.crosspoints_of(X)
        L = self.length
        dx = self.obstacles[:, 0] - c
        dy = self.obstacles[:, 1] - path_y(a5, a3, L, c)
        slope = path_slope(a5, a3, L, c)
        rho = np.sqrt(dx * dx + dy * dy)
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.crosspoint_form == "product":
                resid = dx + dy * slope
            elif self.crosspoint_form == "cosine":
                resid = (dx + dy * slope) / (rho * np.sqrt(1.0 + slope * slope))
            else:
                resid = 1.0 + dy / dx * slope
        with np.errstate(divide="ignore"):
            pen = np.where(rho <= self.rho_eff, self.mu * (1.0 / rho - 1.0 / self.rho_eff), 0.0)
        fc = (np.abs(resid) ** self.crosspoint_power).sum(axis=1)
        return path_energy(X[:, 0], X[:, 1], L), fc, pen.sum(axis=1)

    def __call__(self, X: np.ndarray) -> np.ndarray:
        fp, fc, fo = self.terms(X)
        w1, w2, w3 = self.weights
        return w1 * fp + w2 * fc + w3 * fo

    def particle(self, a5: float, a3: float) -> np.ndarray:
        """The (1, dims) particle for (a5, a3); with ``particle`` cross points, on the feet."""
        if self.crosspoints == "foot":
            return np.array([[a5, a3]], dtype=float)
        return np.c_[a5, a3, self.feet(np.array([a5]), np.array([a3]), newton_steps=20)]


LI_CHEN_OBSTACLES = np.array([[1.0, 0.25], [2.0, 0.5], [3.0, -0.3]])
"""Obstacle centres of Li & Chen 2005 (m), in the path frame with the goal at x = 4."""


def make_swarm(
    problem: LiChenProblem,
    rng: np.random.Generator,
    *,
    n_particles: int = 20,
    budget: int = 1200,
    variant: Variant | None = None,
    topology: Literal["global", "ring"] = "ring",
) -> Swarm:
    """Li & Chen 2005's optimiser: N = 20, constriction (χ = 0.7298, c1 = c2 = 2.05), ring."""
    return Swarm(
        variant if variant is not None else Constriction(),
        problem.lower,
        problem.upper,
        n_particles,
        rng,
        budget=budget,
        topology=topology,
        fitness=problem,
    )


def plan(
    problem: LiChenProblem, rng: np.random.Generator, iterations: int = 1200, **swarm_kw
) -> tuple[PolynomialPath, float]:
    """Optimise and return the best path and its fitness."""
    swarm = make_swarm(problem, rng, budget=iterations, **swarm_kw)
    stats = swarm.step(iterations)
    a5, a3 = stats.best_position[:2]
    return PolynomialPath(float(a5), float(a3), problem.length), stats.best_value


def to_path_frame(points: np.ndarray, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """World (k, 2) points into the path frame (origin at start, x axis towards goal)."""
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    ex = (goal - start) / np.linalg.norm(goal - start)
    rel = np.asarray(points, dtype=float).reshape(-1, 2) - start
    return np.stack([rel @ ex, rel @ np.array([-ex[1], ex[0]])], axis=1)


def waypoints(
    path: PolynomialPath,
    start: np.ndarray,
    goal: np.ndarray,
    spacing_m: float = 0.05,
    scale: float = 1.0,
) -> np.ndarray:
    """World-frame (k, 2) waypoints along the path, evenly spaced in arc length, start to goal.

    ``scale`` is world metres per path unit, and ``goal − start`` must have length
    ``scale · path.length``; this is what a path-following stack eats.
    """
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    if not np.isclose(np.linalg.norm(goal - start), scale * path.length):
        raise ValueError("|goal - start| must equal scale * path length")
    x = np.linspace(0.0, path.length, 2001)
    y = path.y(x)
    s = np.r_[0.0, np.cumsum(np.hypot(np.diff(x), np.diff(y)))]
    count = max(2, int(np.ceil(scale * s[-1] / spacing_m)) + 1)
    targets = np.linspace(0.0, s[-1], count)
    xs, ys = np.interp(targets, s, x), np.interp(targets, s, y)
    ex = (goal - start) / np.linalg.norm(goal - start)
    ey = np.array([-ex[1], ex[0]])
    return start + scale * (xs[:, None] * ex + ys[:, None] * ey)
