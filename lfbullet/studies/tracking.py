"""Li & Chen 2005 tracking study: kinematic tracker vs PD torque vs the adaptive NN.

The leader of ``worlds/li_chen_2005_torque.yaml`` plans the paper's PSO quintic on board and
tracks it with (a) the Kanayama kinematic tracker on velocity motors (``path_follower``), (b)
PD torque control with no learning (``path_follower_pd``) and (c) the adaptive two-layer NN
controller of the paper's eqs. (1)–(2) (``path_follower_nn``), each under four conditions:
nominal, payload (mass and yaw inertia × 1.5), the world's wheel-torque disturbance, and both.
Every (controller, condition, seed) is one pybullet run through
:func:`lfbullet.system.parallel.evaluate`.

Tracking error is the distance from the true tracked point (the robot's centre for the
kinematic tracker, the point ``lookahead_m`` ahead of the axle for the torque trackers) to the
controller's own reference point p_d at that tick; the on-board error uses the estimated pose
instead (what the controller sees: the two differ by the odometry's drift). Torque effort is
the RMS commanded wheel torque (the velocity motors' torques are internal to them: n/a).
``cpu_ms_per_tick`` is the leader's mean on-board time per tick, its first-tick PSO plan
included.

Output (``runs/study_tracking/``): ``runs.csv`` (one row per run), ``table.md`` (means ± std
over seeds, then the acceptance checks seed by seed), ``series.csv`` (per controller, condition
and tick: seed-mean error and NN weight norms), ``errors.png`` and ``weights.png``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.core.registry import stacks
from lfbullet.results.document import write_csv
from lfbullet.simulation.loop import Simulation
from lfbullet.studies.summary import StudySummary
from lfbullet.system.parallel import evaluate
from lfbullet.world import load_world
from lfbullet.world.spec import PayloadSpec, WorldSpec

REPO = Path(__file__).resolve().parents[2]
CONTROLLERS = {
    "kinematic": ("path_follower", "velocity"),
    "pd": ("path_follower_pd", "torque"),
    "nn": ("path_follower_nn", "torque"),
}
CONDITIONS = ("nominal", "payload", "disturbance", "payload+disturbance")
LOADED = CONDITIONS[1:]
# The e-puck's own mass and yaw inertia (urdf/epuck.urdf: body, wheels at ±b/2); half of each
# again is the "payload × 1.5" condition.
EPUCK_MASS_KG, EPUCK_INERTIA_KGM2 = 0.15, 1.05e-4
PAYLOAD = PayloadSpec(mass_kg=0.5 * EPUCK_MASS_KG, inertia_kgm2=0.5 * EPUCK_INERTIA_KGM2)
RATIO_LIMIT = 1.5  # acceptance: loaded NN error within 1.5 × its nominal error
COLUMNS = (
    "controller", "condition", "seed", "reached_goal", "time_to_goal_s", "collisions",
    "rms_mm", "max_mm", "rms_onboard_mm", "max_onboard_mm", "torque_rms_mnm",
    "w_norm_final", "v_norm_final", "w_norm_max", "cpu_ms_per_tick",
)  # fmt: skip


@dataclass(frozen=True)
class TrackingTask:
    world: WorldSpec
    controller: str
    condition: str
    seed: int


def variant(base: WorldSpec, controller: str, condition: str) -> WorldSpec:
    """``base`` with its leader on ``controller`` under ``condition``.

    The disturbance is the one the base world gives its leader (its terms, as written).
    """
    stack, drive = CONTROLLERS[controller]
    index = next(i for i, r in enumerate(base.robots) if r.role == "leader")
    leader = base.robots[index]
    robot = dataclasses.replace(
        leader,
        drive=drive,
        payload=PAYLOAD if "payload" in condition else None,
        disturbance=leader.disturbance if "disturbance" in condition else (),
    )
    agent = base.agents[leader.role]
    params_cls = stacks()[stack].params
    if agent.stack != stack:
        names = {f.name for f in dataclasses.fields(params_cls)}
        shared = {
            f.name: getattr(agent.params, f.name)
            for f in dataclasses.fields(agent.params)
            if f.name in names
        }
        agent = dataclasses.replace(agent, stack=stack, params=params_cls(**shared))
    robots = base.robots[:index] + (robot,) + base.robots[index + 1 :]
    return dataclasses.replace(base, robots=robots, agents={**base.agents, leader.role: agent})


def run_task(task: TrackingTask) -> dict[str, Any]:
    """One run: the leader's tracking errors, effort and weight norms, tick by tick."""
    world = dataclasses.replace(task.world, seed=task.seed)
    index = next(i for i, r in enumerate(world.robots) if r.role == "leader")
    torque = getattr(world.agents[world.robots[index].role].params, "torque", None)
    lookahead = torque.lookahead_m if torque is not None else 0.0
    sim = Simulation(world)
    rows = []
    try:
        while (reason := sim.stop_reason()) is None:
            out = sim.step()[index]
            st = out.stats
            wheels = (out.command.left, out.command.right) if torque else (np.nan, np.nan)
            rows.append((st["ref_x"], st["ref_y"], st["error_m"], *wheels,
                         st.get("w_norm", np.nan), st.get("v_norm", np.nan)))  # fmt: skip
        trajectory = sim.recorder.trajectory()
        cpu_ms = sim.budget.per_agent[world.robots[index].name].summary()["cpu_ms_per_tick"]
    finally:
        sim.close()
    log = np.array(rows)
    # row k of the trajectory is the truth that tick k sensed, the pose p_d(k) was set against
    pose = trajectory.pose[: len(log), index]
    heading = np.column_stack([np.cos(pose[:, 2]), np.sin(pose[:, 2])])
    error = np.hypot(*(pose[:, :2] + lookahead * heading - log[:, 0:2]).T)
    t = trajectory.t[: len(log)]
    series = np.column_stack([t, error, log[:, 2], log[:, 3:5], log[:, 5:7]])
    contacts = len(trajectory.contacts)
    err, onboard, tau, w = series[:, 1], series[:, 2], series[:, 3:5], series[:, 5]
    reached = reason == "leader_at_goal"
    return {
        "controller": task.controller, "condition": task.condition, "seed": task.seed,
        "reached_goal": reached, "time_to_goal_s": sim.t if reached else float("nan"),
        "collisions": contacts,
        "rms_mm": 1e3 * float(np.sqrt(np.mean(err**2))), "max_mm": 1e3 * float(err.max()),
        "rms_onboard_mm": 1e3 * float(np.sqrt(np.mean(onboard**2))),
        "max_onboard_mm": 1e3 * float(onboard.max()),
        "torque_rms_mnm": 1e3 * float(np.sqrt(np.mean(tau**2))),
        "w_norm_final": float(w[-1]), "v_norm_final": float(series[-1, 6]),
        "w_norm_max": float(np.max(w)), "cpu_ms_per_tick": cpu_ms, "series": series,
    }  # fmt: skip


