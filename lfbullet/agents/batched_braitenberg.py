"""The batched form of ``braitenberg``: every row's wheels from its own eight IR readings.

Row k is robot k's Braitenberg vehicle (Braitenberg, 1984, "Vehicles: experiments in synthetic
psychology"; the EPFL DIS course weights, docs/algorithms.md §3.2) fed only its own scan; the
law's own functions (:func:`~lfbullet.control.braitenberg.braitenberg_speeds` over
:class:`~lfbullet.control.braitenberg.IrRows`) do all rows at once, with the stack's defaults and
modes, so a batch drives exactly as its robots' agents do one by one.
"""

from __future__ import annotations

import numpy as np

from lfbullet.agents.batched import (
    BatchObservation,
    BatchOutput,
    BatchStack,
    ModeRows,
    register_batch,
)
from lfbullet.agents.braitenberg import Braitenberg
from lfbullet.control.braitenberg import IrRows, braitenberg_speeds

_MODES = np.array([Braitenberg.NO_IR, Braitenberg.WANDER], dtype=object)


@register_batch("braitenberg")
class BraitenbergBatch(BatchStack):
    """Rows with an IR scan wander (the law's wheels); rows without one stand still."""

    def tick(self, obs: BatchObservation) -> BatchOutput:
        n = len(obs.ticks)
        max_speed = self.contexts[0].geometry.max_wheel_speed
        due = np.zeros(n, dtype=bool) if obs.ir_due is None else obs.ir_due
        wheels = np.zeros((n, 2))
        if due.all():
            assert obs.ir_ranges is not None and obs.ir_hits is not None
            wheels = braitenberg_speeds(IrRows(obs.ir_ranges, obs.ir_hits), self.params, max_speed)
        elif due.any():
            assert obs.ir_ranges is not None and obs.ir_hits is not None
            scans = IrRows(obs.ir_ranges[due], obs.ir_hits[due])
            wheels[due] = braitenberg_speeds(scans, self.params, max_speed)
        return BatchOutput(wheels, ModeRows(_MODES, due.astype(np.intp)), np.full((n, 3), np.nan))
