"""Text a user wrote reaches OpenCV only in a drawable form (issue 25, class 9): a lone UTF-16
surrogate crashed the process (SIGSEGV in cv2.getTextSize while drawing topdown.png); other
non-ASCII text was drawn as '?'. Now: never a crash, accents and common symbols readable."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lfbullet.render import style

REPO = Path(__file__).resolve().parents[2]

HOSTILE = [
    "lone \ud800 high surrogate",
    "lone \udfff low surrogate",
    "\udc80\udcff surrogateescape bytes",
    "pair written apart \ud83d\ude00",
    "emoji 🤖🚀 and 日本語 and عربي",
    "line\nbreak\ttab\rreturn\x00nul\x1b[31mansi",
    "zero\u200bwidth\u200d joiner \ufeff bom \u202e rtl override",
    "e\u0301\u0301\u0301 stacked combining marks",
    "\x7f\x85\u2028\u2029 odd separators",
    "x" * 100_000,
    "",
]


@pytest.mark.parametrize("label", HOSTILE, ids=range(len(HOSTILE)))
def test_any_text_becomes_printable_ascii_that_opencv_draws(label):
    safe = style.drawable(label)
    assert safe.isascii() and safe.isprintable(), repr(safe)
    assert len(safe) <= style.MAX_LABEL_CHARS
    image = np.zeros((40, 200, 3), np.uint8)
    style.text(image, label, (2, 20))  # the raw label: text() makes it safe itself
    assert style.text_size(label)[0] >= 0
    assert style.wrap(label, 150, 0.45)
    assert 0.3 - 1e-9 <= style.fit_scale(label, 150, 0.75) <= 0.75


@pytest.mark.parametrize(
    ("label", "drawn"),
    [
        ("Größe", "Grosse"),
        ("café crème", "cafe creme"),
        ("Ångström", "Angstrom"),
        ("naïve façade", "naive facade"),
        ("ω = 2 rad/s, θ ≤ π", "omega = 2 rad/s, theta <= pi"),
        ("5 µm ± 2 – “ok”…", '5 um +/- 2 - "ok"...'),
        ("ﬁle²", "file2"),
        ("Łódź", "Lodz"),
        ("日本", "??"),
    ],
)
def test_non_ascii_is_drawn_readable_where_it_has_an_ascii_spelling(label, drawn):
    assert style.drawable(label) == drawn


def test_ascii_text_is_drawn_as_written():
    label = "swarm_crossing   dpso   seed 3 (x: 1.5 m; [ok])"
    assert style.drawable(label) is label or style.drawable(label) == label


def test_a_world_description_with_a_lone_surrogate_gets_its_topdown_picture(tmp_path):
    """The crash was a SIGSEGV inside OpenCV, so the run happens in its own process."""
    world = tmp_path / "w.yaml"
    world.write_text(
        "name: text_world\n"
        'description: "bad \\ud800 text, Größe – ω ≤ 3 µm “quoted” 日本 \\udfff"\n'
        "sim: {duration_s: 0.3, stop: duration, engine: kinematic}\n"
        "arena: {size: [1.0, 1.0]}\n"
        "robots: [{name: r1, role: wanderer, pose: [0.0, 0.0, 0.0]}]\n",
        encoding="utf-8",
    )
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "lfbullet.cli", str(world), "--out", str(out), "--quiet"],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(REPO)},
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, (proc.returncode, proc.stderr[-2000:])
    assert (out / "topdown.png").stat().st_size > 0
    assert "\\ud800" in (out / "world.yaml").read_text(encoding="utf-8")  # the original kept
