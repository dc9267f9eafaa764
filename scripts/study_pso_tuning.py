#!/usr/bin/env python3
"""PSO tuning study (Fig. 5: hand-tuned vs PSO-tuned on held-back seeds; --noise: noise
resistance vs plain PSO at equal budgets): see lfbullet/studies/pso_tuning.py.

nice python scripts/study_pso_tuning.py [--seeds 10] [--noise] [--workers 2] [--out DIR]
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lfbullet.studies.pso_tuning import main  # noqa: E402

if __name__ == "__main__":
    raise SystemExit(main())
