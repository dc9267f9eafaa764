"""Fuzzy controller vs scikit-fuzzy's ControlSystemSimulation on the same rules and grids.

scikit-fuzzy (a test-only dependency) is the reference: the same terms, the same nine rules and
the same output grids, its simulation built without its result cache (cache=False) so every call
computes. Reported: µs per single evaluation (scalar inputs, best of interleaved repeats so load
from other processes hits both sides alike), per-evaluation cost in a batch (a 50×50 grid of
inputs; scikit-fuzzy takes arrays too), and the largest output difference on that grid.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import numpy as np

from lfbullet.control.fuzzy import RULE_TABLES, TERMS, VARIABLES, FuzzyController


def skfuzzy_equivalent(controller: FuzzyController):
    """A scikit-fuzzy ControlSystemSimulation computing what ``controller`` computes.

    Input universes contain every breakpoint (and points 1e-12 either side), so scikit-fuzzy's
    linear interpolation of the input terms is exact; outputs use the controller's own grids.
    """
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    variables = []
    for k, name in enumerate(VARIABLES):
        h, (a, b, c, d, e, f, g) = controller.halves[k], controller.points[k]
        if k < 2:
            bp = controller.points[k]
            extra = np.clip(np.concatenate([bp, bp - 1e-12, bp + 1e-12]), -h, h)
            universe = np.union1d(np.linspace(-h, h, 201), extra)
            var = ctrl.Antecedent(universe, name)
        else:
            universe = controller.grid[k - 2]
            var = ctrl.Consequent(universe, name, defuzzify_method="centroid")
        var["N"] = fuzz.trapmf(universe, [-h, -h, a, b])
        var["Z"] = fuzz.trimf(universe, [c, d, e])
        var["P"] = fuzz.trapmf(universe, [f, g, h, h])
        variables.append(var)
    e_d, e_theta, v, omega = variables
    v_table, omega_table = RULE_TABLES[controller.config.rules]
    rules = [
        ctrl.Rule(
            e_d[TERMS[i]] & e_theta[TERMS[j]],
            (v[TERMS[v_table[i, j]]], omega[TERMS[omega_table[i, j]]]),
        )
        for i in range(3)
        for j in range(3)
    ]
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)


def skfuzzy_outputs(sim, e_d: np.ndarray, e_theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Run the scikit-fuzzy simulation on inputs (arrays, or scalars for a separate simulation)."""
    sim.input["e_d"], sim.input["e_theta"] = e_d, e_theta
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        sim.compute()
    return np.asarray(sim.output["v"]), np.asarray(sim.output["omega"])


def input_grid(controller: FuzzyController, n: int = 50) -> tuple[np.ndarray, np.ndarray]:
    """An n×n grid of (e_d, e_θ) reaching 10 % past the e_d universe, flattened."""
    h = controller.halves[0]
    e_d, e_theta = np.meshgrid(np.linspace(-1.1 * h, 1.1 * h, n), np.linspace(-np.pi, np.pi, n))
    return e_d.ravel(), e_theta.ravel()


def _best_us(call, inputs, repeats: int) -> float:
    """Best over ``repeats`` passes of the mean µs per call over ``inputs``."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.process_time()
        for a, b in inputs:
            call(a, b)
        best = min(best, (time.process_time() - t0) / len(inputs))
    return best * 1e6


@dataclass(frozen=True)
class FuzzyFigures:
    """One run of the comparison: the grid's side, the largest output difference on it, and
    µs per evaluation (CPU time) of ours and scikit-fuzzy's, single and in a batch."""

    side: int
    error: float
    ours_single: float
    skf_single: float
    ours_batch: float
    skf_batch: float


def measure(quick: bool) -> FuzzyFigures:
    controller = FuzzyController()
    sim, sim_single = skfuzzy_equivalent(controller), skfuzzy_equivalent(controller)
    side = 20 if quick else 50  # quick: a 20×20 grid, scikit-fuzzy's batch timed once
    e_d, e_theta = input_grid(controller, side)
    t0 = time.process_time()
    v_ref, omega_ref = skfuzzy_outputs(sim, e_d, e_theta)
    skf_batch = (time.process_time() - t0) / e_d.size * 1e6
    v, omega = controller(e_d, e_theta)
    error = max(np.abs(v - v_ref).max(), np.abs(omega - omega_ref).max())

    step = max(1, e_d.size // 50)
    singles = list(zip(e_d[::step].tolist(), e_theta[::step].tolist(), strict=True))[:50]
    rounds = 1 if quick else 5
    ours_single = skf_single = ours_batch = np.inf
    for _ in range(rounds):  # interleaved: load from other processes hits both sides alike
        ours_single = min(ours_single, _best_us(controller, singles * 20, 3))
        skf_single = min(
            skf_single,
            _best_us(
                lambda a, b: skfuzzy_outputs(sim_single, a, b), singles[:: 5 if quick else 1], 1
            ),
        )
        t0 = time.process_time()
        controller(e_d, e_theta)
        ours_batch = min(ours_batch, (time.process_time() - t0) / e_d.size * 1e6)
        if not quick:
            t0 = time.process_time()
            skfuzzy_outputs(sim, e_d, e_theta)
            skf_batch = min(skf_batch, (time.process_time() - t0) / e_d.size * 1e6)

    return FuzzyFigures(side, float(error), ours_single, skf_single, ours_batch, skf_batch)


def run(quick: bool) -> str:
    controller = FuzzyController()
    f = measure(quick)
    side, error = f.side, f.error
    rows = [
        ("single evaluation (scalar inputs)", f.ours_single, f.skf_single),
        (f"batch of {side * side} (µs per evaluation)", f.ours_batch, f.skf_batch),
    ]
    lines = [
        "## Fuzzy controller vs scikit-fuzzy",
        "",
        f"Default untuned controller, {controller.grid.shape[1]}-point output grids, the 9 rules "
        f"of docs/algorithms.md §7; scikit-fuzzy ControlSystemSimulation(cache=False) on the same "
        "terms. "
        f"Largest |difference| in v or ω on the {side}×{side} input grid: {error:.1e}.",
        "",
        "| case | lfbullet µs | scikit-fuzzy µs | speed-up |",
        "|---|---:|---:|---:|",
    ]
    lines += [f"| {name} | {a:.1f} | {b:.1f} | {b / a:.0f}× |" for name, a, b in rows]
    lines.append(f"\nBatch throughput: {1e6 / f.ours_batch:,.0f} evaluations/s.\n")
    return "\n".join(lines)
