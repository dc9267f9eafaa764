"""Generate the reference block of docs/envs.md: the observation layouts of two bundled worlds,
the action, and the reward terms with their default weights, from the code itself.

Run ``python -m lfbullet.envs.docs`` to rewrite the block (``--check`` only compares); a test
asserts the committed block equals :func:`render`, so the docs cannot drift from the code.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

from lfbullet.core.robot_model import EPUCK
from lfbullet.envs.core import env_world
from lfbullet.envs.observation import ObservationOptions, layout_of
from lfbullet.world.spec import RewardSpec, RlSpec

DOC_PATH = Path(__file__).resolve().parents[2] / "docs" / "envs.md"
BEGIN = "<!-- envs reference: python -m lfbullet.envs.docs -->"
END = "<!-- end of envs reference -->"

EXAMPLES = (("rl_goal", "solo"), ("static_simple", "leader"), ("static_simple", "f1"))


def _layout_table(world_name: str, robot: str) -> list[str]:
    world = env_world(world_name)
    layout = layout_of(world, robot, ObservationOptions())
    role = world.robot(robot).role
    lines = [
        f"#### `{world_name}`, robot `{robot}` ({role}): {len(layout)} entries",
        "",
        "| index | name | bounds | meaning |",
        "|---:|---|---|---|",
    ]
    for k, e in enumerate(layout.entries):
        lines.append(f"| {k} | `{e.name}` | [{e.low:g}, {e.high:g}] | {e.doc} |")
    return [*lines, ""]


def _reward_table() -> list[str]:
    lines = ["| term | default weight | unit | what it scores |", "|---|---:|---|---|"]
    for f in dataclasses.fields(RewardSpec):
        unit = f.metadata["unit"] or "—"
        lines.append(f"| `{f.name}` | {f.default:g} | {unit} | {f.metadata['doc']} |")
    for f in dataclasses.fields(RlSpec):
        if f.name != "reward":
            lines.append(f"| `{f.name}` | {f.default} | — | {f.metadata['doc']} |")
    return [*lines, ""]


def render() -> str:
    """The generated block, markers included."""
    lines = [
        BEGIN,
        "",
        "### Action",
        "",
        "`Box(-1, 1, (2,), float32)`: forward speed and turn rate as shares of the robot's limits "
        f"({EPUCK.max_speed_mps:.3f} m/s, {EPUCK.max_turn_rate:.2f} rad/s); values outside are "
        "clipped, NaN or infinite ones refused (`NonFiniteActionError`, a ValueError).",
        "",
        "### Reward terms (world key `rl`, make() keywords `reward_weights`, "
        "`terminate_on_goal`, `terminate_on_collision`)",
        "",
        *_reward_table(),
        "### Observation layouts (default options: `pose_estimate=True`, `range_bearing=False`)",
        "",
    ]
    for world_name, robot in EXAMPLES:
        lines += _layout_table(world_name, robot)
    return "\n".join([*lines, END])


def replaced(text: str) -> str:
    """``text`` with its generated block replaced by :func:`render`."""
    start, end = text.index(BEGIN), text.index(END) + len(END)
    return text[:start] + render() + text[end:]


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    text = DOC_PATH.read_text(encoding="utf-8")
    new = replaced(text)
    if "--check" in argv:
        return 0 if new == text else 1
    DOC_PATH.write_text(new, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
