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

from lfbullet.types import Message
from lfbullet.world.spec import RadioSpec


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
        distance = np.hypot(*(positions - positions[sender]).T)
        receivers = np.flatnonzero(distance <= self.spec.range_m)
        keep = self._rng.random(len(receivers)) >= self.spec.drop_prob
        message = Message(sender=self.names[sender], sent_t=t, payload=payload)
        for receiver, kept in zip(receivers, keep, strict=True):
            if receiver == sender:
                continue
            self.sent += 1
            if kept:
                self._in_flight.append((tick + self.delay_ticks, int(receiver), message))
            else:
                self.dropped += 1

    def deliver(self, tick: int) -> list[tuple[Message, ...]]:
        """Inboxes for tick ``tick``, one tuple per robot (oldest message first)."""
        inboxes: list[list[Message]] = [[] for _ in self.names]
        while self._in_flight and self._in_flight[0][0] <= tick:
            _, receiver, message = self._in_flight.popleft()
            inboxes[receiver].append(message)
        return [tuple(box) for box in inboxes]
