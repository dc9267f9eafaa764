"""Mamdani min–max fuzzy controller: (e_d, e_θ) -> (v, ω) (Tutuko et al. 2019 §IV-D,
docs/algorithms.md §7).

Every variable has three terms N, Z, P — a left shoulder N(a, b), a triangle Z(c, d, e) and a right
shoulder P(f, g) — so one variable is 7 numbers and the whole controller is a flat vector of 28
(e_d, e_θ, v, ω in that order): the vector Fuzzy-DPSO tunes. AND and implication are min,
aggregation max, defuzzification the centroid.

The centroid is computed exactly as scikit-fuzzy's ``ControlSystemSimulation`` does it, so the two
agree to rounding: the output terms are sampled on a fixed grid, the points where each term's
sampled (piecewise-linear) curve meets its clip level are added to the grid, and the centroid of
the piecewise-linear aggregate through those points is taken. Everything that depends only on the
vector is precomputed; one evaluation is a fixed, short sequence of numpy operations over the
batch (all robots of a team at once), with no Python loop over inputs or grid points.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass
from typing import Literal

import numpy as np

from lfbullet.core.schema import spec_field

VARIABLES = ("e_d", "e_theta", "v", "omega")
TERMS = ("N", "Z", "P")
POINTS_PER_VARIABLE = 7
VECTOR_SIZE = POINTS_PER_VARIABLE * len(VARIABLES)

# Output term (0 = N, 1 = Z, 2 = P) of the rule "IF e_d is row AND e_θ is column"
# (docs/algorithms.md §7):
# ω follows the sign of e_θ; v is P only when far ahead and aligned, N when overshot and aligned.
RULE_TABLES: dict[str, tuple[np.ndarray, np.ndarray]] = {
    "standard": (
        np.array([[1, 0, 1], [1, 1, 1], [1, 2, 1]]),
        np.array([[0, 1, 2], [0, 1, 2], [0, 1, 2]]),
    ),
    "slow_forward": (
        np.array([[1, 0, 1], [1, 1, 1], [2, 2, 2]]),
        np.array([[0, 1, 2], [0, 1, 2], [0, 1, 2]]),
    ),
    # v follows e_d alone (as a proportional k_d·e_d does): for a formation law that already
    # scales its feed-forward speed by the heading error, so a turning follower still closes e_d.
    "decoupled": (
        np.array([[0, 0, 0], [1, 1, 1], [2, 2, 2]]),
        np.array([[0, 1, 2], [0, 1, 2], [0, 1, 2]]),
    ),
}


def half_widths(v_max: float, omega_max: float, d_scale: float) -> np.ndarray:
    """Universe half-widths of (e_d, e_θ, v, ω); each universe is [-h, h].

    The output universes are 18/11 × the limit: with the untuned layout a fully active P (a ramp
    from 0 to h/2, then flat to h) has its centroid at 11/18 h, exactly the limit.
    """
    return np.array([2.0 * d_scale, math.pi, 18.0 / 11.0 * v_max, 18.0 / 11.0 * omega_max])


def default_parameters(v_max: float, omega_max: float, d_scale: float) -> np.ndarray:
    """The untuned vector: per variable N(-s, 0), Z(-s, 0, s), P(0, s), which sum to one.

    s is d_scale for e_d, π/2 for e_θ and half the universe for v and ω; the output terms then
    leave the plateaus that make the response near-linear around zero (a Z as wide as the
    universe would hide small P or N activations under its own centroid).
    """
    h = half_widths(v_max, omega_max, d_scale)
    s = np.array([d_scale, 0.5 * math.pi, 0.5 * h[2], 0.5 * h[3]])
    layout = np.array([-1.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0])
    return (s[:, None] * layout).ravel()


def repair(vector: np.ndarray, halves: np.ndarray, min_overlap: float = 0.02) -> np.ndarray:
    """Make any vector (or a swarm of them, shape (..., 28)) a valid set of membership functions.

    Per variable, afterwards: every point lies in [-h, h]; the cores are ordered (a ≤ d ≤ g);
    each term's points are ordered (a ≤ b, c ≤ d ≤ e, f ≤ g); N ends before Z does (b ≤ e) and
    P starts after Z does (c ≤ f); and neighbours overlap by at least ``min_overlap`` × the
    universe width (b - c and e - f), so every input has some membership.
    """
    p = np.array(vector, dtype=float).reshape(*np.shape(vector)[:-1], len(VARIABLES), 7)
    lo = -np.asarray(halves, dtype=float)[:, None]
    p = np.clip(p, lo, -lo)
    a, b, c, d, e, f, g = np.moveaxis(p, -1, 0)
    a, d, g = np.sort(np.stack([a, d, g]), axis=0)
    b, c, e, f = np.maximum(b, a), np.minimum(c, d), np.maximum(e, d), np.minimum(f, g)
    b, e = np.minimum(b, e), np.maximum(b, e)
    c, f = np.minimum(c, f), np.maximum(c, f)
    gap = min_overlap * -2.0 * lo[:, 0]
    b = np.maximum(b, lo[:, 0] + gap)
    e = np.maximum(e, b)
    c = np.minimum(c, b - gap)
    f = np.minimum(f, e - gap)
    return np.stack([a, b, c, d, e, f, g], axis=-1).reshape(np.shape(vector))


def check_vector(vector: tuple[float, ...]) -> None:
    """ValueError (one line) unless ``vector`` is 28 finite breakpoints, each variable's in order:
    N(a, b) with a ≤ b, Z(c, d, e) with c ≤ d ≤ e, P(f, g) with f ≤ g, and cores a ≤ d ≤ g."""
    if len(vector) != VECTOR_SIZE:
        raise ValueError(
            f"params: needs {VECTOR_SIZE} breakpoints (7 per variable: {', '.join(VARIABLES)}), "
            f"got {len(vector)}"
        )
    points = np.asarray(vector, dtype=float).reshape(len(VARIABLES), POINTS_PER_VARIABLE)
    if not np.isfinite(points).all():
        raise ValueError("params: every breakpoint must be a finite number")
    a, b, c, d, e, f, g = points.T
    ordered = (a <= b) & (c <= d) & (d <= e) & (f <= g) & (a <= d) & (d <= g)
    for name, ok, row in zip(VARIABLES, ordered, points, strict=True):
        if not ok:
            raise ValueError(
                f"params: the breakpoints of {name} are out of order (need a ≤ b, c ≤ d ≤ e, "
                f"f ≤ g and a ≤ d ≤ g for N(a,b) Z(c,d,e) P(f,g)), got {np.round(row, 6).tolist()}"
            )


def _line_coefficients(points: np.ndarray) -> tuple[np.ndarray, ...]:
    """Rising and falling lines (slope, intercept) of N, Z, P for each variable's 7 points.

    μ(x) = clip(min(α1 x + β1, α2 x + β2), 0, 1); a shoulder's missing side is the constant 1.
    """
    a, b, c, d, e, f, g = np.moveaxis(points, -1, 0)
    tiny = 1e-12
    zero, one = np.zeros_like(a), np.ones_like(a)
    rise_slope = np.stack([zero, 1.0 / np.maximum(d - c, tiny), 1.0 / np.maximum(g - f, tiny)], -1)
    fall_slope = np.stack(
        [-1.0 / np.maximum(b - a, tiny), -1.0 / np.maximum(e - d, tiny), zero], -1
    )
    rise_icpt = np.stack([one, -c * rise_slope[..., 1], -f * rise_slope[..., 2]], -1)
    fall_icpt = np.stack([-b * fall_slope[..., 0], -e * fall_slope[..., 1], one], -1)
    return rise_slope, rise_icpt, fall_slope, fall_icpt


def memberships(points: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Exact memberships (..., 3) of N, Z, P at x for one variable's 7 points."""
    r1, b1, r2, b2 = _line_coefficients(np.asarray(points, dtype=float))
    x = np.asarray(x, dtype=float)[..., None]
    return np.clip(np.minimum(r1 * x + b1, r2 * x + b2), 0.0, 1.0)


