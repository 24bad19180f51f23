"""Studies: curriculum stages, Optuna search, carry-over, evaluation."""
