"""A Ctrl-C or SIGTERM that a run caught to end early and keep its results.

:meth:`Simulation.run <lfbullet.simulation.loop.Simulation.run>` ends on a KeyboardInterrupt and
returns what it recorded (marked interrupted), which is what one run wants. A study running its
simulations one after another in this process must stop there too, not start the next one:
the run notes the interrupt here and :func:`lfbullet.system.parallel.evaluate` checks after
each task. Standard library only; no signal handler is installed by this module.
"""

from __future__ import annotations

_caught = False


def note_caught() -> None:
    """A run ended early on a KeyboardInterrupt it caught."""
    global _caught
    _caught = True


def take_caught() -> bool:
    """Whether a run caught one since the last call (and forget it)."""
    global _caught
    caught, _caught = _caught, False
    return caught
