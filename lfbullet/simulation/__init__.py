"""The loop: observe -> decide -> act over an engine, the batches of robots it runs together,
and the recorder of every tick (docs/architecture.md §1)."""

from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.outcome import RunOptions, RunResult

__all__ = ["RunOptions", "RunResult", "Simulation"]
