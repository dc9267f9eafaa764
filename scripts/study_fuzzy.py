"""Tutuko et al. 2019 Table III, Fig. 9 and Fig. 10 (after scripts/tune_fuzzy.py).

Writes runs/study_fuzzy/.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lfbullet.studies.fuzzy_report import study_main  # noqa: E402

if __name__ == "__main__":
    raise SystemExit(study_main())
