"""The SB3 side of the trainer benchmark: PPO set up as rl-zoo3 sets it up, matched to ours.

rl-zoo3 (DLR-RM/rl-baselines3-zoo) is not a dependency: its conventions are reproduced here,
each with the rl-zoo3 file it comes from.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode

import uavspec
from uavspec.algos.ppo.config import PPOConfig


def sb3_hyperparams(c: PPOConfig) -> dict[str, Any]:
    """SB3 PPO hyperparameters matched to ``c``, written as an entry of rl-zoo3's
    ``hyperparams/ppo.yml`` (DLR-RM/rl-baselines3-zoo) would be for continuous control.

    ``normalize`` becomes ``VecNormalize(norm_obs=True, norm_reward=True, gamma=gamma)`` and
    ``lin_<lr>`` a linear schedule to 0, as ``rl_zoo3/exp_manager.py`` and
    ``rl_zoo3/utils.py::linear_schedule`` do (rl-zoo3 itself is not installed; see
    :func:`build_sb3`). ``vf_coef`` is halved: SB3's value loss is ``mean (V - R)²``, ours
    (CleanRL's) ``½ mean (V - R)²``, so ``vf_coef / 2`` gives the same loss.
    """
    if c.actor != c.critic or c.dual_clip is not None:
        raise ValueError("SB3's PPO has one net_arch shape for pi/vf here and no dual-clip")
    hidden = list(c.actor.hidden)
    return {
        "policy": "MlpPolicy",
        "n_timesteps": c.total_timesteps,
        "n_envs": c.num_envs,
        "normalize": {
            "norm_obs": c.normalize_obs,
            "norm_reward": c.normalize_reward,
            "clip_obs": c.obs_clip,
            "clip_reward": c.reward_clip,
        },
        "n_steps": c.num_steps,
        "batch_size": c.minibatch_size,
        "n_epochs": c.update_epochs,
        "learning_rate": f"lin_{c.learning_rate}" if c.anneal_lr else c.learning_rate,
        "gamma": c.gamma,
        "gae_lambda": c.gae_lambda,
        "clip_range": c.clip_coef,
        "normalize_advantage": c.norm_adv,
        "ent_coef": c.ent_coef,
        "vf_coef": c.vf_coef / 2,
        "max_grad_norm": c.max_grad_norm,
        "target_kl": c.target_kl,
        "policy_kwargs": {
            "net_arch": {"pi": hidden, "vf": hidden},
            "activation_fn": c.actor.activation,
            "log_std_init": c.log_std_init,
            "ortho_init": True,
        },
    }


def matched_rows(c: PPOConfig, h: dict[str, Any]) -> list[tuple[str, str, str]]:
    """(setting, uavspec field = value, SB3 argument = value) for the report's table."""
    pk, norm = h["policy_kwargs"], h["normalize"]
    return [
        ("parallel envs", f"num_envs={c.num_envs}", f"n_envs={h['n_envs']}"),
        ("steps per env per rollout", f"num_steps={c.num_steps}", f"n_steps={h['n_steps']}"),
        (
            "minibatch",
            f"num_minibatches={c.num_minibatches} (of {c.minibatch_size})",
            f"batch_size={h['batch_size']}",
        ),
        ("epochs", f"update_epochs={c.update_epochs}", f"n_epochs={h['n_epochs']}"),
        (
            "learning rate",
            f"learning_rate={c.learning_rate}, anneal_lr={c.anneal_lr}",
            f"learning_rate={h['learning_rate']}",
        ),
        ("discount", f"gamma={c.gamma}", f"gamma={h['gamma']}"),
        ("GAE", f"gae_lambda={c.gae_lambda}", f"gae_lambda={h['gae_lambda']}"),
        ("policy clip", f"clip_coef={c.clip_coef}", f"clip_range={h['clip_range']}"),
        ("advantage normalisation", f"norm_adv={c.norm_adv}", "normalize_advantage=True"),
        ("entropy", f"ent_coef={c.ent_coef}", f"ent_coef={h['ent_coef']}"),
        ("value loss weight", f"vf_coef={c.vf_coef} on ½ MSE", f"vf_coef={h['vf_coef']} on MSE"),
        (
            "gradient clip",
            f"max_grad_norm={c.max_grad_norm}",
            f"max_grad_norm={h['max_grad_norm']}",
        ),
        (
            "observation normalisation",
            f"normalize_obs={c.normalize_obs}, obs_clip={c.obs_clip}",
            f"VecNormalize(norm_obs={norm['norm_obs']}, clip_obs={norm['clip_obs']})",
        ),
        (
            "reward normalisation",
            f"normalize_reward={c.normalize_reward}, reward_clip={c.reward_clip}",
            f"VecNormalize(norm_reward={norm['norm_reward']}, clip_reward={norm['clip_reward']}, "
            f"gamma={h['gamma']})",
        ),
        (
            "networks",
            f"actor=critic={list(c.actor.hidden)} {c.actor.activation}, orthogonal init",
            f"net_arch={pk['net_arch']}, activation_fn={pk['activation_fn']}, ortho_init=True",
        ),
        ("initial log std", f"log_std_init={c.log_std_init}", f"log_std_init={pk['log_std_init']}"),
        ("optimiser", "Adam, eps 1e-5", "Adam, eps 1e-5 (SB3's PPO default)"),
    ]


DIFFERENCES = [
    "Value clipping: uavspec's `clip_vloss=True` takes CleanRL's pessimistic max of the clipped "
    "and unclipped value losses; SB3 has only `clip_range_vf` (the clipped loss alone), which "
    "rl-zoo3's continuous-control entries leave unset, so SB3 runs without value clipping.",
    "Learning-rate schedule: both decay linearly to 0 over the budget; uavspec sets the rate "
    "before each rollout from the iterations done (1 - i/N), SB3 before each update from the "
    "steps collected (1 - (i+1)/N): SB3 runs one iteration further down the same line.",
    "Random streams: uavspec draws from its own seeded generators; SB3 seeds the global "
    "numpy/torch generators from `seed` (its own convention). Same seed number, different draws.",
    "Bookkeeping: uavspec's trainer writes TensorBoard events and metrics.jsonl every "
    "iteration and a checkpoint at the end, as it always does, inside its timed wall-clock; "
    "SB3 runs with verbose=0 and no tensorboard_log (rl-zoo3 logs only when asked).",
    "Truncation: both bootstrap a time-limit end from V(final observation) (uavspec in the "
    "GAE's next value, SB3 by adding γ·V to the reward); crashes and success terminate.",
]

# --- SB3, as rl-zoo3 builds it ---------------------------------------------------------------


def batched_vec_env(spec: uavspec.Spec, n: int, seed: int) -> Any:
    """uavspec's natively batched env as an SB3 ``VecEnv`` (one array call per step).

    SB3 conventions: after an episode ends the returned observation is the reset one and
    ``infos[i]["terminal_observation"]`` the last one; ``infos[i]["TimeLimit.truncated"]``
    marks a step-limit end, which SB3 bootstraps.
    """
    from stable_baselines3.common.vec_env import VecEnv

    class BatchedVecEnv(VecEnv):
        def __init__(self) -> None:
            self.env = uavspec.make_vec_env(
                spec, n, seed=seed, autoreset_mode=AutoresetMode.SAME_STEP
            )
            self.render_mode = None
            super().__init__(n, self.env.single_observation_space, self.env.single_action_space)
            self._actions = np.zeros(0, dtype=np.float32)  # set by step_async

        def reset(self) -> np.ndarray:
            obs, _ = self.env.reset(seed=self._seeds[0])
            self._reset_seeds()
            return np.asarray(obs)

        def step_async(self, actions: np.ndarray) -> None:
            self._actions = np.asarray(actions, dtype=np.float32)

        def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
            obs, rewards, terminated, truncated, infos = self.env.step(self._actions)
            dones, sb3_infos = sb3_step_infos(terminated, truncated, infos)
            return np.asarray(obs), np.asarray(rewards, dtype=np.float32), dones, sb3_infos

        def close(self) -> None:
            self.env.close()

        def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
            return [getattr(self, attr_name)] * len(list(self._get_indices(indices)))

        def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
            setattr(self, attr_name, value)

        def env_method(self, method_name: str, *args: Any, indices: Any = None, **kw: Any) -> Any:
            raise NotImplementedError(method_name)

        def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
            return [False] * len(list(self._get_indices(indices)))

    return BatchedVecEnv()


def sb3_step_infos(
    terminated: np.ndarray, truncated: np.ndarray, infos: dict[str, Any]
) -> tuple[np.ndarray, list[dict[str, Any]]]:
    """(dones (N,), SB3 per-env infos) from a SAME_STEP gymnasium vector env's step."""
    terminated, truncated = np.asarray(terminated, bool), np.asarray(truncated, bool)
    dones = terminated | truncated
    out: list[dict[str, Any]] = [{} for _ in range(len(dones))]
    mask = infos.get("_final_obs", np.zeros(len(dones), dtype=bool))
    for i in np.flatnonzero(dones):
        if mask[i]:
            out[i]["terminal_observation"] = np.asarray(infos["final_obs"][i])
        out[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
    return dones, out


def dummy_vec_env(spec: uavspec.Spec, n: int, seed: int) -> Any:
    """rl-zoo3's default ``vec_env_class: dummy``: n single uavspec envs in a DummyVecEnv."""
    from stable_baselines3.common.env_util import make_vec_env

    return make_vec_env(lambda: uavspec.make_env(spec), n_envs=n, seed=seed)


SB3_ENVS: dict[str, tuple[Callable[[uavspec.Spec, int, int], Any], str]] = {
    "batched": (
        batched_vec_env,
        "an SB3 `VecEnv` adapter over uavspec's batched env (the same env class and seed as "
        "uavspec's trainer gets), so the wall-clock compares trainers, not env stepping.",
    ),
    "dummy": (
        dummy_vec_env,
        "rl-zoo3's default `DummyVecEnv` over `n_envs` single uavspec envs "
        "(`stable_baselines3.common.env_util.make_vec_env`): env stepping is part of the time.",
    ),
}


def build_sb3(hyper: dict[str, Any], venv: Any, seed: int) -> Any:
    """``(model, VecNormalize)`` as ``rl_zoo3/exp_manager.py`` builds them from ``hyper``."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize
    from torch import nn

    h = dict(hyper)
    for key in ("n_envs", "n_timesteps"):  # the caller builds the env and calls learn()
        h.pop(key)
    norm = VecNormalize(venv, gamma=h["gamma"], **h.pop("normalize"))  # exp_manager: same γ
    lr = h.pop("learning_rate")
    if isinstance(lr, str) and lr.startswith("lin_"):  # rl_zoo3/utils.py linear_schedule
        initial = float(lr.removeprefix("lin_"))
        lr = lambda progress_remaining: progress_remaining * initial  # noqa: E731
    kwargs = dict(h.pop("policy_kwargs"))
    activations = {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU, "silu": nn.SiLU}
    kwargs["activation_fn"] = activations[kwargs["activation_fn"]]
    policy = h.pop("policy")
    model = PPO(policy, norm, learning_rate=lr, policy_kwargs=kwargs, seed=seed, device="cpu", **h)
    return model, norm


def sb3_act(model: Any, norm: Any) -> Callable[[np.ndarray], np.ndarray]:
    """SB3's deterministic policy on raw observations (N, D): normalised first with the
    ``VecNormalize`` statistics as they are (``normalize_obs`` does not update them), which is
    what rl-zoo3's evaluation env does (``rl_zoo3/exp_manager.py``: a ``VecNormalize`` with
    ``training=False`` whose statistics the eval callback syncs from the training env)."""

    def act(obs: np.ndarray) -> np.ndarray:
        action, _ = model.predict(norm.normalize_obs(obs), deterministic=True)
        return np.asarray(action, dtype=np.float32)

    return act
