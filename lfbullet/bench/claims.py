"""Numbers the docs state, each with the command that produced it, how to re-measure it and the
spread the doc gives it: ``scripts/check_doc_numbers.py`` re-runs them all and fails when one
drifts beyond its spread; ``tests/unit/test_doc_numbers.py`` re-runs the cheap ones in the suite.

A claim reads its number out of the doc with a regular expression (one group), so a claim whose
text was edited away fails too (the doc and this list must agree). Timing claims state their
spread as a factor (machine load moves them); deterministic ones as an absolute tolerance.
"""

from __future__ import annotations

import csv
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path

import numpy as np

from lfbullet.bench.claims_bench import LOOP, bench_claims, cell, loop_overhead
from lfbullet.bench.claims_docs import docs_claims
from lfbullet.bench.claims_envs import envs_claims
from lfbullet.bench.claims_studies import study_claims
from lfbullet.bench.claims_suites import suite_claims
from lfbullet.bench.claims_targets import target_claims
from lfbullet.bench.doc_claim import REPO, Check, Claim, check

__all__ = ["CLAIMS", "Check", "Claim", "check"]


# --- measurements -------------------------------------------------------------------------


def fuzzy_grid_error() -> float:
    """Largest |difference| in v or ω between our controller and scikit-fuzzy on the grid."""
    from lfbullet.bench.fuzzy import input_grid, skfuzzy_equivalent, skfuzzy_outputs
    from lfbullet.control.fuzzy import FuzzyController

    controller = FuzzyController()
    e_d, e_theta = input_grid(controller)
    v_ref, omega_ref = skfuzzy_outputs(skfuzzy_equivalent(controller), e_d, e_theta)
    v, omega = controller(e_d, e_theta)
    return float(max(np.abs(v - v_ref).max(), np.abs(omega - omega_ref).max()))


def fuzzy_single_us() -> float:
    """µs per single (scalar) evaluation, best of 5 × 3 passes over 1000 calls, CPU time."""
    from lfbullet.bench.fuzzy import input_grid
    from lfbullet.control.fuzzy import FuzzyController

    controller = FuzzyController()
    e_d, e_theta = input_grid(controller)
    singles = list(zip(e_d[::50].tolist(), e_theta[::50].tolist(), strict=True)) * 20
    best = np.inf
    for _ in range(15):
        t0 = time.process_time()
        for a, b in singles:
            controller(a, b)
        best = min(best, (time.process_time() - t0) / len(singles))
    return float(best * 1e6)


_TRACKING: dict[str, list[dict[str, str]]] = {}


def tracking_rows() -> list[dict[str, str]]:
    """runs.csv of the documented command (run once per process, into a temporary folder)."""
    if "rows" not in _TRACKING:
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run(
                [sys.executable, str(REPO / "scripts/study_tracking.py"), "--seeds", "10"]
                + ["--workers", "1", "--out", tmp],
                check=True,
                stdout=subprocess.DEVNULL,
            )
            with open(Path(tmp) / "runs.csv", encoding="utf-8", newline="") as handle:
                _TRACKING["rows"] = list(csv.DictReader(handle))
    return _TRACKING["rows"]


def tracking_mean(controller: str, condition: str, key: str = "rms_mm") -> Callable[[], float]:
    def measure() -> float:
        values = [
            float(r[key])
            for r in tracking_rows()
            if r["controller"] == controller and r["condition"] == condition
        ]
        return float(np.mean(values))

    return measure


def tracking_within(condition: str, limit: float = 1.5) -> Callable[[], float]:
    """Seeds on which the NN's true RMS error with ``condition`` is within ``limit`` × its
    nominal error."""

    def measure() -> float:
        by = {
            (r["controller"], r["condition"], r["seed"]): float(r["rms_mm"])
            for r in tracking_rows()
        }
        seeds = sorted({s for c, _, s in by if c == "nn"})
        return float(
            sum(by[("nn", condition, s)] <= limit * by[("nn", "nominal", s)] for s in seeds)
        )

    return measure


TRACKING_COMMAND = "nice python scripts/study_tracking.py --seeds 10 --workers 1"


TRACKING_ROWS = (
    ("kinematic", "kinematic (velocity motors)", ("nominal", "payload+disturbance")),
    ("pd", "PD torque", ("nominal", "payload", "disturbance", "payload+disturbance")),
    ("nn", "adaptive NN", ("nominal", "payload", "disturbance", "payload+disturbance")),
)
TRACKING_COLUMNS = (("rms_mm", "true RMS error"), ("max_mm", "max error"),
                    ("rms_onboard_mm", "on-board RMS error"))  # fmt: skip
COUNT_PATTERNS = {  # docs/torque_nn.md: "... on 9 (payload), 8 (disturbance) and 6 (both) of 10"
    "payload": r"its nominal value on (\d+) \(payload\)",
    "disturbance": r"its nominal value on \d+ \(payload\), (\d+) \(disturbance\)",
    "payload+disturbance": r"\(disturbance\) and (\d+) \(both\) of 10 seeds for the true error",
}


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "fuzzy: largest difference from scikit-fuzzy on the 50×50 grid",
        "BENCHMARKS.md",
        r"Largest \|difference\| in v or ω on the 50×50 input grid: ([0-9.e+-]+)\.",
        "python scripts/bench.py fuzzy",
        fuzzy_grid_error,
        tolerance=1e-12,
        cheap=True,
    ),
    Claim(
        "fuzzy: µs per single evaluation",
        "BENCHMARKS.md",
        r"\| single evaluation \(scalar inputs\) \| ([0-9.]+) \|",
        "python scripts/bench.py fuzzy",
        fuzzy_single_us,
        factor=3.0,
    ),
    Claim(
        "loop: overhead full/bare at N = 100",
        "BENCHMARKS.md",
        cell(("100",), 3, after=LOOP),
        "python scripts/bench.py loop",
        partial(loop_overhead, 100),
        factor=1.25,
    ),
    *(
        Claim(
            f"tracking: {label} {condition} {what}, mm",
            "docs/torque_nn.md",
            cell((label, condition.replace("+", " + ")), 2 + column),
            TRACKING_COMMAND,
            tracking_mean(key, condition, field),
            tolerance=0.05,
        )
        for key, label, conditions in TRACKING_ROWS
        for condition in conditions
        for column, (field, what) in enumerate(TRACKING_COLUMNS)
    ),
    *(
        Claim(
            f"tracking: NN within 1.5× nominal with {condition}, seeds of 10",
            "docs/torque_nn.md",
            pattern,
            TRACKING_COMMAND,
            tracking_within(condition),
            tolerance=0.0,
        )
        for condition, pattern in COUNT_PATTERNS.items()
    ),
    *bench_claims(),
    *suite_claims(),
    *docs_claims(),
    *study_claims(),
    *envs_claims(),
    *target_claims(),
)