def acceptance(rows: list[dict[str, Any]], key: str = "rms_mm") -> list[str]:
    """Seed-by-seed checks: loaded NN below PD, and within 1.5 × the NN's nominal error."""
    by = {(r["controller"], r["condition"], r["seed"]): r[key] for r in rows}
    seeds = sorted({r["seed"] for r in rows})
    lines = []
    conditions = {r["condition"] for r in rows}
    for condition in (c for c in LOADED if c in conditions):
        nn = np.array([by[("nn", condition, s)] for s in seeds])
        pd = np.array([by[("pd", condition, s)] for s in seeds])
        nominal = np.array([by[("nn", "nominal", s)] for s in seeds])
        ratio = nn / nominal
        lines.append(
            f"- {condition} ({key}): NN < PD on {int((nn < pd).sum())}/{len(seeds)} seeds; "
            f"NN / NN nominal ≤ {RATIO_LIMIT} on {int((ratio <= RATIO_LIMIT).sum())}/"
            f"{len(seeds)} seeds (worst {ratio.max():.2f})"
        )
    return lines


def table(rows: list[dict[str, Any]]) -> str:
    """Markdown: mean ± std over seeds per controller and condition, then the checks."""
    head = ("| controller | condition | reached | collisions | time to goal s | RMS error mm "
            "| max error mm | RMS on-board mm | torque RMS mN m | ‖Ŵ‖ max |")  # fmt: skip
    lines = [head, "|" + "---|" * 10]

    def stat(values: list[float], digits: int = 2) -> str:
        v = np.asarray(values, dtype=float)
        if np.isnan(v).all():
            return "n/a"
        return f"{np.nanmean(v):.{digits}f} ± {np.nanstd(v):.{digits}f}"

    for controller in CONTROLLERS:
        for condition in CONDITIONS:
            cell = [r for r in rows if (r["controller"], r["condition"]) == (controller, condition)]
            if not cell:
                continue
            col = {k: [r[k] for r in cell] for k in COLUMNS[3:]}
            lines.append(
                f"| {controller} | {condition} | {sum(col['reached_goal'])}/{len(cell)} "
                f"| {sum(col['collisions'])} | {stat(col['time_to_goal_s'], 1)} "
                f"| {stat(col['rms_mm'])} | {stat(col['max_mm'])} | {stat(col['rms_onboard_mm'])} "
                f"| {stat(col['torque_rms_mnm'], 3)} | {stat(col['w_norm_max'], 3)} |"
            )
    present = {(r["controller"], r["condition"]) for r in rows}
    if not {("nn", "nominal"), ("pd", "nominal")} <= present:
        return "\n".join(lines) + "\n"
    checks = acceptance(rows) + acceptance(rows, "rms_onboard_mm")
    return "\n".join([*lines, "", "Acceptance, seed by seed:", *checks]) + "\n"


