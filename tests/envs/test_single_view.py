"""One agent's view of a game against fixed policies: the gymnasium and SB3 contracts, the
same trajectories from the one-game env and the vector env, SAME_STEP autoreset and the
episode's result for the viewed agent."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from game_specs import SPECS

from uavspec.envs.single_view import GameAgentEnv, GameAgentVectorEnv
from uavspec.errors import UavspecError
from uavspec.policies.base import Policy
from uavspec.policies.facts import spec_facts
from uavspec.policies.sources import make_policy, policy_source
from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec


def _spec() -> Spec:
    return load_spec(SPECS / "pursuit_1v1.yaml", several_agents=True)


def _script(spec: Spec, agent: str, **config: Any) -> Policy:
    source = policy_source({"kind": "scripted", **config})
    return make_policy(source, agent=agent, facts=spec_facts(spec), base_dir=Path("."), seed=0)


def _evader(spec: Spec) -> dict[str, Policy]:
    return {"evader": _script(spec, "evader", script="evade", other="pursuer")}


def test_the_single_view_passes_sb3s_env_checker() -> None:
    from stable_baselines3.common.env_checker import check_env

    spec = _spec()
    check_env(GameAgentEnv(spec, "pursuer", _evader(spec), seed=0))
    check_env(GameAgentEnv(spec, "evader", {"pursuer": _script(spec, "pursuer", script="hold")}))


def test_sb3_ppo_trains_one_side_unchanged() -> None:
    from stable_baselines3 import PPO

    spec = _spec()
    env = GameAgentEnv(spec, "pursuer", _evader(spec), seed=0)
    model = PPO("MlpPolicy", env, n_steps=128, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(256)
    assert model.num_timesteps == 256


def test_single_and_vector_views_give_the_same_trajectories() -> None:
    """Same seed and actions: equal arrays step by step across episode ends (the one-game env
    is reset by hand; the vector env autoresets in SAME_STEP and keeps the last observation
    in final_obs); and the vector env twice gives the same N games."""
    spec = _spec()
    spec = spec.model_copy(
        update={"termination": spec.termination.model_copy(update={"max_steps": 30})}
    )
    single = GameAgentEnv(spec, "pursuer", _evader(spec), seed=4)
    vector = GameAgentVectorEnv(spec, "pursuer", _evader(spec), 1, seed=4)
    obs, _ = single.reset()
    vobs, _ = vector.reset()
    np.testing.assert_array_equal(vobs[0], obs)
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(75):
        action = rng.uniform(-1, 1, 4).astype(np.float32)
        obs, reward, terminated, truncated, info = single.step(action)
        vobs, vreward, vterminated, vtruncated, vinfo = vector.step(action[None])
        assert (vreward[0], vterminated[0], vtruncated[0]) == (reward, terminated, truncated)
        assert vinfo["outcome"][0] == info["outcome"]
        if terminated or truncated:
            ends += 1
            np.testing.assert_array_equal(vinfo["final_obs"][0], obs)
            assert vinfo["_final_obs"][0] and vinfo["_episode"][0]
            assert vinfo["episode"]["r"][0] == pytest.approx(info["episode"]["r"])
            for key in ("l", "success", "outcome", "result", "event"):
                assert vinfo["episode"][key][0] == info["episode"][key], key
            obs, _ = single.reset()
        np.testing.assert_array_equal(vobs[0], obs)
    assert ends >= 2

    def run(seed: int) -> list[np.ndarray]:
        env = GameAgentVectorEnv(spec, "pursuer", _evader(spec), 4, seed=seed)
        out = [env.reset()[0]]
        actions = np.random.default_rng(1)
        for _ in range(40):
            o, r, te, tr, _ = env.step(actions.uniform(-1, 1, (4, 4)))
            out += [o, r, te, tr]
        return out

    for a, b in zip(run(7), run(7), strict=True):
        np.testing.assert_array_equal(a, b)


def test_episode_results_are_the_viewed_agents() -> None:
    """A scripted pursuer catches a holding evader: a win (success) for the pursuer's view, a
    loss for the evader's, the game outcome 'capture' in both."""
    spec = _spec()
    n = 8
    pursue = _script(spec, "pursuer", script="pursue", other="evader")
    hold = _script(spec, "evader", script="hold")
    for agent, opponents, mine, result in [
        ("pursuer", {"evader": hold}, pursue, "win"),
        ("evader", {"pursuer": pursue}, hold, "loss"),
    ]:
        env = GameAgentVectorEnv(spec, agent, opponents, n, seed=0)
        obs, _ = env.reset()
        seen = np.zeros(n, bool)
        for _ in range(200):
            obs, _, _, _, infos = env.step(mine.act(obs, view=env.core.game.view(agent)))
            if "episode" in infos:
                done = infos["_episode"] & ~seen
                assert (infos["episode"]["result"][done] == result).all()
                assert (infos["episode"]["outcome"][done] == "capture").all()
                assert (infos["episode"]["success"][done] == (result == "win")).all()
                assert (infos["episode"]["l"][done] > 0).all()
                seen |= infos["_episode"]
            if seen.all():
                break
        assert seen.all()


def test_every_other_agent_needs_a_policy() -> None:
    spec = _spec()
    with pytest.raises(UavspecError, match=r"needs a policy for every other agent \(evader\)"):
        GameAgentEnv(spec, "pursuer", {})
    with pytest.raises(UavspecError, match="no agent named 'hunter'"):
        GameAgentVectorEnv(spec, "hunter", _evader(spec), 2)
    with pytest.raises(ValueError, match="SAME_STEP"):
        GameAgentVectorEnv(spec, "pursuer", _evader(spec), 2, autoreset_mode="NextStep")
