"""Independent learners in the same games: the batched game env, the coordinator, roles with
any step-driven algorithm or a fixed policy, checkpoints, carry-over and evaluation."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch

from uavspec.algos import train
from uavspec.algos.independent.checkpoint import game_members, load_role, load_roles
from uavspec.algos.independent.config import IndependentConfig
from uavspec.algos.independent.games import game_metrics
from uavspec.algos.independent.members import split_rows, stack_rows
from uavspec.envs.multi_vector import GAME, GameVectorEnv
from uavspec.errors import CompatibilityError, SpecError
from uavspec.spec.loader import load_spec

ROOT = Path(__file__).resolve().parents[2]
PURSUIT = ROOT / "specs" / "pursuit_1v1.yaml"
NET = {"hidden": [16, 16]}
PPO = {"kind": "ppo", "num_steps": 16, "num_minibatches": 2, "update_epochs": 1,
       "actor": NET, "critic": NET}  # fmt: skip
SAC = {"kind": "sac", "learning_starts": 64, "batch_size": 32, "actor": NET, "critic": NET}


@pytest.fixture(scope="module")
def spec() -> Any:
    return load_spec(PURSUIT)


def _config(**roles: dict[str, Any]) -> IndependentConfig:
    return IndependentConfig(num_envs=8, total_timesteps=1024, eval_episodes=8, roles=roles)


def _train(spec: Any, config: IndependentConfig, logdir: Path, **kwargs: Any) -> Any:
    return train(
        config,
        lambda n, s: GameVectorEnv(spec, n, seed=s),
        seed=3,
        logdir=logdir,
        eval_every=512,
        **kwargs,
    )


# --- the batched game env -------------------------------------------------------------------


def test_the_game_env_resets_ended_games_at_once_and_keeps_their_last_observation(
    spec: Any,
) -> None:
    env = GameVectorEnv(spec, 16, seed=0)
    obs, _ = env.reset()
    rng = np.random.default_rng(0)
    seen_end = False
    for _ in range(400):
        actions = {a: rng.uniform(-1, 1, (16, 4)).astype(np.float32) for a in env.agents}
        obs, _, terminated, truncated, infos = env.step(actions)
        done = infos[GAME]["done"]
        if done.any():
            seen_end = True
            for a in env.agents:
                assert np.array_equal(infos[a]["_final_obs"], done)
                ended = terminated[a] | truncated[a]
                assert infos[a]["_episode"].sum() == ended.sum()
                assert set(infos[a]["episode"]["outcome"][done]) <= {
                    "capture", "escape", "eliminated", "all_ended"
                }  # fmt: skip
            assert all(w in ("pursuers", "evaders", "tie", "") for w in infos[GAME]["winner"][done])
            assert not np.array_equal(obs["pursuer"][done], infos["pursuer"]["final_obs"][done])
    assert seen_end


def test_game_episodes_are_reproducible(spec: Any) -> None:
    def run() -> list[np.ndarray]:
        env = GameVectorEnv(spec, 4, seed=5)
        obs, _ = env.reset()
        out = []
        for t in range(50):
            actions = {a: np.full((4, 4), np.sin(t), np.float32) for a in env.agents}
            obs, rewards, *_ = env.step(actions)
            out += [obs["pursuer"], rewards["evader"]]
        return out

    for x, y in zip(run(), run(), strict=True):
        assert np.array_equal(x, y)


def test_rows_stack_agent_major_and_split_back() -> None:
    per = {"a": np.arange(6).reshape(3, 2), "b": 10 + np.arange(6).reshape(3, 2)}
    rows = stack_rows(per, ("a", "b"))
    assert rows.shape == (6, 2) and rows[3, 0] == 10
    back = split_rows(rows, ("a", "b"))
    assert all(np.array_equal(back[k], per[k]) for k in per)


def test_game_metrics_count_wins_ties_and_outcomes() -> None:
    got = game_metrics(["red", "blue", "tie", "red"], ["x", "y", "t", "x"], ["blue", "red"], "e/")
    assert got["e/win_rate/red"] == 0.5 and got["e/win_rate/blue"] == 0.25
    assert got["e/tie_rate"] == 0.25 and got["e/outcomes/x"] == 0.5 and got["e/games"] == 4
    assert game_metrics([], [], ["red"], "e/") == {}


# --- training -------------------------------------------------------------------------------


def test_two_learners_train_in_the_same_games_deterministically(spec: Any, tmp_path: Path) -> None:
    config = _config(pursuer={"agents": ["pursuer"], "algorithm": PPO},
                     evader={"agents": ["evader"], "algorithm": PPO})  # fmt: skip
    first = _train(spec, config, tmp_path / "a")
    second = _train(spec, config, tmp_path / "b")
    assert first.final_metrics == second.final_metrics
    assert (tmp_path / "a" / "metrics.jsonl").read_text() == (
        tmp_path / "b" / "metrics.jsonl"
    ).read_text()
    for role in ("pursuer", "evader"):
        lines = (tmp_path / "a" / "roles" / role / "metrics.jsonl").read_text().splitlines()
        assert any("losses/policy_loss" in line for line in lines)
    final = first.final_metrics
    assert final["eval/games"] == 8
    assert final["eval/success_rate"] == final["eval/win_rate/pursuers"]  # the first role's team
    total = (
        final["eval/win_rate/pursuers"] + final["eval/win_rate/evaders"] + final["eval/tie_rate"]
    )
    assert total == pytest.approx(1.0)
    roles = load_roles(first.checkpoint)
    assert set(roles) == {"pursuer", "evader"}
    assert roles["evader"].agents == ("evader",)
    assert roles["pursuer"].policy.act(np.zeros((3, 13), np.float32)).shape == (3, 4)


def test_an_off_policy_learner_plays_against_a_script(spec: Any, tmp_path: Path) -> None:
    script = {"kind": "scripted", "script": "evade", "other": "pursuer"}
    config = _config(pursuer={"agents": ["pursuer"], "algorithm": SAC},
                     evader={"team": "evaders", "policy": script})  # fmt: skip
    result = _train(spec, config, tmp_path)
    assert set(load_roles(result.checkpoint)) == {"pursuer"}
    env = GameVectorEnv(spec, 2, seed=0)
    members = game_members(result.checkpoint, env)
    assert [m.name for m in members] == ["pursuer", "evader"]
    assert members[1].needs_view and not members[0].needs_view


def test_a_sac_v1_role_trains_in_games_and_carries_over(spec: Any, tmp_path: Path) -> None:
    v1 = {**SAC, "value_network": True, "autotune": False}
    roles = {"pursuer": {"agents": ["pursuer"], "algorithm": v1},
             "evader": {"agents": ["evader"], "algorithm": SAC}}  # fmt: skip
    config = IndependentConfig(num_envs=8, total_timesteps=512, eval_episodes=8, roles=roles)
    result = _train(spec, config, tmp_path / "a")
    lines = (tmp_path / "a" / "roles" / "pursuer" / "metrics.jsonl").read_text().splitlines()
    assert any("losses/vf_loss" in line and "losses/vf_values" in line for line in lines)
    saved = torch.load(result.checkpoint, weights_only=True)["roles"]
    assert sorted(saved["pursuer"]["modules"]) == ["actor", "qf1", "qf2", "vf", "vf_target"]
    assert "vf" not in saved["evader"]["modules"]
    pursuer = load_role(result.checkpoint, "pursuer")
    assert pursuer.act(np.zeros((3, 13), np.float32)).shape == (3, 4)
    again = _train(spec, config, tmp_path / "b", init_from=result.checkpoint)
    assert again.checkpoint.is_file()


def test_a_game_checkpoint_initialises_the_next_stage_per_role(spec: Any, tmp_path: Path) -> None:
    config = _config(pursuer={"agents": ["pursuer"], "algorithm": PPO},
                     evader={"agents": ["evader"], "algorithm": PPO})  # fmt: skip
    first = _train(spec, config, tmp_path / "a")
    from uavspec.algos.independent.trainer import Trainer

    trainer = Trainer(
        config, lambda n, s: GameVectorEnv(spec, n, seed=s), seed=9, logdir=tmp_path / "b",
        total_timesteps=None, device="cpu", eval_every=None, on_eval=None, progress=False,
    )  # fmt: skip
    trainer.load_initial(first.checkpoint)
    saved = torch.load(first.checkpoint, weights_only=False)["roles"]["evader"]["modules"]["actor"]
    mine = trainer.learners[1].trainer.actor.state_dict()
    assert all(torch.equal(saved[k], mine[k]) for k in saved)
    trainer.close()
    one_agent = tmp_path / "a" / "roles" / "evader"
    with pytest.raises(CompatibilityError, match="one-agent"):
        torch.save({"format": 1, "algorithm": "ppo"}, one_agent / "x.pt")
        trainer.load_initial(one_agent / "x.pt")


def test_a_role_of_a_game_checkpoint_can_drive_an_agent(spec: Any, tmp_path: Path) -> None:
    config = _config(pursuer={"agents": ["pursuer"], "algorithm": PPO},
                     evader={"agents": ["evader"], "algorithm": PPO})  # fmt: skip
    result = _train(spec, config, tmp_path)
    assert load_role(result.checkpoint, "evader").observation_size == 13
    with pytest.raises(Exception, match="has no role 'nobody'"):
        load_role(result.checkpoint, "nobody")
    with pytest.raises(Exception, match="name one with `role`"):
        load_role(result.checkpoint, None)
    from uavspec.policies.facts import spec_facts
    from uavspec.policies.sources import CheckpointSource, make_policy

    source = CheckpointSource(path=result.checkpoint.name, role="evader")
    facts = spec_facts(spec)
    policy = make_policy(source, agent="evader", facts=facts, base_dir=tmp_path, seed=0)
    assert policy.act(np.zeros((2, 13), np.float32)).shape == (2, 4)


# --- configuration errors -------------------------------------------------------------------


def test_reinforce_cannot_learn_in_a_role() -> None:
    with pytest.raises(ValueError, match="reinforce cannot learn in a role"):
        _config(p={"agents": ["pursuer"], "algorithm": {"kind": "reinforce"}})


def test_the_game_sets_a_learners_envs_and_budget() -> None:
    with pytest.raises(ValueError, match="num_envs: set by the game"):
        _config(p={"agents": ["pursuer"], "algorithm": {"kind": "ppo", "num_envs": 4}})


def test_a_role_needs_agents_or_a_team_and_one_source() -> None:
    with pytest.raises(ValueError, match="either `agents` or a `team`"):
        _config(p={"algorithm": PPO})
    with pytest.raises(ValueError, match="either an `algorithm`"):
        _config(p={"agents": ["pursuer"]})


def _spec_with_roles(tmp_path: Path, roles: str) -> Path:
    text = PURSUIT.read_text(encoding="utf-8")
    head = text[: text.index("algorithms:")]
    path = tmp_path / "game.yaml"
    path.write_text(
        head + "algorithms:\n  - kind: independent\n    roles:\n" + roles, encoding="utf-8"
    )
    return path


def test_an_agent_without_a_role_is_refused_at_load(tmp_path: Path) -> None:
    path = _spec_with_roles(
        tmp_path, "      pursuer: {agents: [pursuer], algorithm: {kind: ppo}}\n"
    )
    with pytest.raises(SpecError, match="'evader' have no role") as error:
        load_spec(path)
    assert error.value.problems[0].key == "algorithms.0.roles"


def test_an_unknown_agent_of_a_role_is_refused_with_a_suggestion(tmp_path: Path) -> None:
    path = _spec_with_roles(
        tmp_path,
        "      pursuer: {agents: [pursuer], algorithm: {kind: ppo}}\n"
        "      evader: {agents: [evadr], algorithm: {kind: ppo}}\n",
    )
    with pytest.raises(SpecError, match="did you mean 'evader'"):
        load_spec(path)


def test_a_one_agent_algorithm_on_a_game_is_refused(tmp_path: Path) -> None:
    text = PURSUIT.read_text(encoding="utf-8")
    path = tmp_path / "game.yaml"
    path.write_text(
        text[: text.index("algorithms:")] + "algorithms:\n  - kind: ppo\n", encoding="utf-8"
    )
    with pytest.raises(SpecError, match="ppo trains one agent"):
        load_spec(path, several_agents=True)


# --- evaluation -----------------------------------------------------------------------------


def test_evaluate_plays_a_game_checkpoint_and_a_script_in_its_place(
    spec: Any, tmp_path: Path
) -> None:
    from uavspec.cli import main

    config = _config(pursuer={"agents": ["pursuer"], "algorithm": PPO},
                     evader={"agents": ["evader"], "algorithm": PPO})  # fmt: skip
    result = _train(spec, config, tmp_path)
    out = tmp_path / "eval.json"
    code = main([
        "evaluate", str(result.checkpoint), str(PURSUIT), "--episodes", "12",
        "--play", "evader=script:hold", "--json", str(out),
    ])  # fmt: skip
    assert code == 0
    record = json.loads(out.read_text())
    assert record["episodes"] == 12
    assert sum(w["count"] for w in record["wins"].values()) + record["ties"]["count"] <= 12
    assert set(record["returns_by_role"]) == {"pursuer", "evader"}
    # one team per side here: a team's per-game returns are its role's
    for role, team in (("pursuer", "pursuers"), ("evader", "evaders")):
        games = record["returns_by_team"][team]["games"]
        assert len(games) == 12
        assert np.mean(games) == pytest.approx(record["returns_by_role"][role])
        assert record["returns_by_team"][team]["std"] == pytest.approx(np.std(games))
    assert main(["evaluate", str(result.checkpoint), str(PURSUIT), "--play", "x=script:hold"]) == 2


def test_a_learner_freezes_into_a_policy_that_training_does_not_change(
    spec: Any, tmp_path: Path
) -> None:
    from uavspec.algos.common.policy import Policy
    from uavspec.algos.independent.trainer import Trainer

    config = _config(pursuer={"agents": ["pursuer"], "algorithm": PPO},
                     evader={"agents": ["evader"], "algorithm": PPO})  # fmt: skip
    trainer = Trainer(
        config, lambda n, s: GameVectorEnv(spec, n, seed=s), seed=1, logdir=tmp_path,
        total_timesteps=None, device="cpu", eval_every=None, on_eval=None, progress=False,
    )  # fmt: skip
    frozen = trainer.learners[0].trainer.freeze()
    obs = np.random.default_rng(0).normal(size=(5, 13)).astype(np.float32)
    before = frozen.act(obs)
    trainer.train()
    assert np.array_equal(frozen.act(obs), before)
    assert not np.array_equal(trainer.learners[0].trainer.freeze().act(obs), before)
    again = Policy.load(frozen.save(tmp_path / "frozen.pt"))
    assert np.array_equal(again.act(obs), before)
    trainer.close()


def test_uavspec_train_trains_a_games_roles(tmp_path: Path) -> None:
    from uavspec.cli import main

    out = tmp_path / "run"
    code = main(["train", str(PURSUIT), "--timesteps", "512", "--out", str(out), "--no-progress"])
    assert code == 0
    assert set(load_roles(out / "checkpoint.pt")) == {"pursuer", "evader"}


def test_a_ppo_pursuer_learns_to_catch_a_hovering_evader(spec: Any, tmp_path: Path) -> None:
    """Learning, not plumbing: from no captures at step 0 to most games in 40k game steps."""
    ppo = {"kind": "ppo", "num_steps": 32, "num_minibatches": 4, "update_epochs": 8,
           "log_std_init": -0.5, "learning_rate": 2e-3}  # fmt: skip
    config = IndependentConfig(
        num_envs=64,
        total_timesteps=40_000,
        eval_episodes=64,
        roles={
            "pursuer": {"agents": ["pursuer"], "algorithm": ppo},
            "evader": {"agents": ["evader"], "policy": {"kind": "scripted", "script": "hold"}},
        },
    )
    rates: list[float] = []
    train(
        config,
        lambda n, s: GameVectorEnv(spec, n, seed=s),
        seed=0,
        logdir=tmp_path,
        eval_every=8_000,
        eval_at_start=True,
        on_eval=lambda step, m: rates.append(m["eval/win_rate/pursuers"]) is None,
    )
    assert rates[0] < 0.1
    assert max(rates[1:]) >= 0.4, rates


def test_a_bad_role_algorithm_is_one_line_per_key() -> None:
    from pydantic import ValidationError

    from uavspec.algos.independent.config import RoleConfig

    with pytest.raises(ValidationError) as caught:
        RoleConfig(agents=("pursuer",), algorithm={"kind": "sac", "gama": 0.9, "tau": 2.0})
    message = caught.value.errors()[0]["msg"]
    assert "\n" not in message and "Extra inputs" not in message
    assert "gama: unknown key 'gama'; did you mean 'gamma'?" in message
    assert "tau: Input should be less than or equal to 1" in message


def test_a_ppo_roles_diversity_k_is_logged_and_read_from_its_learner(
    spec: Any, tmp_path: Path
) -> None:
    """Song et al.'s k of a role's last update: in its metrics and on its learner's trainer
    (what a self-play archive reads)."""
    from uavspec.algos.independent.trainer import Trainer

    two_epochs = {**PPO, "update_epochs": 2, "dual_clip": 2.0}
    config = _config(pursuer={"agents": ["pursuer"], "algorithm": two_epochs},
                     evader={"agents": ["evader"], "algorithm": PPO})  # fmt: skip
    trainer = Trainer(
        config, lambda n, s: GameVectorEnv(spec, n, seed=s), seed=4, logdir=tmp_path,
        total_timesteps=None, device="cpu", eval_every=None, on_eval=None, progress=False,
    )  # fmt: skip
    trainer.train()
    lines = (tmp_path / "roles" / "pursuer" / "metrics.jsonl").read_text().splitlines()
    logged = [json.loads(line) for line in lines if "losses/unordinary_fraction" in line]
    assert logged and all("losses/dual_clip_fraction" in x for x in logged)
    k = trainer.learners[0].trainer.last_diversity  # type: ignore[attr-defined]
    assert k == logged[-1]["losses/unordinary_fraction"] and 0.0 <= k <= 1.0
    trainer.close()
