"""Which robots the loop runs as a batch, and one tick of every batch.

Robots run as one batch (:mod:`lfbullet.agents.batched`) when their stack has a batched
form and they share its parameters, their estimator (one with a batched form) and their
sensors, drive by wheel speed, and the world has no faults (faults act on each robot's
observation and can take a robot out; those runs go robot by robot). A batch's rows are
stacked from the robots' own observations, so each row holds that robot's readings only.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from functools import partial

import numpy as np

from lfbullet.agents.base import Agent
from lfbullet.agents.batched import BatchEstimator, BatchObservation, BatchStack, batch_form
from lfbullet.agents.budget import Budget
from lfbullet.core.types import AgentOutput, Observation
from lfbullet.world.spec import WorldSpec

MIN_BATCH = 2  # a single robot runs its own agent (the same code with one row)


class Batch:
    """Robots ``rows`` (world order) running one :class:`BatchStack` with ``rays``-ray rings."""

    def __init__(self, rows: list[int], stack: BatchStack, names: list[str], rays: int) -> None:
        self.rows = rows
        self.rows_index = np.asarray(rows, dtype=int)
        self.stack = stack
        self.names = names
        self.rays = rays


def build_batches(world: WorldSpec, agents: Sequence[Agent]) -> list[Batch]:
    """The batches of ``world`` (robots not in one keep their own agents)."""
    if world.faults:
        return []
    groups: dict[tuple[str, ...], list[int]] = {}
    for i, robot in enumerate(world.robots):
        spec = world.agents[robot.role]
        batched = batch_form(spec.stack) is not None and BatchEstimator.batched(spec.estimator)
        if not batched or robot.drive != "velocity":
            continue
        key = (
            spec.stack,
            repr(spec.params),
            spec.estimator,
            repr(spec.estimator_params),
            repr(world.sensors_for(robot.role)),
        )
        groups.setdefault(key, []).append(i)
    batches = []
    for (stack, *_), rows in groups.items():
        form = batch_form(stack)
        if len(rows) < MIN_BATCH or form is None:
            continue
        contexts = [agents[i].context for i in rows]
        ring = contexts[0].ring
        rays = 0 if ring is None else (len(ring.angles) if ring.angles else ring.rays)
        names = [world.robots[i].name for i in rows]
        batches.append(Batch(rows, form(contexts, agents[rows[0]].params), names, rays))
    return batches


def tick_batches(
    batches: Sequence[Batch],
    observations: Sequence[Observation | None],
    external: Collection[str],
    budget: Budget,
) -> dict[int, AgentOutput]:
    """Every batch's outputs this tick, by robot index; a batch's CPU time is shared out.

    Robots named in ``external`` are driven by the caller: their outputs are left out, and a
    batch whose robots are all external does not tick at all (the RL vector env drives every
    copy: its stacks' work would be thrown away). In a mixed batch the external rows still
    tick (rows never see each other).
    """
    outputs: dict[int, AgentOutput] = {}
    for batch in batches:
        if all(name in external for name in batch.names):
            continue
        rows = [observations[i] for i in batch.rows]
        present = [o for o in rows if o is not None]
        if len(present) != len(rows):  # batches are built only for worlds without faults
            raise RuntimeError("a robot of a batch was removed; batches run only without faults")
        obs = BatchObservation.of(present, batch.rays)
        result = budget.measure_batch(batch.rows_index, partial(batch.stack.tick, obs))
        for i, name, out in zip(batch.rows, batch.names, result.rows(), strict=True):
            if name not in external:
                outputs[i] = out
    return outputs
