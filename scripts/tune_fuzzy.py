"""Fuzzy-DPSO tuning sweep (Tutuko et al. 2019 Fig. 8, Table II).

See lfbullet.studies.fuzzy_report.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lfbullet.studies.fuzzy_report import tune_main  # noqa: E402

if __name__ == "__main__":
    raise SystemExit(tune_main())