def mean_series(rows: list[dict[str, Any]], controller: str, condition: str) -> np.ndarray:
    """(T, 4): t, seed-mean error (mm), seed-mean ‖Ŵ‖_F and ‖V̂‖_F over the common ticks."""
    runs = [
        r["series"] for r in rows if (r["controller"], r["condition"]) == (controller, condition)
    ]
    ticks = min(len(s) for s in runs)
    stack = np.stack([s[:ticks] for s in runs])
    return np.column_stack(
        [
            stack[0, :, 0],
            1e3 * stack[:, :, 1].mean(0),
            stack[:, :, 5].mean(0),
            stack[:, :, 6].mean(0),
        ]
    )


def _plots(
    out: Path, rows: list[dict[str, Any]], controllers: tuple[str, ...], conditions: tuple[str, ...]
) -> list[Path]:
    """errors.png (one panel per condition) and weights.png (NN weight norms per condition)."""
    try:
        from lfbullet.render.plots import Series, line_plot
        from lfbullet.render.video import save_png
    except ImportError:
        return []
    colors = {"kinematic": (90, 90, 90), "pd": (200, 60, 60), "nn": (40, 110, 200)}
    panels, w_series, v_series = [], [], []
    for condition in conditions:
        series = []
        for controller in controllers:
            m = mean_series(rows, controller, condition)
            series.append(Series(controller, m[:, 0], m[:, 1], color=colors[controller]))
        panels.append(line_plot(series, size=(900, 300), title=f"tracking error: {condition}",
                                xlabel="t [s]", ylabel="|p - p_d| [mm]"))  # fmt: skip
        if "nn" in controllers:
            m = mean_series(rows, "nn", condition)
            w_series.append(Series(condition, m[:, 0], m[:, 2]))
            v_series.append(Series(condition, m[:, 0], m[:, 3]))
    written = [save_png(out / "errors.png", np.vstack(panels))]
    if w_series:
        weights = [
            line_plot(s, size=(900, 300), title=f"adaptive NN: {name} (seed mean)",
                      xlabel="t [s]", ylabel="Frobenius norm")
            for s, name in ((w_series, "output weights |W|"), (v_series, "hidden weights |V|"))
        ]  # fmt: skip
        written.append(save_png(out / "weights.png", np.vstack(weights)))
    return written


def run(
    world_path: str | Path = REPO / "worlds" / "li_chen_2005_torque.yaml",
    seeds: int = 10,
    out_dir: str | Path = "runs/study_tracking",
    backend: str = "process",
    workers: int | None = 2,
    controllers: tuple[str, ...] = tuple(CONTROLLERS),
    conditions: tuple[str, ...] = CONDITIONS,
    iterations: int | None = None,
) -> StudySummary:
    """Every controller × condition × seed; writes the CSVs, the table and the plots.

    ``iterations`` overrides the leader's PSO iterations (a smoke run's shortcut).
    """
    base = load_world(world_path)
    if iterations is not None:
        role = next(r.role for r in base.robots if r.role == "leader")
        agent = base.agents[role]
        agent = dataclasses.replace(
            agent, params=dataclasses.replace(agent.params, iterations=iterations)
        )
        base = dataclasses.replace(base, agents={**base.agents, role: agent})
    tasks = [
        TrackingTask(variant(base, c, k), c, k, seed)
        for c in controllers
        for k in conditions
        for seed in range(seeds)
    ]
    rows = evaluate(run_task, tasks, backend, workers, progress="study_tracking",  # type: ignore[arg-type]
                    describe=lambda t: f"{t.controller}/{t.condition}/seed {t.seed}")  # fmt: skip
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    write_csv(out / "runs.csv", COLUMNS, [[r[k] for k in COLUMNS] for r in rows])
    series_rows = [
        [c, k, *row]
        for c in controllers
        for k in conditions
        for row in mean_series(rows, c, k).tolist()
    ]
    write_csv(out / "series.csv", ("controller", "condition", "t", "error_mm", "w_norm", "v_norm"),
              series_rows)  # fmt: skip
    text = table(rows)
    (out / "table.md").write_text(text, encoding="utf-8")
    pngs = _plots(out, rows, controllers, conditions)
    head = [
        f"Li & Chen 2005 tracking study: {len(tasks)} runs ({seeds} seeds), {world_path}",
        "The paper reports no tracking figures (its Fig. 2a shows the traces only).",
    ]
    files = (out / "runs.csv", out / "series.csv", out / "table.md", *pngs)
    return StudySummary("\n".join([*head, text]), files)
