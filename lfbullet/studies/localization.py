"""Cosson et al. 2021 §II localization study: five techniques on one physical run, and the grid
search.

One pybullet run of a world whose robot runs the ``localization_probe`` stack records every
observation the robot got and the ground truth beside it. The five estimators are then replayed
offline over that very log, so they meet identical motion, readings and noise; the paper's grid
searches, over (b, R, k) for the encoder EKF and (k1, k2) for the accelerometer KF, replay the
same log once per parameter set (a few ms each, so no process pool is needed).

Writes into the output directory: ``errors.csv`` (position error per tick per technique),
``errors.png`` (the same against time), ``grid_ekf.csv`` and ``grid_kf.csv`` (mean error per
parameter set).
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.agents.route_driver import LocalizationProbe
from lfbullet.core.robot_model import EPUCK, DiffDriveGeometry
from lfbullet.core.types import Observation, Pose2D
from lfbullet.estimation import (
    ESTIMATORS,
    EkfEncoderGpsParams,
    KfAccelGpsParams,
    make_estimator,
)
from lfbullet.results.document import write_csv
from lfbullet.simulation.loop import Simulation
from lfbullet.studies.summary import StudySummary
from lfbullet.system.progress import RunCounter
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec

# The paper's tuned values (Cosson et al. 2021 §VI-1), printed beside ours.
PAPER_EKF = {"b": 0.05, "R": 0.02, "k": 0.05}
PAPER_KF = {"k1": 0.05, "k2": 0.05}
GRID_B = (0.048, 0.050, 0.051, 0.052, 0.053, 0.054, 0.056)
GRID_R = (0.0195, 0.0200, 0.0203, 0.0205, 0.0207, 0.0210, 0.0215)
GRID_K = (1e-6, 1e-5, 1e-4, 1e-3, 0.01, 0.05, 0.2)
GRID_K12 = (1e-6, 1e-5, 1e-4, 1e-3, 0.01, 0.05, 0.5)


@dataclass(frozen=True)
class ProbeLog:
    """One run's observations and, tick for tick, the true pose they were read at."""

    t: np.ndarray  # (T,)
    truth: np.ndarray  # (T, 3) x, y, yaw
    observations: tuple[Observation, ...]
    start: Pose2D
    control_dt: float
    geometry: DiffDriveGeometry = EPUCK


def without_faults(world: WorldSpec) -> WorldSpec:
    """The world with encoder slip, accelerometer bias drift and GPS outages removed."""
    sensors = {}
    for role, suite in world.sensors.items():
        encoders = dataclasses.replace(suite.encoders, slip=())
        accel = suite.accelerometer and dataclasses.replace(
            suite.accelerometer, bias_drift=(0.0, 0.0)
        )
        gps = suite.gps and dataclasses.replace(suite.gps, outages=())
        sensors[role] = dataclasses.replace(suite, encoders=encoders, accelerometer=accel, gps=gps)
    return dataclasses.replace(world, sensors=sensors)


def record(world: WorldSpec) -> ProbeLog:
    """Run ``world`` once; the log of its (first) localization_probe robot."""
    with Simulation(world) as sim:
        result = sim.run()
    index = next((i for i, a in enumerate(sim.agents) if isinstance(a, LocalizationProbe)), None)
    if index is None:
        raise ValueError(f"world {world.name!r} has no robot running the localization_probe stack")
    observations = tuple(sim.agents[index].observations)
    ticks = len(observations)
    traj = result.trajectory  # row k is the truth observation k was read at
    return ProbeLog(
        t=traj.t[:ticks].copy(),
        truth=traj.pose[:ticks, index].copy(),
        observations=observations,
        start=world.robots[index].pose,
        control_dt=world.sim.control_dt,
    )


def replay(log: ProbeLog, name: str, params: Any = None) -> np.ndarray:
    """Estimates (T, 3) of estimator ``name`` fed the log from the start pose."""
    estimator = make_estimator(name, params, log.geometry, log.control_dt)
    estimator.reset(log.start)
    poses = [estimator.update(obs) for obs in log.observations]
    return np.array([(p.x, p.y, p.yaw) for p in poses])


def probe_position_error(log: ProbeLog, estimates: np.ndarray) -> np.ndarray:
    """Euclidean position error (m) per tick."""
    return np.hypot(*(estimates[:, 0:2] - log.truth[:, 0:2]).T)


def compare(log: ProbeLog, params: dict[str, Any] | None = None) -> dict[str, np.ndarray]:
    """Position error per tick of every technique (``params`` per name; default params else)."""
    params = params or {}
    return {
        name: probe_position_error(log, replay(log, name, params.get(name))) for name in ESTIMATORS
    }


def summarize(errors: dict[str, np.ndarray]) -> dict[str, dict[str, float]]:
    """Mean, max and final error (m) per technique."""
    return {
        name: {"mean": float(e.mean()), "max": float(e.max()), "final": float(e[-1])}
        for name, e in errors.items()
    }


def markdown_table(summary: dict[str, dict[str, float]]) -> str:
    """The summary as a markdown table in millimetres, best mean first."""
    lines = ["| technique | mean (mm) | max (mm) | final (mm) |", "|---|---:|---:|---:|"]
    for name, s in sorted(summary.items(), key=lambda item: item[1]["mean"]):
        lines.append(
            f"| {name} | {1e3 * s['mean']:.1f} | {1e3 * s['max']:.1f} | {1e3 * s['final']:.1f} |"
        )
    return "\n".join(lines)


