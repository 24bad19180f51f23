"""One policy on one evaluation scenario, with its fixed layouts and layout-aware interval.

A scenario with ``layouts = L`` runs ``episodes / L`` episodes on each of ``L`` fixed tree
layouts. Layout ``l`` has ``scenario.obstacles.layout_seed = layout_seed(seed, name, l)`` and
its own env seed (its start and target draws), both derived from the evaluation seed and the
scenario's name only: every algorithm and every training seed meets the same layouts. The
episodes of all layouts are pooled into one summary; the success interval is the cluster
bootstrap over layouts (:mod:`uavspec.study.bootstrap`). Without layouts the scenario's spec
keeps its own layout rule and the interval is Wilson's: over independent episodes with a new
random layout each, or (``wilson_one_layout``) over the starts of its one fixed
``layout_seed``, which says nothing about other layouts.
"""

from __future__ import annotations

import hashlib
from typing import Any, Protocol

import numpy as np

from uavspec.envs.factory import make_vec_env
from uavspec.envs.stages import apply_to_spec
from uavspec.errors import CompatibilityError
from uavspec.study.bootstrap import LAYOUT_METHOD, ONE_LAYOUT_METHOD, layout_interval
from uavspec.study.evaluate import Episodes, run_episodes, summarise
from uavspec.study.plan import PlannedScenario

LAYOUT_SEED_PATH = "scenario.obstacles.layout_seed"


class Policy(Protocol):
    observation_size: int
    action_size: int

    def act(self, obs: np.ndarray, *, deterministic: bool = ...) -> np.ndarray: ...


def _word(name: str) -> int:
    return int.from_bytes(hashlib.sha256(name.encode()).digest()[:4], "little")


def layout_seeds(seed: int, name: str, layouts: int) -> list[tuple[int, int]]:
    """``(layout_seed, env_seed)`` of each layout of scenario ``name`` under evaluation seed
    ``seed`` (31-bit, NumPy SeedSequence hashing of ``(seed, name, l, 0 | 1)``)."""

    def derive(*words: int) -> int:
        return int(np.random.SeedSequence(list(words)).generate_state(1)[0] % (2**31 - 1))

    word = _word(name)
    return [
        (derive(seed, word, index, 0), derive(seed, word, index, 1)) for index in range(layouts)
    ]


def _episodes(
    policy: Policy,
    scenario: PlannedScenario,
    spec_overrides: dict[str, Any],
    *,
    seed: int,
    num_envs: int,
    episodes: int,
    deterministic: bool,
    trajectories: int,
) -> Episodes:
    spec = apply_to_spec(scenario.spec, spec_overrides, f"evaluation.scenarios.{scenario.name}")
    env = make_vec_env(spec, num_envs, seed=seed)
    sizes = (int(env.sim.observation_size), int(env.sim.action_size))
    if sizes != (policy.observation_size, policy.action_size):
        env.close()
        raise CompatibilityError(
            f"the evaluation scenario {scenario.name!r} has {sizes[0]} observations and "
            f"{sizes[1]} actions, the policy {policy.observation_size} and {policy.action_size}"
        )
    try:
        return run_episodes(
            env,
            lambda obs: policy.act(obs, deterministic=deterministic),
            episodes,
            trajectories=trajectories,
        )
    finally:
        env.close()


def _layout_runs(
    policy: Policy,
    scenario: PlannedScenario,
    *,
    seed: int,
    num_envs: int,
    deterministic: bool,
    trajectories: int,
) -> tuple[Episodes, list[dict[str, int]]]:
    """The pooled episodes of every fixed layout of ``scenario`` and each layout's counts."""
    assert scenario.layouts is not None
    per = scenario.episodes // scenario.layouts
    runs, counts = [], []
    for index, (layout, env_seed) in enumerate(layout_seeds(seed, scenario.name, scenario.layouts)):
        run = _episodes(
            policy, scenario, {LAYOUT_SEED_PATH: layout}, seed=env_seed,
            num_envs=min(num_envs, per), episodes=per, deterministic=deterministic,
            trajectories=trajectories if index == 0 else 0,
        )  # fmt: skip
        runs.append(run)
        wins = sum(1 for row in run.rows if row[0] == "success")
        counts.append(
            {
                "layout_seed": layout,
                "env_seed": env_seed,
                "episodes": len(run.rows),
                "successes": wins,
            }
        )
    first = runs[0]
    rows = [row for run in runs for row in run.rows]
    return Episodes(rows, first.control_period, first.trajectories, first.obstacles), counts


def evaluate_scenario(
    policy: Policy,
    scenario: PlannedScenario,
    *,
    seed: int,
    num_envs: int,
    deterministic: bool,
    trajectories: int,
) -> dict[str, Any]:
    """The evaluation dict (results.json schema) of ``policy`` on ``scenario``: the summary of
    all its episodes, ``success_interval`` with its ``interval_method`` and, with layouts,
    each layout's seeds, episodes and successes (``per_layout``). The paths of the first
    ``trajectories`` episodes (of the first layout) are kept."""
    per_layout: list[dict[str, int]] | None = None
    if scenario.layouts is None:
        pooled = _episodes(
            policy, scenario, {}, seed=seed, num_envs=num_envs, episodes=scenario.episodes,
            deterministic=deterministic, trajectories=trajectories,
        )  # fmt: skip
    else:
        pooled, per_layout = _layout_runs(
            policy, scenario, seed=seed, num_envs=num_envs, deterministic=deterministic,
            trajectories=trajectories,
        )  # fmt: skip
    record: dict[str, Any] = {
        "scenario": scenario.description,
        "set": scenario.set,
        "seed": seed,
        **summarise(pooled).as_dict(),
    }
    record.pop("returns")
    record["success_interval"] = list(record["success_interval"])
    obstacles = scenario.spec.scenario.obstacles
    one_layout = obstacles.layout_seed is not None and obstacles.count_range[1] > 0
    record["interval_method"] = ONE_LAYOUT_METHOD if one_layout else "wilson"
    if per_layout is not None:
        interval = layout_interval(
            [layout["successes"] for layout in per_layout],
            [layout["episodes"] for layout in per_layout],
        )
        record["success_interval"] = None if interval is None else list(interval)
        record["interval_method"] = LAYOUT_METHOD
        record["per_layout"] = per_layout
    if not trajectories:
        record.pop("trajectories")
        record.pop("obstacles")
    return record


__all__ = ["LAYOUT_SEED_PATH", "evaluate_scenario", "layout_seeds"]
