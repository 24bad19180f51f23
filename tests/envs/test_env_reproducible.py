"""Same spec, seed and platform give the same bits in separate processes (numpy backend).

Each process rolls the trees stage of the quadrotor study out with seeded random actions
(resets included), keeps a copy of every observation, reward, flag and info array, as a
logger would, and hashes them. The processes differ in ``PYTHONHASHSEED`` and BLAS threads,
and so in where the allocator puts arrays: numpy's SIMD ``arctan2`` once fell back to the C
library's last bits when its output landed next to a strided input (see
:func:`uavspec.sim.rotation.heading`), and the quadrotor's numbers then differed from run to
run by ~1e-16 within a few steps (this test failed in every try before the fix).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

ROLLOUT = """
import hashlib, sys
import numpy as np
import uavspec

env = uavspec.make_vec_env(sys.argv[1], 16, seed=0)
obs, _ = env.reset(seed=0)
rng = np.random.default_rng(0)
arrays = [obs.copy()]
for _ in range(100):
    obs, reward, terminated, truncated, infos = env.step(
        rng.uniform(-1.0, 1.0, (16, env.sim.action_size)).astype(np.float32)
    )
    arrays += [obs.copy(), reward.copy(), terminated.copy(), truncated.copy()]
    arrays += [infos["reward_vector"].copy(), infos["outcome"].astype(str)]
    arrays += [term.copy() for term in infos["reward_terms"].values()]
print(hashlib.sha256(b"".join(a.tobytes() for a in arrays)).hexdigest())
"""

SETTINGS = (
    {"PYTHONHASHSEED": "0", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"},
    {"PYTHONHASHSEED": "1"},
    {"PYTHONHASHSEED": "2", "OPENBLAS_NUM_THREADS": "2"},
)


def _rollout_digest(spec: Path, settings: dict[str, str]) -> str:
    env = {
        k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")
    }
    env.update(settings, UAVSPEC_SIM_BACKEND="numpy")
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    done = subprocess.run(
        [sys.executable, "-c", ROLLOUT, str(spec)],
        env=env,
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    return done.stdout.strip()


def test_numpy_rollouts_are_identical_across_processes() -> None:
    spec = ROOT / "specs" / "sujecki2026" / "trees.yaml"
    digests = [_rollout_digest(spec, settings) for settings in SETTINGS]
    assert len(set(digests)) == 1, digests
