"""The compiled fleet game against its numpy reference: the same arrays to the bit (states,
observations, masks, rewards, statistics, ends) over random games, several layouts and N, the
score's order of summation, and the kernels' scalar helpers."""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fleet_states import BLUE, RED_AS, still, sure_game

from uavspec.fleet import _observe_kernel, _step_kernel, sim
from uavspec.fleet._tables import AS, wrap
from uavspec.fleet.config import FleetGame, Score
from uavspec.fleet.env import BatchedFleet
from uavspec.fleet.loader import load_fleet_game
from uavspec.fleet.observe import ENTITY_FEATURE_NAMES, SCALAR_NAMES, sample_commands
from uavspec.fleet.types import FleetState
from uavspec.sim import _jit

SPECS = Path(__file__).resolve().parents[2] / "specs" / "song2023"
RNG = np.random.default_rng
GAMES = {
    "small": FleetGame(),
    "full": load_fleet_game(SPECS / "game_full.yaml"),
    # fractional points and an odd clock: sums and times that do not come out round
    "fractional": FleetGame(
        decision_interval=17.0,
        substeps=3,
        time_limit=700.0,
        score=Score(fighter=15.1, destroyer=145.4, carrier=1000.3, loss_factor=0.7),
    ),
    # every missile hits and few slots: kills, sunk carriers, launches that wait
    "sure": sure_game(max_missiles=6, time_limit=900.0),
}


def _same(a: Any, b: Any) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    same_bytes = a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    return same_bytes and bool(np.array_equal(a, b))


def _record(env: BatchedFleet, observations: dict[str, Any]) -> dict[str, Any]:
    rec = {f.name: getattr(env.state, f.name) for f in fields(env.state)}
    for side, obs in observations.items():
        rec |= {f"{side}.{k}": v for k, v in obs._asdict().items()}
    return rec | {f"stats.{k}": v.copy() for k, v in env.stats.items()}


def _games(game: FleetGame, n: int, steps: int, backend: str) -> list[dict[str, Any]]:
    """Every array of ``steps`` decision steps of random masked commands; finished games and,
    every 7 steps, a random subset of games are reset."""
    with _jit.use_backend(backend):
        env = BatchedFleet(game, n, seed=11)
        rng = np.random.default_rng(12)
        obs = env.reset()
        out = [_record(env, obs)]
        for step in range(steps):
            out_step = env.step({side: sample_commands(obs[side], rng) for side in obs})
            obs = out_step.observations
            rec = _record(env, obs)
            rec |= {f"reward.{k}": v for k, v in out_step.rewards.items()}
            rec |= {f"terminated.{k}": v for k, v in out_step.terminated.items()}
            infos = {k: v for k, v in out_step.infos.items() if k != "stats"}
            out.append(rec | {f"infos.{k}": v for k, v in infos.items()})
            reset = env.done | ((step % 7 == 6) & (rng.random(n) < 0.3))
            if reset.any():
                obs = env.reset(reset)
                out.append(_record(env, obs))
    return out


@pytest.mark.parametrize("n", [1, 3, 8])
@pytest.mark.parametrize("name", GAMES)
def test_the_kernels_play_the_reference_games(name: str, n: int) -> None:
    compiled, reference = (_games(GAMES[name], n, 45, b) for b in ("numba", "numpy"))
    assert len(compiled) == len(reference)
    for k, (a, b) in enumerate(zip(compiled, reference, strict=True)):
        assert a.keys() == b.keys()
        differ = [key for key in a if not _same(a[key], b[key])]
        assert not differ, f"record {k}: {differ}"


def _four_losses(n: int) -> FleetState:
    """``n`` copies of a game in which red's two destroyers and two fighters are hit in the
    first substep (one hit short of sinking, sure missiles)."""
    s = still(GAMES["fractional"], {1: (-90_000.0, 5_000.0, 0.0), 2: (-90_000.0, -5_000.0, 0.0)})
    s.hits[0, 1:3] = GAMES["fractional"].ship.destroyer_hits - 1
    s.alive[0, 3:5] = True
    for slot, target in enumerate((1, 2, 3, 4)):
        s.m_active[0, slot], s.m_target[0, slot], s.m_shooter[0, slot] = True, target, BLUE + RED_AS
        s.m_time[0, slot], s.m_p_kill[0, slot], s.m_kind[0, slot] = 3.0, 1.0, AS
        s.m_x[0, slot], s.m_y[0, slot] = s.x[0, target] + 1000.0, s.y[0, target]
    shared = ("kind", "role", "side")
    return FleetState(
        **{
            f.name: getattr(s, f.name) if f.name in shared else np.repeat(getattr(s, f.name), n, 0)
            for f in fields(s)
        }
    )


def test_the_score_adds_the_points_in_numpys_order() -> None:
    """numpy's ``sum(axis=1)`` adds a side's lost points pairwise for one game and in order for
    more (145.4 + 145.4 + 15.1 + 15.1 comes out 321.0 or 321.00000000000006): the kernels too."""
    game = GAMES["fractional"]
    scores = {}
    for n in (1, 2):
        state = _four_losses(n)
        with _jit.use_backend("numpy"):
            reference, _ = sim.transition(game, state, np.zeros((n, 3)), np.zeros((n, 3)), RNG(0))
        with _jit.use_backend("numba"):
            compiled, _ = sim.transition(game, state, np.zeros((n, 3)), np.zeros((n, 3)), RNG(0))
        assert not reference.alive[:, 1:5].any()
        for f in fields(reference):
            assert _same(getattr(compiled, f.name), getattr(reference, f.name)), f.name
        scores[n] = reference.score[0, 1]
    assert scores[1] != scores[2]  # the case tells the two orders apart


def test_wrap_and_pairwise_follow_numpy() -> None:
    turns = np.array([0.0, -0.0, np.pi, -np.pi, 2 * np.pi, -2 * np.pi, 3 * np.pi, 1e6, -1e6])
    angles = np.concatenate([turns, np.nextafter(turns, np.inf), np.nextafter(turns, -np.inf)])
    angles = np.concatenate([angles, np.random.default_rng(0).uniform(-20.0, 20.0, 1000)])
    wrapped = np.array([_step_kernel._wrap(a) for a in angles])
    assert wrapped.tobytes() == wrap(angles).tobytes()
    values = np.random.default_rng(1).uniform(0.0, 1e3, 256)
    for n in range(1, 257):
        assert _step_kernel._pairwise(values, 0, n) == values[:n].sum()


def test_the_feature_columns_follow_the_names() -> None:
    k = _observe_kernel
    at = {name: ENTITY_FEATURE_NAMES.index(name) for name in ENTITY_FEATURE_NAMES}
    assert (at["kind_carrier"], at["role_none"], at["own"]) == (k.E_KIND, k.E_ROLE, k.E_OWN)
    assert (at["x"], at["cos_heading"], at["cooldown"]) == (k.E_X, k.E_COS, k.E_COOLDOWN)
    assert (at["mode_none"], at["decoy"], at["alive"]) == (k.E_MODE, k.E_DECOY, k.E_ALIVE)
    assert (len(ENTITY_FEATURE_NAMES), len(SCALAR_NAMES)) == (k.F, k.S)
