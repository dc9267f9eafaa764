"""One number a doc states (:class:`Claim`) and its re-measurement (:func:`check`); the list of
claims is ``lfbullet.bench.claims.CLAIMS``."""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from lfbullet.system.files import DATA_ROOT

REPO = DATA_ROOT
CELL_NUMBER = r"([-+]?[0-9][0-9,]*(?:\.[0-9]+)?(?:e[-+]?[0-9]+)?)"


def numbers(text: str) -> list[float]:
    """Every number in ``text`` in order ("−" read as a minus sign, "224,301" as one number)."""
    plain = text.replace("−", "-")
    return [float(m.replace(",", "")) for m in re.findall(CELL_NUMBER, plain)]


@lru_cache(maxsize=32)
def _normalised(path: Path, mtime_ns: int) -> str:
    """The doc's text on one line (runs of whitespace as one space); re-read when it changes."""
    return " ".join(path.read_text(encoding="utf-8").split())


@dataclass(frozen=True)
class Claim:
    """One number in a doc: where (``doc``, ``pattern`` with one group), what produced it
    (``command``), how to re-measure it (``measure``, returning the value; a pattern with two
    groups reads a range such as ``8–9``, stated as its middle) and its spread:
    ``tolerance`` (absolute) or ``factor`` (the re-run within [doc / factor, doc × factor]).
    With ``part``, the pattern's one group is a whole table cell such as ``3 / 2 / 2`` and the
    number stated is its ``part``-th (0-based)."""

    name: str
    doc: str
    pattern: str
    command: str
    measure: Callable[[], float]
    tolerance: float | None = None
    factor: float | None = None
    cheap: bool = False
    part: int | None = None

    def stated(self, root: Path = REPO) -> float:
        """The number as the doc states it now (ValueError when the doc no longer says it)."""
        path = root / self.doc
        text = _normalised(path, path.stat().st_mtime_ns)
        match = re.search(self.pattern, text)
        if match is None:
            raise ValueError(f"{self.doc}: {self.name}: the doc no longer states this number")
        if self.part is not None:
            found = numbers(match.group(1))
            if len(found) <= self.part:
                raise ValueError(f"{self.doc}: {self.name}: the cell has no number {self.part}")
            return found[self.part]
        return float(np.mean([float(g) for g in match.groups()]))  # a range "8–9": its middle

    def holds(self, stated: float, measured: float) -> bool:
        if not np.isfinite(measured):
            return False
        if self.factor is not None:
            return stated / self.factor <= measured <= stated * self.factor
        assert self.tolerance is not None
        return abs(measured - stated) <= self.tolerance


@dataclass(frozen=True)
class Check:
    claim: Claim
    stated: float
    measured: float
    skipped: str = ""
    """Why the claim was not re-measured (an optional package its command needs is missing)."""
    note: str = ""
    """Why the re-run has no value (its table lacks the doc's row): the claim drifted."""

    @property
    def ok(self) -> bool:
        return self.claim.holds(self.stated, self.measured)

    def line(self) -> str:
        spread = (
            f"within ×{self.claim.factor:g}"
            if self.claim.factor is not None
            else f"within ±{self.claim.tolerance:g}"
        )
        if self.skipped:
            return (
                f"{'skipped':8s} {self.claim.doc}: {self.claim.name}: doc {self.stated:g}, "
                f"not re-run: {self.skipped} ({self.claim.command})"
            )
        verdict = "ok" if self.ok else "DRIFTED"
        if self.note:
            return (
                f"{verdict:8s} {self.claim.doc}: {self.claim.name}: doc {self.stated:g}, "
                f"re-run: {self.note} ({self.claim.command})"
            )
        return (
            f"{verdict:8s} {self.claim.doc}: {self.claim.name}: doc {self.stated:g}, re-run "
            f"{self.measured:.4g} ({spread}; {self.claim.command})"
        )


def check(claim: Claim, root: Path = REPO) -> Check:
    """Re-measure ``claim``; a measurement whose optional package is not installed (the bench,
    rl-train or video extra) is skipped, not failed."""
    stated = claim.stated(root)
    try:
        measured = claim.measure()
    except ModuleNotFoundError as missing:
        return Check(claim, stated, float("nan"), f"needs {missing.name}")
    except ValueError as absent:  # the study's table has no such row or column
        return Check(claim, stated, float("nan"), note=str(absent))
    return Check(claim, stated, measured)