def grid_ekf(
    log: ProbeLog, bs=GRID_B, rs=GRID_R, ks=GRID_K, progress: RunCounter | None = None
) -> list[tuple[float, float, float, float]]:
    """(mean error, b, R, k) for every grid point, best first."""
    rows = []
    for b, r, k in itertools.product(bs, rs, ks):
        params = EkfEncoderGpsParams(wheel_radius_m=r, axle_m=b, k=k)
        error = probe_position_error(log, replay(log, "ekf_encoders_gps", params))
        rows.append((float(error.mean()), b, r, k))
        if progress is not None:
            progress.advance()
    return sorted(rows)


def grid_kf(
    log: ProbeLog, k1s=GRID_K12, k2s=GRID_K12, progress: RunCounter | None = None
) -> list[tuple[float, float, float]]:
    """(mean error, k1, k2) for every grid point, best first."""
    rows = []
    for k1, k2 in itertools.product(k1s, k2s):
        error = probe_position_error(
            log, replay(log, "kf_accel_gps", KfAccelGpsParams(k1=k1, k2=k2))
        )
        rows.append((float(error.mean()), k1, k2))
        if progress is not None:
            progress.advance()
    return sorted(rows)


def _plot(path: Path, t: np.ndarray, errors: dict[str, np.ndarray]) -> Path:
    from lfbullet.render.plots import Series, save_plot

    series = [Series(name, t, np.maximum(e, 1e-5)) for name, e in errors.items()]
    return save_plot(
        path,
        series,
        title="Localization error against time (Cosson et al. 2021 Fig. 3)",
        xlabel="t [s]",
        ylabel="position error [m]",
        logy=True,
    )


def run(
    world_path: str | Path = "worlds/localization.yaml",
    seed: int | None = None,
    out_dir: str | Path = "runs/localization",
    clean: bool = False,
    grid: bool = True,
    quick: bool = False,
) -> StudySummary:
    """The whole study: record, compare, grid search, write files; the tables as text.
    ``quick``: 10 s of the course and a smaller grid (a smoke run of the whole pipeline)."""
    world = load_world(world_path, seed_override=seed)
    if clean:
        world = without_faults(world)
    if quick:  # the first 10 s of the course are enough to exercise every filter
        world = dataclasses.replace(
            world, sim=dataclasses.replace(world.sim, duration_s=min(10.0, world.sim.duration_s))
        )
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    log = record(world)
    errors = compare(log)
    write_csv(
        out / "errors.csv",
        ["t", *errors],
        ([f"{t:.4f}", *(f"{errors[n][k]:.6f}" for n in errors)] for k, t in enumerate(log.t)),
    )
    png = _plot(out / "errors.png", log.t, errors)
    faults = "faults removed" if clean else "with the world's faults"
    lines = [
        f"{world.name} seed {world.seed} ({faults}), {log.t[-1]:.0f} s, default parameters:",
        markdown_table(summarize(errors)),
    ]
    files = [out / "errors.csv", png]
    if grid:
        lines += ["", grid_search(log, out, quick)]
        files += [out / "grid_ekf.csv", out / "grid_kf.csv"]
    return StudySummary("\n".join(lines), tuple(files))


def grid_search(log: ProbeLog, out: Path, quick: bool = False) -> str:
    """Both grid searches (``quick``: every third value); writes grid_ekf.csv and grid_kf.csv
    and returns the paper's published parameters and errors beside the grid's best."""
    bs, rs, ks, k12 = (g[::3] if quick else g for g in (GRID_B, GRID_R, GRID_K, GRID_K12))
    counter = RunCounter("grid search", len(bs) * len(rs) * len(ks) + len(k12) ** 2)
    try:
        ekf = grid_ekf(log, bs, rs, ks, progress=counter)
        kf = grid_kf(log, k12, k12, progress=counter)
    finally:
        counter.close()
    write_csv(out / "grid_ekf.csv", ["mean_error_m", "b_m", "R_m", "k"], ekf)
    write_csv(out / "grid_kf.csv", ["mean_error_m", "k1", "k2"], kf)
    # The paper's values in the same filters as the grid (our GPS noise σ in both).
    paper = EkfEncoderGpsParams(
        wheel_radius_m=PAPER_EKF["R"], axle_m=PAPER_EKF["b"], k=PAPER_EKF["k"]
    )
    paper_ekf = probe_position_error(log, replay(log, "ekf_encoders_gps", paper))
    paper_kf = probe_position_error(log, replay(log, "kf_accel_gps", KfAccelGpsParams(**PAPER_KF)))
    best_ekf, best_kf = ekf[0], kf[0]
    lines = [
        f"Grid search ({len(ekf)} EKF and {len(kf)} KF parameter sets, mean error over the run).",
        "Parameters: the paper's published values beside our grid's best:",
        "| filter | parameter | paper (published) | ours (grid best) |",
        "|---|---|---:|---:|",
    ]
    for label, value in zip(("b (m)", "R (m)", "k"), best_ekf[1:], strict=True):
        key = label.split()[0]
        lines.append(f"| EKF encoders+GPS | {label} | {PAPER_EKF[key]:g} | {value:g} |")
    for label, value in zip(("k1", "k2"), best_kf[1:], strict=True):
        lines.append(f"| KF accel+GPS | {label} | {PAPER_KF[label]:g} | {value:g} |")
    lines += [
        "Mean position error in our simulation (the paper shows these only as curves, Fig. 3):",
        "| filter | with the paper's parameters (mm) | with the grid best (mm) |",
        "|---|---:|---:|",
        f"| EKF encoders+GPS | {1e3 * paper_ekf.mean():.1f} | {1e3 * best_ekf[0]:.1f} |",
        f"| KF accel+GPS | {1e3 * paper_kf.mean():.1f} | {1e3 * best_kf[0]:.1f} |",
    ]
    return "\n".join(lines)
