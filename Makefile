# The two commands: `make run` and `make test`. Both create .venv themselves.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
SPEC ?= specs/quickstart.yaml

.PHONY: setup run test lint typecheck unit bench bench-env bench-train sujecki2026 clean

setup: $(STAMP)

$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade "pip>=24"
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[dev]"
	touch $(STAMP)

run: setup
	$(BIN)/uavspec run $(SPEC)

lint: setup
	$(BIN)/ruff check uavspec tests runners
	$(BIN)/ruff format --check uavspec tests runners

typecheck: setup
	$(BIN)/mypy

unit: setup
	OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 $(BIN)/python -m pytest

test: lint typecheck unit

bench: bench-env bench-train

bench-env: setup
	$(BIN)/python -m pip install --quiet -c constraints.txt -c constraints-bench.txt -e ".[dev,bench]"
	OMP_NUM_THREADS=1 $(BIN)/python runners/bench_env.py --out reports/bench/env.md

bench-train: setup
	OMP_NUM_THREADS=1 $(BIN)/python runners/bench_train.py --out reports/bench/train.md

# The quadrotor study's reference report: the study (about 15 min on 2 cores), the observation
# ablation (about 10 min), the replay of the paper's settings (a few minutes), then the report.
sujecki2026: setup
	$(BIN)/uavspec run specs/sujecki2026/study.yaml --jobs 2 --no-report
	$(BIN)/python runners/sujecki2026_ablation.py --jobs 2
	$(BIN)/uavspec run specs/sujecki2026/replay.yaml --jobs 2 --no-report
	$(BIN)/python runners/sujecki2026_report.py --run runs/sujecki2026 --replay runs/sujecki2026-replay

clean:
	rm -rf $(VENV) runs
