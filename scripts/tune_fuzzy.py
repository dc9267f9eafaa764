"""Fuzzy-DPSO tuning sweep (seed 000 Fig. 8, Table II): see lfbullet.studies.fuzzy_report."""

from lfbullet.studies.fuzzy_report import tune_main

if __name__ == "__main__":
    raise SystemExit(tune_main())
