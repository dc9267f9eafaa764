"""Seed 000 Table III, Fig. 9 and Fig. 10 (after scripts/tune_fuzzy.py): runs/study_fuzzy/."""

from lfbullet.studies.fuzzy_report import study_main

if __name__ == "__main__":
    raise SystemExit(study_main())
