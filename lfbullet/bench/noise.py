"""Cost of per-robot sensor noise streams against one shared stream per sensor kind.

Each robot draws its ring, IR, accelerometer and GPS noise from its own stream
(``sensors/<robot>/<sensor>``, :class:`lfbullet.core.rng.NormalBlocks`), so one robot's noise does
not change when robots are added or reordered. The baseline is what that replaced: one Generator per
sensor kind drawing every robot's noise in one call per tick. Both are timed on the same draws
(16 ring rays, 8 IR, 2 accelerometer and 2 GPS values per robot per tick), best of 7 repeats, on the
process's CPU time.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from lfbullet.core.rng import NormalBlocks, RngBank

WIDTHS = {"ring": 16, "ir": 8, "accel": 2, "gps": 2}
COUNTS = (5, 20, 100)
TICKS = 640  # ten refills of a 64-tick block


def _per_tick_us(draw: Callable[[], object], repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(TICKS):
            draw()
        best = min(best, (time.process_time() - start) / TICKS)
    return best * 1e6


def measure(n: int, repeats: int = 7) -> tuple[float, float]:
    """(per-robot streams, shared streams) µs per tick for ``n`` robots."""
    bank = RngBank(0)
    shared = {k: bank.get(f"sensors/{k}") for k in WIDTHS}
    blocks = [
        NormalBlocks([bank.get(f"sensors/r{i}/{k}") for i in range(n)], [w] * n)
        for k, w in WIDTHS.items()
    ]

    def per_robot() -> None:
        for block in blocks:
            block.next()

    def one_per_kind() -> None:
        for kind, width in WIDTHS.items():
            shared[kind].normal(0.0, 1.0, n * width)

    return _per_tick_us(per_robot, repeats), _per_tick_us(one_per_kind, repeats)


def run(quick: bool) -> str:
    rows = [
        "## Sensor noise: per-robot streams vs one stream per sensor kind",
        "",
        "Ring (16 rays), IR (8), accelerometer (2) and GPS (2) draws per robot and tick; per-robot",
        "streams drawn 64 ticks at a time. µs per control tick, best of 7.",
        "",
        "| robots | per-robot streams (µs) | one per kind (µs) |",
        "|---:|---:|---:|",
    ]
    for n in COUNTS[:2] if quick else COUNTS:
        ours, shared = measure(n, 3 if quick else 7)
        rows.append(f"| {n} | {ours:.1f} | {shared:.1f} |")
    return "\n".join(rows) + "\n"
