"""One root seed -> one numpy Generator per component (docs/architecture.md §8).

Components ask for their generator by a stable name, e.g. ``"sensors/leader/ring"``. The stream a
name receives depends only on the root seed and the name, so adding a component never changes
another component's draws (which a spawn-order scheme would).
"""

from __future__ import annotations

import hashlib

import numpy as np


class RngBank:
    """Hands out independent, reproducible Generators keyed by component name."""

    def __init__(self, seed: int) -> None:
        self.seed = int(seed)
        self._issued: dict[str, np.random.Generator] = {}

    def get(self, name: str) -> np.random.Generator:
        """The generator for ``name``; the same object on repeated calls within a run."""
        if name not in self._issued:
            key = int.from_bytes(hashlib.sha256(name.encode()).digest()[:8], "little")
            self._issued[name] = np.random.default_rng(np.random.SeedSequence([self.seed, key]))
        return self._issued[name]


_STACKED = 64  # members from which a block is kept stacked rather than interleaved


class NormalBlocks:
    """Standard-normal noise for several members (robots), each from its own named stream.

    Every tick :meth:`next` returns ``sum(widths)`` draws: member ``i``'s ``widths[i]`` values come
    from ``generators[i]`` alone, so one robot's noise does not depend on which other robots exist
    or in what order. Draws are made ``block`` ticks at a time (a Generator fills an array in
    order, so this equals drawing tick by tick) to keep the per-tick cost one slice.
    """

    def __init__(
        self, generators: list[np.random.Generator], widths: list[int], block: int = 64
    ) -> None:
        self.generators = generators
        self.widths = widths
        self.block = block
        self._buffer = np.zeros((0, int(sum(widths))))
        self._row = 0
        self._skipped = 0

    def skip(self) -> None:
        """Pass over this tick's draws: they are made (and thrown away) only if a later tick
        is drawn, so a stream nobody reads costs nothing and one read later is unchanged."""
        self._skipped += 1

    def _pass_skipped(self) -> None:
        ticks, self._skipped = self._skipped, 0
        take = min(ticks, len(self._buffer) - self._row)
        self._row += take
        ticks -= take
        while ticks:  # beyond the buffer: draw whole ticks and drop them, a block at a time
            rows = min(ticks, self.block)
            for g, w in zip(self.generators, self.widths, strict=True):
                g.standard_normal((rows, w))
            ticks -= rows

    def next(self) -> np.ndarray:
        """This tick's draws, members concatenated in order (a view: read, do not keep)."""
        if self._skipped:
            self._pass_skipped()
        if self._row == len(self._buffer):
            self._buffer = self._draw_block()
            self._row = 0
        self._row += 1
        row = self._buffer[self._row - 1]
        return row.reshape(-1) if row.ndim > 1 else row

    def _draw_block(self) -> np.ndarray:
        """The next ``block`` ticks' draws, (block, sum(widths)) or (block, members, width)."""
        members = len(self.generators)
        if members >= _STACKED and len(set(self.widths)) == 1:
            # Many equal members: each draws straight into its slot of one stacked array (no
            # copies), each tick's row gathered when drawn, instead of interleaving the whole
            # block up front.
            stacked = np.empty((members, self.block, self.widths[0]))
            for g, slot in zip(self.generators, stacked, strict=True):
                g.standard_normal(out=slot)
            return stacked.transpose(1, 0, 2)
        blocks = [
            g.standard_normal((self.block, w))
            for g, w in zip(self.generators, self.widths, strict=True)
        ]
        return np.concatenate(blocks, axis=1) if blocks else np.zeros((self.block, 0))
