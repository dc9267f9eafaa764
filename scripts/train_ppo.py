"""Train PPO (Stable-Baselines3, its default hyperparameters) on a world's Gymnasium env and
evaluate it: success rate and mean return over evaluation episodes, beside a policy that stands
still. Needs the ``rl-train`` extra (``pip install -e '.[rl-train]'``, CPU torch first).

    OMP_NUM_THREADS=1 nice python scripts/train_ppo.py --world rl_goal --steps 200000

Writes the trained model and a summary under --out (runs/ppo_<world> by default). With
``--evaluate DIR`` it trains nothing and evaluates DIR/model.zip instead. Evaluation episodes
use seeds 10000, 10001, ... (training starts at the world's seed): the deterministic policy,
standing still and uniformly random actions (seeded by --seed).
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, output_dir, run, script_parser

exit_on_interrupt(__name__)

import argparse  # noqa: E402 - the Namespace type
import json
import time
from pathlib import Path


def parse(argv: list[str] | None) -> argparse.Namespace:
    parser = script_parser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="rl_goal", help="world file or bundled world name")
    parser.add_argument(
        "--steps", type=count(most=10_000_000), default=200_000, help="training env steps"
    )
    parser.add_argument("--episodes", type=count(), default=20, help="evaluation episodes")
    parser.add_argument("--seed", type=int, default=0, help="training seed")
    parser.add_argument("--out", type=output_dir, default=None, help="output folder")
    parser.add_argument(
        "--random-start-goal",
        action="store_true",
        help="draw each episode's start pose and goal from its seed (make(random_start_goal=True))",
    )
    parser.add_argument(
        "--evaluate", type=Path, default=None, help="evaluate DIR/model.zip; train nothing"
    )
    return parser.parse_args(argv)


def evaluate(env, policy, episodes: int, first_seed: int) -> dict[str, float]:  # noqa: ANN001
    """Success rate and mean return of ``policy(observation) -> action`` over ``episodes``
    episodes with seeds first_seed, first_seed + 1, ..."""
    successes, returns, lengths = 0, [], []
    for k in range(episodes):
        observation, _ = env.reset(seed=first_seed + k)
        total, done, steps, info = 0.0, False, 0, {}
        while not done:
            observation, reward, terminated, truncated, info = env.step(policy(observation))
            total += float(reward)
            steps += 1
            done = terminated or truncated
        successes += bool(info.get("is_success"))
        returns.append(total)
        lengths.append(steps)
    return {
        "success_rate": successes / episodes,
        "mean_return": sum(returns) / episodes,
        "mean_length": sum(lengths) / episodes,
    }


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    try:
        import gymnasium
        import numpy as np
        import torch
        from stable_baselines3 import PPO
        from stable_baselines3.common.monitor import Monitor

        import lfbullet  # noqa: F401  (registers lfbullet/World-v0)
    except ImportError as exc:
        print(f"train_ppo: {exc}; install the rl-train extra", file=sys.stderr)
        return 2
    torch.set_num_threads(1)  # a small MLP: more threads only contend on a shared machine
    suffix = "_random" if args.random_start_goal else ""
    out = args.evaluate or args.out or Path("runs") / f"ppo_{Path(str(args.world)).stem}{suffix}"
    out.mkdir(parents=True, exist_ok=True)
    keywords = {"random_start_goal": True} if args.random_start_goal else {}
    summary: dict = {
        "world": str(args.world),
        "random_start_goal": args.random_start_goal,
        "seed": args.seed,
    }
    if args.evaluate is not None:
        model = PPO.load(args.evaluate / "model.zip", device="cpu")
        previous = args.evaluate / "summary.json"
        if previous.exists():  # keep the training's figures
            old = json.loads(previous.read_text())
            summary.update(
                {k: old[k] for k in ("steps", "train_wall_s", "train_cpu_s") if k in old}
            )
    else:
        env = Monitor(gymnasium.make("lfbullet/World-v0", world=args.world, **keywords))
        model = PPO("MlpPolicy", env, seed=args.seed, verbose=1, device="cpu")
        wall, cpu = time.perf_counter(), time.process_time()
        model.learn(total_timesteps=args.steps)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        model.save(out / "model.zip")
        env.close()
        summary.update(steps=args.steps, train_wall_s=round(wall, 1), train_cpu_s=round(cpu, 1))
    eval_env = gymnasium.make("lfbullet/World-v0", world=args.world, **keywords)
    trained = evaluate(
        eval_env, lambda o: model.predict(o, deterministic=True)[0], args.episodes, 10_000
    )
    still = evaluate(eval_env, lambda o: np.zeros(2, np.float32), args.episodes, 10_000)
    space = eval_env.action_space
    space.seed(args.seed)
    random = evaluate(eval_env, lambda o: space.sample(), args.episodes, 10_000)
    eval_env.close()
    summary.update(episodes=args.episodes, ppo=trained, stand_still=still, random=random)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    what = " (random start and goal)" if args.random_start_goal else ""
    steps = summary.get("steps", "?")
    print(f"world {args.world}{what}: PPO (SB3 defaults), {steps} steps, seed {args.seed}")
    if "train_wall_s" in summary:
        print(f"training: {summary['train_wall_s']:.0f} s wall, {summary['train_cpu_s']:.0f} s CPU")
    for name, result in (("PPO", trained), ("stand still", still), ("random", random)):
        print(
            f"{name:12s} success {result['success_rate']:.0%} of {args.episodes}, "
            f"mean return {result['mean_return']:.2f}, mean length {result['mean_length']:.0f}"
        )
    print(f"wrote {out / 'model.zip'} and {out / 'summary.json'}")
    return 0


if __name__ == "__main__":
    run(main)
