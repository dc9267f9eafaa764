"""Team mates in the ranging ring: hits where a mate's radioed position says a mate stands are the
mate, not an obstacle, and are taken out of the scan (the formation followers' and the hybrid
stack's obstacle view)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from lfbullet.core.types import Pose2D, RangeScan


def without_mates(
    scan: RangeScan, pose: Pose2D, mates: list[tuple[float, float]], radius_m: float
) -> RangeScan:
    """The scan with hits on team mates (within ``radius_m`` of their radioed position) removed."""
    if not mates:
        return scan
    heading = scan.angles + pose.yaw
    reach = scan.origin_radius_m + scan.ranges
    hx, hy = pose.x + reach * np.cos(heading), pose.y + reach * np.sin(heading)
    m = np.asarray(mates)
    near = np.hypot(hx[:, None] - m[None, :, 0], hy[:, None] - m[None, :, 1]) < radius_m
    hits = scan.hits & ~np.any(near, axis=1)
    return replace(scan, hits=hits, ranges=np.where(hits, scan.ranges, scan.max_range_m))
