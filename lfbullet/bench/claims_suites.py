"""The BENCHMARKS.md claims of the suites that measure whole pipelines: the fuzzy speed-ups,
video export, tuning throughput and the scale table (claims_bench.py has the PSO, loop,
route, noise and swarm claims)."""

from __future__ import annotations

import dataclasses
from functools import cache, partial

from lfbullet.bench.claims_bench import BENCH, cell
from lfbullet.bench.doc_claim import Claim
from lfbullet.bench.fuzzy import FuzzyFigures
from lfbullet.bench.render import ExportFigures
from lfbullet.simulation.recorder import Trajectory
from lfbullet.world.spec import WorldSpec


@cache
def fuzzy_figures() -> FuzzyFigures:
    from lfbullet.bench.fuzzy import measure

    return measure(False)


def fuzzy_value(which: str) -> float:
    f = fuzzy_figures()
    return {
        "skf_single": f.skf_single,
        "skf_batch": f.skf_batch,
        "single_speedup": f.skf_single / f.ours_single,
        "batch_speedup": f.skf_batch / f.ours_batch,
        "throughput": 1e6 / f.ours_batch,
    }[which]


@cache
def video_recording() -> tuple[WorldSpec, Trajectory, float]:
    from lfbullet.bench.render import recorded_run

    return recorded_run(60.0)


@cache
def video_figures(renderer: str, size: tuple[int, int]) -> ExportFigures:
    from lfbullet.bench.render import measure_export
    from lfbullet.render.replay import render_workers

    world, trajectory, _ = video_recording()
    return measure_export(world, trajectory, renderer, size, render_workers(), 30)


def video_value(renderer: str, size: tuple[int, int], which: str) -> float:
    f = video_figures(renderer, size)
    if f.renderer != renderer:  # EGL did not load here: the row cannot be re-measured
        raise ModuleNotFoundError(f"the {renderer} renderer", name=f"pybullet's {renderer}")
    return {
        "frames": float(f.frames),
        "bare_ms": f.bare_ms,
        "wall_s": f.wall_s,
        "wall_ms": 1e3 * f.wall_s / f.frames,
        "cpu_s": f.cpu_s,
    }[which]


