"""The radio messages the bundled stacks send, one frozen dataclass per kind, and how a stack
notes a message it cannot read.

Every kind carries the sender's pose estimate, so any stack can place the sender (the route
planner takes team mates out of its scan that way). What else a stack needs it reads from the
kinds that carry it: a follower needs its leader's twist (:class:`StateMessage` or
:class:`TeamMessage`), the hybrid formation's election needs :class:`TeamMessage`. A message of
another kind is not silently skipped: the stack notes it in :class:`RadioWarnings`, and the run
lists the note once under ``warnings`` in results.json (a leader whose stack sends nothing a
follower can read would otherwise leave the follower waiting with no error).
"""

from __future__ import annotations

from dataclasses import dataclass

from lfbullet.core.types import Message, Pose2D, Twist


@dataclass(frozen=True, slots=True)
class StateMessage:
    """A robot's pose estimate and its (saturated) command: what leaders send every tick."""

    pose: Pose2D
    twist: Twist


@dataclass(frozen=True, slots=True)
class RankMessage:
    """A formation follower's pose estimate and its rank (hops from the leader), which the
    followers' queue uses to give way (docs/route_planning.md)."""

    pose: Pose2D
    rank: int


@dataclass(frozen=True, slots=True)
class TeamMessage:
    """A hybrid-formation robot's state for the election, failure detection and the virtual
    leader (docs/hybrid.md): pose, command, formation slot, cruise speed, the leader it follows,
    the mates it counts as failed and, from a leader that re-formed the team, each follower's
    slot."""

    pose: Pose2D
    twist: Twist
    slot: tuple[float, float]
    cruise: float
    leader: str | None
    failed: tuple[str, ...]
    slots: tuple[tuple[str, tuple[float, float]], ...] = ()  # a re-forming leader's assignment


RadioMessage = StateMessage | RankMessage | TeamMessage
KINDS: tuple[type, ...] = (StateMessage, RankMessage, TeamMessage)


def pose_of(message: Message) -> Pose2D | None:
    """The sender's pose from any bundled kind (None for a payload of another kind)."""
    payload = message.payload
    return payload.pose if isinstance(payload, KINDS) else None


def twist_of(message: Message) -> Twist | None:
    """The sender's command where its kind carries one (None otherwise)."""
    payload = message.payload
    return payload.twist if isinstance(payload, StateMessage | TeamMessage) else None


class RadioWarnings:
    """A stack's notes of messages it could not read: each (sender, kind) once per run."""

    def __init__(self, reader: str) -> None:
        self.reader = reader  # the stack, and what it reads, for the note
        self._seen: set[tuple[str, str]] = set()
        self._new: list[str] = []

    def note(self, message: Message, needs: str) -> None:
        """``message`` could not be read because the stack ``needs`` something it lacks."""
        kind = type(message.payload).__name__
        if (message.sender, kind) in self._seen:
            return
        self._seen.add((message.sender, kind))
        self._new.append(
            f"radio: {self.reader} cannot read a {kind} from {message.sender} (needs {needs})"
        )

    def take(self) -> tuple[str, ...]:
        """The notes made since the last call (for this tick's AgentOutput.warnings)."""
        if not self._new:
            return ()
        new, self._new = tuple(self._new), []
        return new
