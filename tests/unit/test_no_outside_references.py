"""The repository points only at itself: no references to the design notes or the papers' text
that a clone does not have (cite docs/ files and papers by author and year instead)."""

from __future__ import annotations

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCANNED = ("lfbullet", "docs", "scripts", "worlds", "README.md")
# The names of outside files and sections, and "seed 00N" (our numbering of the four papers).
OUTSIDE = re.compile(
    r"ALGORITHMS §|DESIGN §|\.\./shared|/work/shared|DESIGN\.md|ALGORITHMS\.md|STYLE\.md"
)
SEED_NUMBER = re.compile(r"\bseed[ -]00\d\b", re.IGNORECASE)


def _texts():
    for name in SCANNED:
        path = REPO / name
        files = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
        for file in files:
            if "__pycache__" in file.parts or file.suffix in (".png", ".mp4", ".pyc"):
                continue
            yield file, file.read_text(encoding="utf-8", errors="replace")


def references(texts) -> list[str]:
    """``file:line: text`` of every outside reference in (path, text) pairs."""
    found = []
    for path, text in texts:
        for number, line in enumerate(text.splitlines(), 1):
            if OUTSIDE.search(line) or SEED_NUMBER.search(line):
                found.append(f"{path.relative_to(REPO)}:{number}: {line.strip()}")
    return found


def test_no_reference_to_files_outside_the_repository():
    assert references(_texts()) == []


def test_the_check_sees_each_kind_of_reference():
    planted = [
        "see ALGORITHMS §7",
        "(DESIGN §2)",
        "[design](../shared/DESIGN.md)",
        "reproduces seed 000 Fig. 5",
        "Seed-003 localization",
    ]
    found = references((REPO / "README.md", line) for line in planted)
    assert len(found) == len(planted)
    assert references([(REPO / "README.md", "docs/algorithms.md §7, Tutuko et al. 2019")]) == []


def test_docs_name_only_files_that_exist():
    """Links and `docs/x.md` mentions in the docs and README lead to files of the repository."""
    missing = []
    for path, text in _texts():
        if path.suffix != ".md":
            continue
        for target in re.findall(r"\]\(([^)#\s]+)", text):
            if not target.startswith("http") and not (path.parent / target).exists():
                missing.append(f"{path.relative_to(REPO)} -> {target}")
    assert missing == []