@dataclass(frozen=True)
class FuzzyConfig:
    """Parameters of the fuzzy controller (world-file ``controller: fuzzy`` block)."""

    v_max: float = spec_field(
        0.129, doc="forward-speed scale of the v universe", unit="m/s", gt=0.0
    )
    omega_max: float = spec_field(
        2.0, doc="turn-rate scale of the ω universe", unit="rad/s", gt=0.0
    )
    d_scale_m: float = spec_field(
        0.1, doc="position error at which e_d is fully N or P (untuned layout)", unit="m", gt=0.0
    )
    grid_points: int = spec_field(
        201, doc="samples of each output universe for the centroid", ge=2, le=100_001
    )
    rules: Literal["standard", "slow_forward", "decoupled"] = spec_field(
        "standard",
        doc="rule base: standard, slow_forward (v = P whenever far ahead) or decoupled"
        " (v follows e_d alone, ω follows e_θ)",
    )
    params: tuple[float, ...] | None = spec_field(
        None, doc="28 breakpoints N(a,b) Z(c,d,e) P(f,g) of e_d, e_θ, v, ω; null: untuned"
    )

    def __post_init__(self) -> None:
        if self.params is not None:
            check_vector(self.params)

    @property
    def halves(self) -> np.ndarray:
        return half_widths(self.v_max, self.omega_max, self.d_scale_m)

    def vector(self) -> np.ndarray:
        if self.params is None:
            return default_parameters(self.v_max, self.omega_max, self.d_scale_m)
        return np.asarray(self.params, dtype=float)


