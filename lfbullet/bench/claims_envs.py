"""docs/envs.md's measured figures as claims (lfbullet/bench/claims.py): the vector env's
throughput (``scripts/bench_vector_env.py``, parsed from what it prints) and the two PPO runs
(``scripts/train_ppo.py``, read from the ``summary.json`` it writes). PPO needs the ``rl-train``
extra (torch, stable-baselines3) and 2–13 minutes of CPU per run; without the extra the claims
are skipped, not failed (``scripts/check_doc_numbers.py --only ppo:``).

Spreads: training is seeded (seed 0, torch on one thread, CPU), so a re-run on the same code and
library versions gives the same policy; the counts allow one episode of 20, the returns ±0.5 and
the episode lengths ±5 steps (another torch or SB3 version may move them), the CPU times ×1.5 and
the vector env's steps per CPU second ×2.5 (both load-sensitive), per wall second ×10 (the load's).
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tempfile
from functools import cache, partial
from pathlib import Path

from lfbullet.bench.doc_claim import REPO, Claim

ENVS = "docs/envs.md"
VECTOR = "nice python scripts/bench_vector_env.py --world rl_goal --copies 64 --steps 500"
PPO = ("--world", "rl_goal", "--steps", "200000", "--episodes", "20")
PPO_RANDOM = ("--random-start-goal", "--steps", "50000", "--episodes", "20")


def _script(name: str, *args: str) -> str:
    done = subprocess.run(
        [sys.executable, str(REPO / "scripts" / name), *args],
        check=True,
        capture_output=True,
        text=True,
    )
    return done.stdout


@cache
def vector_env() -> dict[str, float]:
    text = _script("bench_vector_env.py", "--world", "rl_goal", "--copies", "64", "--steps", "500")
    episodes = re.search(r"\((\d+) episodes ended\)", text)
    rates = re.search(r"(\d+) env steps per CPU second, (\d+) per wall second", text)
    assert episodes and rates, text
    return {
        "episodes": float(episodes.group(1)),
        "cpu": float(rates.group(1)),
        "wall": float(rates.group(2)),
    }


@cache
def ppo_summary(args: tuple[str, ...]) -> dict:
    import stable_baselines3  # noqa: F401  (the rl-train extra: skipped, not failed, without it)

    with tempfile.TemporaryDirectory() as tmp:
        _script("train_ppo.py", *args, "--out", tmp)
        return json.loads((Path(tmp) / "summary.json").read_text(encoding="utf-8"))


def ppo_value(args: tuple[str, ...], policy: str, key: str) -> float:
    summary = ppo_summary(args)
    if policy == "train":
        return float(summary[key])
    value = float(summary[policy][key])
    return value * summary["episodes"] if key == "success_rate" else value


def _ppo_claims(args: tuple[str, ...], command: str, label: str, texts: dict) -> list[Claim]:
    spreads = {"success_rate": (1.0, None), "mean_return": (0.5, None),
               "mean_length": (5.0, None), "train_cpu_s": (None, 1.5)}  # fmt: skip
    claims = []
    for (policy, key), pattern in texts.items():
        tolerance, factor = spreads[key]
        claims.append(
            Claim(
                f"ppo: {label}: {policy} {key.replace('_', ' ')}",
                ENVS,
                pattern,
                command,
                partial(ppo_value, args, policy, key),
                tolerance=tolerance,
                factor=factor,
                part=0,  # reads "−1.50" (a typographic minus) as -1.5
            )
        )
    return claims


def envs_claims() -> tuple[Claim, ...]:
    vector = [
        Claim(
            f"vector env: {what}",
            ENVS,
            pattern,
            VECTOR,
            partial(lambda key: vector_env()[key], key),
            tolerance=tolerance,
            factor=factor,
        )
        for what, pattern, key, tolerance, factor in (
            (
                "env steps per CPU second",
                r"\*\*(\d+) env steps per CPU second\*\*",
                "cpu",
                None,
                2.5,
            ),
            (
                "env steps per wall second",
                r"episodes ended\), (\d+) per wall second",
                "wall",
                None,
                10.0,
            ),
            ("episodes ended", r"vector steps, (\d+) episodes ended", "episodes", 0.0, None),
        )  # fmt: skip
    ]
    fixed = _ppo_claims(
        PPO,
        "OMP_NUM_THREADS=1 nice -n 10 python scripts/train_ppo.py --world rl_goal --steps 200000 "
        "--episodes 20",
        "rl_goal 200k",
        {
            (
                "ppo",
                "success_rate",
            ): r"the goal in (\d+) of 20 evaluation episodes \(100 %\) after 200k",
            ("ppo", "mean_return"): r"Mean return (-?[0-9.]+) \(mean episode 138",
            ("ppo", "mean_length"): r"\(mean episode (\d+) steps, 6\.9 s\)",
            ("stand_still", "mean_return"): r"against ([−-]?[0-9.]+) for standing still \(0 of 20",
            ("random", "mean_return"): r"and ([−-]?[0-9.]+) for uniformly random actions",
            ("train", "train_cpu_s"): r"Training took 3239 s wall and (\d+) s CPU",
        },
    )
    random = _ppo_claims(
        PPO_RANDOM,
        "OMP_NUM_THREADS=1 nice -n 10 python scripts/train_ppo.py --random-start-goal "
        "--steps 50000 --episodes 20",
        "random start and goal 50k",
        {
            ("ppo", "success_rate"): r"the goal in (\d+) of 20 evaluation episodes \(85 %\)",
            ("ppo", "mean_return"): r"Mean return (-?[0-9.]+) \(mean episode 89",
            ("ppo", "mean_length"): r"\(mean episode (\d+) steps\),",
            ("stand_still", "mean_return"): r"against ([−-]?[0-9.]+) standing still and",
            ("random", "mean_return"): r"standing still and ([−-]?[0-9.]+) random \(both 0 of 20\)",
            ("train", "train_cpu_s"): r"Training took \d+ s wall and (\d+) s CPU at load average",
        },
    )
    return (*vector, *fixed, *random)
