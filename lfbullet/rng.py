"""One root seed -> one numpy Generator per component (DESIGN §8).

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