class FuzzyController:
    """(e_d, e_θ) arrays -> (v, ω) arrays; ``vector`` overrides ``config.params`` (for tuning).

    The vector is used as given (call :func:`repair` first for an unchecked one). Inputs outside
    their universe are clipped to it, as scikit-fuzzy does.
    """

    def __init__(self, config: FuzzyConfig | None = None, vector: np.ndarray | None = None) -> None:
        self.config = config or FuzzyConfig()
        vec = self.config.vector() if vector is None else np.asarray(vector, dtype=float)
        if vec.shape != (VECTOR_SIZE,):
            raise ValueError(f"fuzzy vector must have {VECTOR_SIZE} numbers, got {vec.shape}")
        self.points = vec.reshape(len(VARIABLES), POINTS_PER_VARIABLE)
        self.halves = self.config.halves
        self._precompute_inputs()
        self._precompute_rules(*RULE_TABLES[self.config.rules])
        self._precompute_outputs(self.config.grid_points)

    def _precompute_inputs(self) -> None:
        rise_slope, rise_icpt, fall_slope, fall_icpt = _line_coefficients(self.points[:2])
        self._in_slope = np.stack([rise_slope, fall_slope])  # (2 lines, 2 inputs, 3 terms)
        self._in_icpt = np.stack([rise_icpt, fall_icpt])

    def _precompute_rules(self, v_table: np.ndarray, omega_table: np.ndarray) -> None:
        """0/1 mask (2 outputs, 3 terms, 9 rules): which rules feed each output term."""
        tables = np.stack([v_table.ravel(), omega_table.ravel()])  # (2, 9)
        self._rule_mask = (tables[:, None, :] == np.arange(3)[None, :, None]).astype(float)

    def _precompute_outputs(self, n: int) -> None:
        """Sampled output terms, centroid weights and the inverse tables of the clip crossings."""
        self.grid = np.stack([np.linspace(-h, h, n) for h in self.halves[2:]])  # (2, n)
        self._dx = self.grid[:, 1] - self.grid[:, 0]
        sampled = np.stack(
            [memberships(p, x) for p, x in zip(self.points[2:], self.grid, strict=True)]
        )
        self._mf = np.ascontiguousarray(np.moveaxis(sampled, -1, 1))  # (2 outputs, 3 terms, n)
        self._mf_by_term = [np.ascontiguousarray(self._mf[:, k]) for k in range(3)]
        # Per grid cell and term: the value at its left end, the step across it, the right end.
        self._cell_table = np.stack([sampled[:, :-1], np.diff(sampled, axis=1), sampled[:, 1:]], -1)
        self._n = n
        # Trapezoid area and first moment of the piecewise-linear interpolant, in grid-index units.
        area = np.ones(n)
        area[[0, -1]] = 0.5
        moment = np.arange(n, dtype=float)
        moment[0], moment[-1] = 1.0 / 6.0, (3.0 * (n - 1) - 1.0) / 6.0
        self._weights = 6.0 * np.stack([area, moment], axis=-1)  # 6×: see _centroid_index
        # Where a term's sampled curve meets a level c: one rising and one falling crossing per
        # term (the curves are unimodal), found by inverse interpolation in one np.interp over 12
        # rows stacked at level offsets 3·row. Each row is extended flat to levels -0.5 and 1.5 so
        # that a level beyond its range lands on a grid point, where inserting it changes nothing.
        levels, positions = [], []
        for row, curve in enumerate(self._mf.reshape(6, n).repeat(2, axis=0)):
            falling = row % 2 == 1
            values = curve[::-1] if falling else curve
            peak = int(np.argmax(values))
            start = int(np.flatnonzero(values[: peak + 1] == values[: peak + 1].min())[-1])
            idx = np.arange(start - 1, peak + 2, dtype=float)
            idx[0], idx[-1] = start, peak
            levels.append(np.concatenate([[-0.5], values[start : peak + 1], [1.5]]))
            positions.append((n - 1 - idx) if falling else idx)
        self._cross_levels = np.concatenate([lev + 3.0 * row for row, lev in enumerate(levels)])
        self._cross_positions = np.concatenate(positions)
        self._cross_offset = 3.0 * np.arange(12, dtype=float).reshape(2, 3, 2)
        self._precompute_single(levels, positions)

    def _precompute_single(self, levels: list[np.ndarray], positions: list[np.ndarray]) -> None:
        """Python-float copies of the tables for :meth:`_single` (list indexing beats numpy's)."""
        slope, icpt = self._in_slope, self._in_icpt
        lines = np.stack([slope[0], icpt[0], slope[1], icpt[1]], -1)  # (2 inputs, 3 terms, 4)
        self._s_inputs = [[tuple(term) for term in variable] for variable in lines.tolist()]
        mask = self._rule_mask.astype(bool)
        self._s_rules = [[np.flatnonzero(mask[o, k]).tolist() for k in range(3)] for o in range(2)]
        self._s_mf = self._mf.tolist()  # [output][term][grid index]
        self._s_cross = [  # [output][term][rising, falling] -> (levels, positions)
            [
                [
                    (levels[row].tolist(), positions[row].tolist())
                    for row in (6 * o + 2 * k, 6 * o + 2 * k + 1)
                ]
                for k in range(3)
            ]
            for o in range(2)
        ]

    def rule_activations(self, e_d: np.ndarray, e_theta: np.ndarray) -> np.ndarray:
        """Clip levels (batch, 2 outputs, 3 terms) of v and ω for flat input arrays.

        Inputs are not clipped: past the universe the shoulders stay 1 and Z stays 0, which is
        what clipping to the universe gives for any repaired vector.
        """
        x = np.empty((e_d.shape[0], 1, 2, 1))
        x[:, 0, 0, 0] = e_d
        x[:, 0, 1, 0] = e_theta
        lines = x * self._in_slope + self._in_icpt  # (batch, 2 lines, 2 inputs, 3 terms)
        mu = np.maximum(np.minimum(lines[:, 0], lines[:, 1]), 0.0)  # (batch, 2 inputs, 3 terms)
        fired = np.minimum(mu[:, 0, :, None], mu[:, 1, None, :]).reshape(-1, 1, 1, 9)
        return np.maximum.reduce(fired * self._rule_mask, axis=-1)

    def __call__(self, e_d: np.ndarray, e_theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        e_d, e_theta = np.asarray(e_d, dtype=float), np.asarray(e_theta, dtype=float)
        if e_d.shape != e_theta.shape:
            e_d, e_theta = np.broadcast_arrays(e_d, e_theta)
        if e_d.size == 1:
            v, omega = self._single(float(e_d.flat[0]), float(e_theta.flat[0]))
            return np.full(e_d.shape, v), np.full(e_d.shape, omega)
        cuts = self.rule_activations(e_d.reshape(-1), e_theta.reshape(-1))
        out = self.grid[:, 0] + self._dx * self._centroid_index(cuts)  # (batch, 2)
        return out[:, 0].reshape(e_d.shape), out[:, 1].reshape(e_d.shape)

    def _aggregate(self, cuts: np.ndarray) -> np.ndarray:
        """max over terms of min(cut, term) on the grid: one fused call for a few inputs (fewest
        numpy calls), term by term in place for a batch (no (batch, 2, 3, n) temporary)."""
        if cuts.shape[0] <= 16:
            return np.maximum.reduce(np.minimum(cuts[..., None], self._mf), axis=2)
        agg = np.minimum(cuts[:, :, 0, None], self._mf_by_term[0])
        for term in (1, 2):
            np.maximum(agg, np.minimum(cuts[:, :, term, None], self._mf_by_term[term]), out=agg)
        return agg

    def _centroid_index(self, cuts: np.ndarray) -> np.ndarray:
        """Centroid (in grid-index units) of the aggregate of each output, as scikit-fuzzy does."""
        batch, n = cuts.shape[0], self._n
        agg = self._aggregate(cuts)  # (batch, 2, n)
        sums = agg @ self._weights  # (batch, 2, [area, moment])
        # The clip crossings, sorted behind a sentinel at -1, are inserted into the grid one by
        # one: each adds the (signed) triangle between the aggregate at the crossing and the chord
        # of its current neighbours — the previous crossing if it lies in the same grid cell, else
        # the cell's left end — and the cell's right end.
        xs = np.empty((batch, 2, 7))
        xs[..., 0] = -1.0
        xs[..., 1:] = np.interp(
            cuts[..., None] + self._cross_offset, self._cross_levels, self._cross_positions
        ).reshape(batch, 2, 6)
        xs.sort(axis=-1)
        cell = np.minimum(np.floor(xs), n - 2.0)
        # Per point: the terms at the cell's left end, at the point and at the right end.
        ends = self._cell_table[_OUT, cell.astype(np.intp)]  # (batch, 2, 7, 3 terms, 3)
        ends[..., 1] = ends[..., 0] + (xs - cell)[..., None] * ends[..., 1]
        clipped = np.minimum(ends, cuts[:, :, None, :, None])
        f = np.maximum(np.maximum(clipped[..., 0, :], clipped[..., 1, :]), clipped[..., 2, :])
        f_cell, f_x, f_next = f[..., 1:, 0], f[..., 1], f[..., 1:, 2]
        x, prev, cell = xs[..., 1:], xs[..., :-1], cell[..., 1:]
        after_prev = prev > cell
        left = np.maximum(prev, cell)
        f_left = np.where(after_prev, f_x[..., :-1], f_cell)
        right = cell + 1.0
        twice_tri = (right - left) * (f_x[..., 1:] - f_left) - (x - left) * (f_next - f_left)
        area = sums[..., 0] + 3.0 * twice_tri.sum(axis=-1)
        moment = sums[..., 1] + (twice_tri * (left + x + right)).sum(axis=-1)
        # An empty aggregate (nothing fired) defuzzifies to the middle of the universe.
        return (moment + 1e-300 * 0.5 * (n - 1)) / (area + 1e-300)

    def _single(self, e_d: float, e_theta: float) -> tuple[float, float]:
        """:meth:`__call__` for one input, on floats: same rules, same centroid as the batch."""
        mu = []
        for x, terms in zip((e_d, e_theta), self._s_inputs, strict=True):
            for r1, b1, r2, b2 in terms:
                up, down = r1 * x + b1, r2 * x + b2
                m = up if up < down else down
                mu.append(m if m > 0.0 else 0.0)
        fired = [(a if a < b else b) for a in mu[:3] for b in mu[3:]]
        cuts = [[max([fired[r] for r in rules]) for rules in out] for out in self._s_rules]
        sums = (
            np.minimum(np.array(cuts)[:, :, None], self._mf).max(axis=1) @ self._weights
        ).tolist()
        n, result = self._n, []
        for out, cut, (area, moment) in zip(range(2), cuts, sums, strict=True):
            curves = [(c, self._s_mf[out][k]) for k, c in enumerate(cut) if c > 0.0]
            xs = []
            for k, c in enumerate(cut):
                if c > 0.0:  # a term that did not fire crosses its level on a grid point
                    for lev, pos in self._s_cross[out][k]:
                        j = bisect_right(lev, c) - 1
                        xs.append(
                            pos[j] + (c - lev[j]) * (pos[j + 1] - pos[j]) / (lev[j + 1] - lev[j])
                        )
            xs.sort()
            prev, f_prev, last = -1.0, 0.0, n - 2
            for x in xs:  # conditional expressions: builtin min/max calls dominate otherwise
                cell = int(x) if x < last else last
                t = x - cell
                f_cell = f_x = f_next = 0.0
                for c, mf in curves:
                    lo, hi = mf[cell], mf[cell + 1]
                    mid = lo + t * (hi - lo)
                    lo, hi, mid = (
                        (c if c < lo else lo),
                        (c if c < hi else hi),
                        (c if c < mid else mid),
                    )
                    f_cell = lo if lo > f_cell else f_cell
                    f_next = hi if hi > f_next else f_next
                    f_x = mid if mid > f_x else f_x
                left, f_left = (prev, f_prev) if prev > cell else (cell, f_cell)
                right = cell + 1.0
                twice_tri = (right - left) * (f_x - f_left) - (x - left) * (f_next - f_left)
                area += 3.0 * twice_tri
                moment += twice_tri * (left + x + right)
                prev, f_prev = x, f_x
            index = (moment + 1e-300 * 0.5 * (n - 1)) / (area + 1e-300)
            result.append(float(self.grid[out, 0]) + float(self._dx[out]) * index)
        return result[0], result[1]


_OUT = np.arange(2)[:, None]
