"""Radio channel: broadcasts with range, drop probability and latency.

A message broadcast in tick k reaches every other robot within ``range_m`` (measured at send
time), unless dropped, in the inbox of tick ``k + max(1, ceil(latency / dt))``: agents think in
parallel, so nothing sent in a tick can be read in that same tick.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from lfbullet.core.types import Message
from lfbullet.world.sensor_spec import RadioSpec

_DENSE_PAIRS = 20_000  # up to this many (sender, robot) pairs dense distances are faster


class Radio:
    def __init__(
        self, spec: RadioSpec, names: list[str], control_dt: float, rng: np.random.Generator
    ) -> None:
        self.spec = spec
        self.names = names
        self.delay_ticks = max(1, math.ceil(spec.latency_s / control_dt - 1e-9))
        self._rng = rng
        self._in_flight: deque[tuple[int, int, Message]] = deque()  # (due tick, receiver, msg)
        self.sent = 0
        self.dropped = 0

    def send(
        self, tick: int, t: float, sender: int, payload: dict[str, Any], positions: np.ndarray
    ) -> None:
        """Broadcast ``payload`` from robot ``sender`` (positions: (N, 2) true, for range)."""
        self.send_all(tick, t, [sender], [payload], positions)

    def send_all(
        self,
        tick: int,
        t: float,
        senders: list[int],
        payloads: list[dict[str, Any]],
        positions: np.ndarray,
    ) -> None:
        """Broadcast every sender's payload at once (senders in increasing order).

        The same as calling :meth:`send` for each sender in turn, drop draws included, but the
        ranges of all senders are found together (a k-d tree once the team is large), so a
        tick in which all N robots broadcast costs O(N log N + pairs in range), not O(N²).
        """
        if not senders:
            return
        sender_xy = positions[senders]
        if len(senders) * len(positions) <= _DENSE_PAIRS:
            gap = np.hypot(*(sender_xy[:, None, :] - positions[None, :, :]).transpose(2, 0, 1))
            row, receiver = np.nonzero(gap <= self.spec.range_m)
        else:
            near = cKDTree(sender_xy).sparse_distance_matrix(
                cKDTree(positions), self.spec.range_m, output_type="ndarray"
            )
            order = np.lexsort((near["j"], near["i"]))
            row, receiver = near["i"][order], near["j"][order]
        keep = self._rng.random(len(row)) >= self.spec.drop_prob
        sender = np.asarray(senders)[row]
        other = receiver != sender
        self.sent += int(other.sum())
        self.dropped += int((other & ~keep).sum())
        messages = [
            Message(sender=self.names[s], sent_t=t, payload=p)
            for s, p in zip(senders, payloads, strict=True)
        ]
        due = tick + self.delay_ticks
        delivered = other & keep
        pairs = zip(row[delivered].tolist(), receiver[delivered].tolist(), strict=True)
        self._in_flight.extend((due, r, messages[k]) for k, r in pairs)

    @property
    def idle(self) -> bool:
        """Nothing in flight (every inbox of the next delivery would be empty)."""
        return not self._in_flight

    def deliver(self, tick: int) -> list[tuple[Message, ...]]:
        """Inboxes for tick ``tick``, one tuple per robot (oldest message first)."""
        inboxes: list[list[Message]] = [[] for _ in self.names]
        while self._in_flight and self._in_flight[0][0] <= tick:
            _, receiver, message = self._in_flight.popleft()
            inboxes[receiver].append(message)
        return [tuple(box) for box in inboxes]
