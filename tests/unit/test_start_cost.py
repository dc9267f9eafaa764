"""What a script pays before it does anything: importing lfbullet must not import filterpy or
scipy.stats (about a second of CPU per script, a large share of a --quick budget), and the EKF
built on filterpy once it is used still pickles by name."""

from __future__ import annotations

import pickle
import subprocess
import sys

import numpy as np

from lfbullet.core.types import Pose2D
from lfbullet.estimation import make_estimator
from lfbullet.estimation.synthetic import run_estimator, synthesize


def test_importing_the_cli_and_the_studies_leaves_filterpy_and_scipy_stats_out():
    code = (
        "import sys, lfbullet.cli, lfbullet.studies.statistics, lfbullet.estimation.kalman\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'filterpy'"
        " or m.startswith('scipy.stats')))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], check=True, capture_output=True, text=True
    ).stdout
    assert out.strip() == "[]"


def test_the_ekf_pickles_and_resumes_identically():
    run = synthesize(np.full(200, 0.1), np.full(200, 0.4), 0.05, Pose2D(0.1, 0.2, 0.3))
    est = make_estimator("ekf_encoders_gps", control_dt=0.05)
    copy = pickle.loads(pickle.dumps(est))
    a = run_estimator(est, run, Pose2D(0.1, 0.2, 0.3))
    b = run_estimator(copy, run, Pose2D(0.1, 0.2, 0.3))
    assert np.array_equal(a, b)


def test_an_ekf_pickled_before_the_class_exists_unpickles_in_a_fresh_process():
    est = make_estimator("ekf_encoders_gps", control_dt=0.05)
    code = "import pickle, sys\nprint(type(pickle.loads(sys.stdin.buffer.read())._ekf).__name__)"
    out = subprocess.run(
        [sys.executable, "-c", code], input=pickle.dumps(est), check=True, capture_output=True
    ).stdout
    assert out.decode().strip() == "_ArcEKF"
