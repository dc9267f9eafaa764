"""What a study hands its command line: the text to show and the files it wrote.

Library code returns data and only scripts print (scripts/study_*.py print ``str(summary)``),
so every study ends its output the same way: its tables, then one ``wrote a, b, c`` line.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class StudySummary:
    """A finished study: ``text`` (its tables, as printed) and ``files`` (what it wrote)."""

    text: str
    files: tuple[Path, ...] = ()

    def __str__(self) -> str:
        """The text, then a line ``wrote a, b, c`` when the study wrote files."""
        if not self.files:
            return self.text
        return f"{self.text}\nwrote " + ", ".join(str(p) for p in self.files)