def quick_cpu_s() -> float:
    """CPU seconds (user + sys, its reaped workers included, as ``/usr/bin/time`` counts) of
    ``scripts/bench.py --quick``, all suites."""
    import resource
    import subprocess
    import sys

    from lfbullet.bench.doc_claim import REPO

    def used() -> float:
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        return usage.ru_utime + usage.ru_stime

    before = used()
    subprocess.run(
        [sys.executable, str(REPO / "scripts/bench.py"), "--quick"],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    return used() - before


@cache
def tuning_figures() -> dict[str, tuple[float, float, float, float, float, float]]:
    """Per row label: (evaluations, simulations, evaluations/s, speed-up vs serial, evaluations
    per CPU second, the share of the speed-up its cores allow (NaN for Ray's rows: its
    workers' CPU is not measurable))."""
    from lfbullet.bench.tuning import cpu_efficiency, measure

    rows = measure(False).rows
    serial = rows[0][1]
    base = serial.evaluations / serial.wall
    return {
        label: (
            t.evaluations,
            t.simulations,
            t.evaluations / t.wall,
            t.evaluations / t.wall / base,
            float("nan") if t.cpu is None else t.evaluations / t.cpu,
            float("nan") if t.cpu is None else cpu_efficiency(serial, t),
        )
        for label, t in rows
    }


@cache
def scale_figures(n: int) -> dict[str, float]:
    """The scale suite's row at N robots (its durations): the kinematic and dynamic engines'
    RTFs on wall and CPU time and CPU ms per robot-second (IR-SIM: :func:`irsim_figures`)."""
    from lfbullet.bench.scale import _duration, lfbullet_rtf

    kin = lfbullet_rtf(n, _duration(n, "kinematic", False), "kinematic")
    out = {"kin_wall": kin[0], "kin_cpu": kin[1], "kin_ms": 1e3 / (kin[1] * n)}
    if n < 5000:
        dyn = lfbullet_rtf(n, _duration(n, "dynamic", False), "dynamic")
        out.update(dyn_wall=dyn[0], dyn_cpu=dyn[1], dyn_ms=1e3 / (dyn[1] * n))
    return out


@cache
def irsim_figures(n: int) -> tuple[float, float]:
    from lfbullet.bench.scale import _duration, irsim_rtf

    return irsim_rtf(n, _duration(n, "irsim", False))


def scale_value(n: int, which: str) -> float:
    if which.startswith("irsim"):
        wall, cpu = irsim_figures(n)
        return {"irsim_wall": wall, "irsim_cpu": cpu, "irsim_ms": 1e3 / (cpu * n)}[which]
    if which == "ratio":
        return scale_figures(n)["kin_cpu"] / irsim_figures(n)[1]
    return scale_figures(n)[which]


def peak_rss() -> float:
    from lfbullet.bench.scale import peak_rss_mb

    return peak_rss_mb(1000, 600.0)


VIDEO = "## Video export vs bare getCameraImage"
TUNING = "## Tuning throughput (serial vs process pool vs Ray)"
SCALE = "## Scale: kinematic and dynamic engines beside IR-SIM (issue 14)"


def suite_claims() -> list[Claim]:
    """Claims of BENCHMARKS.md's fuzzy, video, tuning-throughput and scale tables."""
    from lfbullet.bench.claims_docs import cell_text

    fuzzy = "## Fuzzy controller vs scikit-fuzzy"
    single, batch = "single evaluation (scalar inputs)", "batch of 2500 (µs per evaluation)"
    claims = [
        Claim(
            "bench --quick: CPU seconds, all suites",
            BENCH,
            r"worlds without Ray\): ([0-9.]+) s of CPU for all",
            "/usr/bin/time python scripts/bench.py --quick",
            quick_cpu_s,
            factor=1.5,
        ),
        *(
            Claim(
                f"fuzzy: {what}",
                BENCH,
                cell((row,), column, after=fuzzy) if row else pattern,
                "python scripts/bench.py fuzzy",
                partial(fuzzy_value, which),
                factor=3.0,
            )
            for what, row, column, pattern, which in (
                ("scikit-fuzzy µs per single evaluation", single, 2, "", "skf_single"),
                ("scikit-fuzzy µs per evaluation in a batch", batch, 2, "", "skf_batch"),
                ("speed-up, single evaluation", single, 3, "", "single_speedup"),
                ("speed-up, batch", batch, 3, "", "batch_speedup"),
                (
                    "batch throughput, evaluations/s",
                    "",
                    0,
                    r"Batch throughput: ([0-9,]+) evaluations/s",
                    "throughput",
                ),
            )  # fmt: skip
        ),
    ]
    # "224,301": the one-group pattern reads it through part 0 (commas allowed)
    claims[-1] = dataclasses.replace(claims[-1], part=0)
    for renderer in ("tiny", "egl"):
        for size in ((320, 240), (640, 480)):
            key = (renderer, f"{size[0]}x{size[1]}")
            for column, which, spread in (
                (2, "frames", None),
                (3, "bare_ms", 2.0),
                (5, "wall_s", 4.0),
                (6, "wall_ms", 4.0),
                (7, "cpu_s", 2.0),
            ):
                claims.append(
                    Claim(
                        f"video: {renderer} {key[1]} {which.replace('_', ' ')}",
                        BENCH,
                        cell(key, column, after=VIDEO),
                        "python scripts/bench.py render",
                        partial(video_value, renderer, size, which),
                        tolerance=0.0 if spread is None else None,
                        factor=spread,
                    )
                )
    for label in ("serial", "process pool, 2 workers", "Ray, local, 2 CPUs (warm workers)",
                  "Ray, local, 2 CPUs (cold: workers import lfbullet)"):  # fmt: skip
        for column, index, what, spread in (
            (2, 0, "evaluations", None),
            (3, 1, "simulations", None),
            (4, 2, "evaluations/s", 5.0),
            (5, 3, "speed-up vs serial", 1.6),
            (7, 4, "evaluations per CPU s", 1.5),
            (8, 5, "of the speed-up its cores allow", 1.25),
        ):
            if (label == "serial" and index in (3, 5)) or (label.startswith("Ray") and index >= 4):
                continue
            claims.append(
                Claim(
                    f"tuning throughput: {label}: {what}",
                    BENCH,
                    cell((label,), column, after=TUNING),
                    "python scripts/bench.py tuning",
                    partial(lambda label, index: tuning_figures()[label][index], label, index),
                    tolerance=0.0 if spread is None else None,
                    factor=spread,
                )
            )
    for n in (10, 100, 1000, 5000):
        sides = ("kin", "dyn", "irsim") if n < 5000 else ("kin",)
        for column, kind in ((2, "wall"), (3, "cpu"), (5, "ms")):
            for part, side in enumerate(sides):
                if (side, kind) == ("kin", "cpu") and n < 5000:
                    continue  # the kinematic CPU RTFs above
                claims.append(
                    Claim(
                        f"scale: {side} {'RTF ' + kind if kind != 'ms' else 'ms per robot-s'}"
                        f" at N = {n}",
                        BENCH,
                        cell_text((str(n),), column, after=SCALE),
                        "python scripts/bench.py scale",
                        partial(scale_value, n, f"{side}_{kind}"),
                        factor=10.0 if kind == "wall" else 1.5,
                        part=part,
                    )
                )
        if n < 5000:
            claims.append(
                Claim(
                    f"scale: kin / IR-SIM (CPU) at N = {n}",
                    BENCH,
                    cell((str(n),), 4, after=SCALE),
                    "python scripts/bench.py scale",
                    partial(scale_value, n, "ratio"),
                    factor=1.5,
                )
            )
    claims.append(
        Claim(
            "scale: peak RSS of a 1000-robot 600 s kinematic run, MB",
            BENCH,
            r"holds ([0-9]+) MB resident",
            "python scripts/bench.py scale",
            peak_rss,
            factor=1.25,
        )
    )
    return claims
