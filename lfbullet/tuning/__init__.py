"""Off-board PSO tuning of controller parameters by simulation: tuning files (scripts/tune.py),
their fitness functions, checkpoints and reports, and the step-response problem of the fuzzy
study (docs/tuning.md)."""
