"""What the environments refuse, each a ValueError subclass whose message says what is wrong."""

from __future__ import annotations


class EnvClosedError(ValueError):
    """step(), reset() or render() on an environment after close()."""


class EnvNotResetError(ValueError):
    """step() before the first reset()."""


class NonFiniteActionError(ValueError):
    """An action holding NaN or an infinity (a policy that diverged)."""


class ActionShapeError(ValueError):
    """An action that is not two numbers (normalised forward speed and turn rate)."""


class AgentNamesError(ValueError):
    """A PettingZoo step whose actions miss live agents or name agents that are not live."""
