"""Re-forming the hybrid formation about a new leader (docs/hybrid.md, issue 26).

When a robot takes over the lead after a failure, its own slot is one of the wings: the
formation kept about it is one-sided (its far follower twice the spacing off its path), and one
slot may lie inside or behind the stopped body. The new leader re-forms instead: it takes the
failed leader's slot (the tip), the other working robots take the slots of the formation nearest
the tip, and which follower goes to which is the assignment of least total squared distance from
where they stand (the Hungarian method: Kuhn 1955, "The Hungarian method for the assignment
problem", Naval Research Logistics Quarterly 2; solved by ``scipy.optimize.linear_sum_assignment``).
The leader radios the assignment in its heartbeat (``TeamMessage.slots``); a follower takes the
slot its leader assigns it. The assignment is made once, when the robot takes over, and again
only when a working follower is counted stalled — never while the radio is out (a silent mate
keeps its slot: it may come back), so it does not swap slots back and forth.

:func:`reformed_pattern` is also the study's pattern for the formation error of a team that
re-forms (:mod:`lfbullet.studies.hybrid_metrics`).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import linear_sum_assignment

from lfbullet.agents.team_radio import TeamRadio
from lfbullet.core.se2 import rotate
from lfbullet.core.types import Pose2D

Slot = tuple[float, float]


def nearest_slots(pattern: list[Slot], tip: Slot, count: int) -> list[Slot]:
    """The tip and the ``count - 1`` other slots of ``pattern`` nearest it (ties: every slot
    as near as the last one kept, so the assignment chooses among them)."""
    others = sorted(
        {s for s in pattern if math.hypot(s[0] - tip[0], s[1] - tip[1]) > 1e-9},
        key=lambda s: (math.hypot(s[0] - tip[0], s[1] - tip[1]), s),
    )
    if count <= 1 or not others:
        return [tip]
    k = min(count - 1, len(others))
    edge = math.hypot(others[k - 1][0] - tip[0], others[k - 1][1] - tip[1])
    near = [s for s in others if math.hypot(s[0] - tip[0], s[1] - tip[1]) <= edge + 1e-9]
    return [tip, *near]


def reformed_pattern(pattern: list[Slot], tip: Slot, count: int) -> list[Slot]:
    """The ``count`` slots a team of ``count`` working robots re-forms into about ``tip``: the
    tip and the slots nearest it, ties broken by the slots' coordinates (the study's pattern;
    the robots break ties by distance, :func:`assign`)."""
    return nearest_slots(pattern, tip, count)[:count]


def assign(
    pattern: list[Slot], tip: Slot, leader: Pose2D, followers: dict[str, tuple[float, float]]
) -> dict[str, Slot]:
    """Slots for ``followers`` (name → world position) about a leader at ``leader`` holding
    ``tip``: of the slots nearest the tip, the assignment of least total squared distance
    between each follower's position in the leader's frame and its slot (ties by name)."""
    names = sorted(followers)
    if not names:
        return {}
    slots = nearest_slots(pattern, tip, len(names) + 1)[1:]
    if not slots:
        return {}
    where = np.array(
        [rotate(-leader.yaw, followers[n][0] - leader.x, followers[n][1] - leader.y) for n in names]
    ) + np.asarray(tip)
    cost = np.sum((where[:, None, :] - np.asarray(slots)[None, :, :]) ** 2, axis=-1)
    rows, cols = linear_sum_assignment(cost)
    return {names[i]: slots[j] for i, j in zip(rows, cols, strict=True)}


class Reform:
    """One robot's slot: its own from the world file until a leader re-forms the team."""

    def __init__(self, name: str, slot: Slot, enabled: bool) -> None:
        self.name, self.own, self.slot, self.enabled = name, slot, slot, enabled
        self.pattern: dict[str, Slot] = {name: slot}  # every robot's slot as first heard
        self.assigned: tuple[tuple[str, Slot], ...] = ()  # what it radios while leading
        self._took_over = -math.inf
        self._basis: frozenset[str] | None = None  # the followers of the last assignment

    def update(self, team: TeamRadio, pose: Pose2D) -> None:
        """Learn the pattern; as leader, re-assign after taking over or when a follower of the
        last assignment stalls; as follower, take the slot the leader assigns."""
        for mate_name, mate in team.mates.items():
            self.pattern.setdefault(mate_name, mate.slot)
        if not self.enabled:
            return
        if team.leader != self.name:
            self.assigned, self._basis = (), None
            leader = team.mates.get(team.leader) if team.leader is not None else None
            if leader is not None and team.virtual is None:
                mine = dict(leader.slots).get(self.name)
                if mine is not None:
                    self.slot = mine
            return
        working = frozenset(n for n, m in team.mates.items() if not m.stalled)
        if team.took_over_t == -math.inf:  # the first leader: the formation as it is
            if self._basis is None:
                self._basis = working
            stalled = self._basis - working
            if not stalled:
                return
        elif team.took_over_t == self._took_over:
            stalled = (self._basis or frozenset()) - working
            if not stalled:
                return
        self._took_over = team.took_over_t
        tip = self._tip(team)
        heard = {n: (m.pose.x, m.pose.y) for n, m in team.alive().items()}
        self._basis = frozenset(heard)
        slots = assign(list(self.pattern.values()), tip, pose, heard)
        self.slot = tip
        self.assigned = tuple(sorted(slots.items()))

    def _tip(self, team: TeamRadio) -> Slot:
        """The failed leader's slot (the formation's tip); this robot's own, if it led all
        along (a follower failed)."""
        failed = team.mates.get(team.failed_leader) if team.failed_leader is not None else None
        if failed is not None and team.took_over_t != -math.inf:
            return failed.slot
        return self.slot
