"""Which of a robot's rays may point into an interval of headings (the ray cast's aiming).

The ray cast (:func:`lfbullet.sim.raycast.cast`) tests a ray on a circle only if the ray is
aimed at it. It asks a fan for every ray of a robot whose heading may lie within a window of a
bearing; the fan may answer with more rays (a superset), never fewer, so the cast's result is
that of testing every ray. :class:`HeadingFan` bins any rays by heading; :class:`EvenFan`
computes the answer for the common case of every robot carrying the same even ring.
"""

from __future__ import annotations

import numpy as np

TURN = 2.0 * np.pi
_SECTORS = 32  # heading bins per robot in which the rays aimed at a shape are looked up


class HeadingFan:
    """Every robot's rays binned by heading into :data:`_SECTORS` sectors and sorted by
    (robot, sector), so the rays of one robot that may point into an interval of headings are
    one contiguous run (those of the sectors the interval overlaps: a superset)."""

    def __init__(self, headings: np.ndarray, owners: np.ndarray, n_robots: int) -> None:
        key = owners * _SECTORS + _sector(headings)
        counts = np.bincount(key, minlength=n_robots * _SECTORS)
        self.first = np.zeros(n_robots * _SECTORS + 1, dtype=np.intp)
        np.cumsum(counts, out=self.first[1:])
        if counts.max(initial=0) <= 1:  # one ray per sector (even rings): place, no sort
            self.order = np.empty(len(key), dtype=np.intp)
            self.order[self.first[key]] = np.arange(len(key))
        else:  # rays come robot by robot: a stable (merge) sort is quick on such runs
            self.order = np.argsort(key, kind="stable")

    def per_robot_max(self, values: np.ndarray) -> np.ndarray:
        """The largest of each robot's ray ``values`` (0 for a robot without rays)."""
        starts = self.first[:-1:_SECTORS]
        has = self.first[_SECTORS::_SECTORS] > starts
        out = np.zeros(len(starts))
        if has.any():
            out[has] = np.maximum.reduceat(values[self.order], starts[has])
        return out

    def aimed(
        self, robot: np.ndarray, bearing: np.ndarray, window: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """(ray, pair) for every ray of ``robot[p]`` whose heading may be within ``window[p]``
        of ``bearing[p]`` (angles in [-pi, pi]; a window of pi or more takes all its rays)."""
        lo, hi = bearing - window, bearing + window
        full = window >= np.pi
        base = robot * _SECTORS
        # The interval wraps at most once (window < pi): a main part inside [-pi, pi], and for
        # the few pairs whose interval wrapped round, the part beyond.
        first_sector = np.where(full, 0, _sector(np.maximum(lo, -np.pi)))
        last_sector = np.where(full, _SECTORS - 1, _sector(np.minimum(hi, np.pi)))
        start = [self.first[base + first_sector]]
        end = [self.first[base + last_sector + 1]]
        owner = [np.arange(len(robot))]
        wrapped = np.flatnonzero(~full & ((lo < -np.pi) | (hi > np.pi)))
        if len(wrapped):
            below = lo[wrapped] < -np.pi
            first_sector = np.where(below, _sector(lo[wrapped] + TURN), 0)
            last_sector = np.where(below, _SECTORS - 1, _sector(hi[wrapped] - TURN))
            start.append(self.first[base[wrapped] + first_sector])
            end.append(self.first[base[wrapped] + last_sector + 1])
            owner.append(wrapped)
        starts = np.concatenate(start)
        count = np.concatenate(end) - starts
        pair = np.repeat(np.concatenate(owner), count)
        within = np.arange(len(pair)) - np.repeat(np.cumsum(count) - count, count)
        return self.order[np.repeat(starts, count) + within], pair


def _sector(heading: np.ndarray) -> np.ndarray:
    """Sector index (0 .. _SECTORS - 1) of headings in [-pi, pi]."""
    sector = ((heading + np.pi) * (_SECTORS / TURN)).astype(np.intp)
    return np.minimum(sector, _SECTORS - 1)


class EvenFan:
    """Every robot's ``k`` rays spread evenly over the full turn, robot by robot: ray ``j`` of
    robot ``i`` is ray ``i k + j`` and heads ``h_i + j 2 pi / k`` (within :data:`EVEN_TOL`,
    modulo 2 pi), so the rays within a window are a run of ``j`` found by arithmetic (no bins)."""

    def __init__(self, first_headings: np.ndarray, k: int) -> None:
        self.first_headings = first_headings
        self.k = k

    @classmethod
    def of(cls, headings: np.ndarray, owners: np.ndarray, n_robots: int) -> EvenFan | None:
        """The even fan of these rays, or None if they are not every robot's even ring."""
        if n_robots == 0 or len(owners) % n_robots or len(owners) < 2 * n_robots:
            return None
        k = len(owners) // n_robots
        if not (owners.reshape(n_robots, k) == np.arange(n_robots)[:, None]).all():
            return None
        rows = headings.reshape(n_robots, k)
        off = rows - rows[:, :1] - (TURN / k) * np.arange(k)
        off -= TURN * np.round(off / TURN)
        if off.max() > EVEN_TOL or off.min() < -EVEN_TOL:
            return None
        return cls(headings[::k], k)

    def per_robot_max(self, values: np.ndarray) -> np.ndarray:
        """The largest of each robot's ray ``values``."""
        return values.reshape(-1, self.k).max(axis=1)

    def aimed(
        self, robot: np.ndarray, bearing: np.ndarray, window: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """As :meth:`HeadingFan.aimed`: the rays ``j`` with ``h + j 2 pi / k`` within the window
        (widened by the rays' tolerance), taken modulo ``k``."""
        k = self.k
        per_ray = k / TURN
        start = (bearing - window - self.first_headings[robot]) * per_ray
        first = np.ceil(start - _EVEN_SLACK)
        last = np.floor(start + 2.0 * window * per_ray + _EVEN_SLACK)
        full = window >= np.pi
        count = np.where(full, k, np.clip(last - first + 1.0, 0.0, k)).astype(np.intp)
        first = np.where(full, 0.0, first).astype(np.intp)
        pair = np.repeat(np.arange(len(robot)), count)
        within = np.arange(len(pair)) - np.repeat(np.cumsum(count) - count, count)
        j = np.remainder(np.repeat(first, count) + within, k)
        return np.take(robot, pair) * k + j, pair


EVEN_TOL = 1e-9  # rad: how far a ray of an even fan may be from its place on the ring
_EVEN_SLACK = 1e-6  # in rays: the windows' widening for the tolerance (far more than it)


def fan_of(headings: np.ndarray, owners: np.ndarray, n_robots: int) -> EvenFan | HeadingFan:
    """The fan of rays with ``headings`` in [-pi, pi) owned by ``owners`` (of ``n_robots``)."""
    even = EvenFan.of(headings, owners, n_robots)
    return even if even is not None else HeadingFan(headings, owners, n_robots)
