"""The interval every study reports: a mean and the half-width of its 95 % Student-t interval.

scipy.stats is imported on the first interval, not with this module (half a second of CPU that
every script importing a study paid at start)."""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np


def interval95(values: Iterable[float], single_half: float = math.nan) -> tuple[float, float]:
    """(mean, half-width of the 95 % Student-t interval of the mean) of the finite ``values``;
    one value has ``single_half`` for its half-width, none gives (nan, nan)."""
    x = np.asarray([v for v in np.asarray(values, dtype=float).ravel() if math.isfinite(v)])
    if x.size == 0:
        return math.nan, math.nan
    if x.size == 1:
        return float(x[0]), single_half
    from scipy import stats

    half = stats.t.ppf(0.975, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size)
    return float(x.mean()), float(half)
