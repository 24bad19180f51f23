# The two commands: `make run` and `make test`. Both create .venv themselves.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
SPEC ?= specs/quickstart.yaml

.PHONY: setup run test lint typecheck unit bench bench-env bench-game bench-train quickstart-report pursuit-report sujecki2026 sujecki2026-report chen2024 chen2024-report kallstrom2020 kallstrom2020-report kallstrom2020-airstrike song2023 song2023-regime song2023-report clean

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

bench: bench-env bench-game bench-train

bench-env: setup
	$(BIN)/python -m pip install --quiet -c constraints.txt -c constraints-bench.txt -e ".[dev,bench]"
	OMP_NUM_THREADS=1 $(BIN)/python runners/bench_env.py --out reports/bench/env.md

# A 1-vs-1 game (point masses, quadrotors) beside VMAS simple_tag (torch CPU) and MPE2
# simple_tag_v3, one thread each: about 2 min. Writes reports/bench/game.md and game.json.
bench-game: setup
	$(BIN)/python -m pip install --quiet -c constraints.txt -c constraints-bench.txt -e ".[dev,bench]"
	OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 NUMBA_NUM_THREADS=1 $(BIN)/python runners/bench_game.py --out reports/bench/game.md

# uavspec PPO vs SB3 PPO (rl-zoo3 conventions, matched settings), 5 seeds: about 5 min on 2 cores.
# Writes reports/bench/train.json, train.md and plots/; `--render-only` rebuilds the last two.
bench-train: setup
	OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 $(BIN)/python runners/bench_train.py

# The quadrotor study's reference report (about 100 min on 2 cores): the study, its
# noise-randomised and equal-budget variants, the observation ablation, the study with the
# paper's sensing, the replay of the paper's settings; then the report, the noise sweep of the
# committed policies, and the report again with it.
sujecki2026: setup
	$(BIN)/uavspec run specs/sujecki2026/study.yaml --jobs 2 --no-report
	$(BIN)/uavspec run specs/sujecki2026/noise_dr.yaml --jobs 2 --no-report
	$(BIN)/uavspec run specs/sujecki2026/equal_budget.yaml --jobs 2 --no-report
	$(BIN)/python runners/sujecki2026_ablation.py --jobs 2
	$(BIN)/uavspec run specs/sujecki2026/paper_sensing.yaml --jobs 2 --no-report
	$(BIN)/uavspec run specs/sujecki2026/replay.yaml --jobs 2 --no-report
	$(MAKE) sujecki2026-report

sujecki2026-report: setup
	$(BIN)/python runners/sujecki2026_report.py
	$(BIN)/python runners/sujecki2026_noise.py \
	  --checkpoint ppo=reports/sujecki2026/checkpoints/ppo.pt \
	  --checkpoint ppo_noise_dr=reports/sujecki2026/checkpoints/ppo_noise_dr.pt
	$(BIN)/python runners/sujecki2026_report.py --render-only

# The quickstart reference report: the study, its rendered report and the files it was read from.
quickstart-report: setup
	$(BIN)/uavspec run specs/quickstart.yaml --out runs/quickstart --no-report
	$(BIN)/uavspec report runs/quickstart --out reports/quickstart
	cp runs/quickstart/results.json runs/quickstart/manifest.json reports/quickstart/

# The attacker/defender study (Chen et al. 2024): the original and the redesigned rewards, 3
# training seeds each (500 games per run), 2 runs at a time, then reports/chen2024/README.md.
chen2024: setup
	$(BIN)/python runners/chen2024.py --seeds 0 1 2 --jobs 2

chen2024-report: setup
	$(BIN)/python runners/chen2024_report.py

# The reconnaissance study of Källström & Heintz (2020): 6 variants (Fix5/10/20, Cur1-3) x 5
# seeds of MADDPG (400k env steps each), 2 runs at a time, then reports/kallstrom2020/README.md.
kallstrom2020: setup
	OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 $(BIN)/python runners/kallstrom2020.py --seeds 0 1 2 3 4 --jobs 2

kallstrom2020-report: setup
	$(BIN)/python runners/kallstrom2020_report.py

# The airstrike of Källström & Heintz (2020): MADDPG and independent DDPG x 5 seeds (500k env
# steps each), 2 runs at a time, then reports/kallstrom2020/airstrike/README.md (Table III).
kallstrom2020-airstrike: setup
	OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 $(BIN)/python runners/kallstrom2020_airstrike.py --seeds 0 1 2 3 4 --jobs 2

# The multi-agent quickstart: both sides of a 1-vs-1 pursuit learn at the same time (~1 min).
pursuit-report: setup
	rm -rf runs/pursuit_1v1
	$(BIN)/uavspec run specs/pursuit_1v1.yaml --out runs/pursuit_1v1 --jobs 2 --no-report
	$(BIN)/uavspec report runs/pursuit_1v1 --out reports/pursuit_1v1
	cp runs/pursuit_1v1/results.json runs/pursuit_1v1/manifest.json reports/pursuit_1v1/

# The air-sea self-play study (Song et al. 2023): 9 variants x 3 seeds of behaviour cloning and
# self-play PPO, then the rules against the panel and a league; about 35 min on 2 cores.
# Writes reports/song2023/ (its README from the committed files: song2023-report).
song2023: setup
	OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 $(BIN)/python runners/song2023.py --jobs 2

# clip vs clip2 at large updates: 6 runs (3 seeds each), outside the study's budget.
song2023-regime: setup
	OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 $(BIN)/python runners/song2023.py --jobs 2 --regime

song2023-report: setup
	$(BIN)/python runners/song2023_report.py

clean:
	rm -rf $(VENV) runs
