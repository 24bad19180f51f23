"""The base trainer: it owns the loop (iterate, log, evaluate, checkpoint); each algorithm
supplies ``build`` (networks, optimisers) and ``iteration`` (one rollout and update)."""

from __future__ import annotations

import contextlib
import copy
import math
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import psutil
import torch
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from torch import nn

from uavspec.algos.api import MakeEnv, OnEval, TrainResult
from uavspec.algos.common.checkpoint import (
    CHECKPOINT_FILE,
    check_compatible,
    load_checkpoint,
    load_module_state,
    save_checkpoint,
)
from uavspec.algos.common.config import AlgorithmConfig
from uavspec.algos.common.episodes import EpisodeTracker
from uavspec.algos.common.evaluate import evaluate_episodes
from uavspec.algos.common.logger import RunLogger
from uavspec.algos.common.nets import Actor
from uavspec.algos.common.normalize import ObsNormalizer
from uavspec.algos.common.policy import Policy, to_env_action
from uavspec.algos.common.seeding import (
    EVAL_SEED_OFFSET,
    make_generators,
    resolve_device,
    set_determinism,
)
from uavspec.errors import CompatibilityError, DivergenceError

StepResult = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]
NOT_CHECKED = frozenset({"losses/explained_variance"})  # NaN when the returns are constant


def observation_layout(env: Any) -> list[str] | None:
    """The env's (or a wrapped env's) ``observation_layout`` names, if it has any."""
    while env is not None:
        layout = getattr(env, "observation_layout", None)
        if layout is not None:
            return [str(name) for name in layout]
        env = getattr(env, "env", None)
    return None


def box_bounds(env: VectorEnv) -> tuple[int, np.ndarray, np.ndarray]:
    """(obs size D, action low (A,), action high (A,)); CompatibilityError for other spaces
    or an autoreset mode other than SAME_STEP."""
    mode = env.metadata.get("autoreset_mode", AutoresetMode.SAME_STEP)
    if mode != AutoresetMode.SAME_STEP:
        raise CompatibilityError(
            f"the vector env's autoreset mode must be SAME_STEP, but got {mode}"
        )
    obs_space, act_space = env.single_observation_space, env.single_action_space
    if not isinstance(obs_space, spaces.Box) or len(obs_space.shape) != 1:
        raise CompatibilityError(f"observations must be a 1-D Box, but got {obs_space}")
    if not isinstance(act_space, spaces.Box) or len(act_space.shape) != 1:
        raise CompatibilityError(f"actions must be a 1-D Box, but got {act_space}")
    low, high = act_space.low.astype(np.float64), act_space.high.astype(np.float64)
    if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))):
        raise CompatibilityError(f"action bounds must be finite, but got [{low}, {high}]")
    return int(obs_space.shape[0]), low, high


class BaseTrainer(ABC):
    """Shared machinery; see :func:`uavspec.algos.train` for the arguments."""

    actor: Actor

    def __init__(
        self,
        config: AlgorithmConfig,
        make_env: MakeEnv,
        *,
        seed: int,
        logdir: Path,
        total_timesteps: int | None,
        device: str,
        eval_every: int | None,
        on_eval: OnEval | None,
        progress: bool,
        eval_at_start: bool = False,
    ) -> None:
        self.config, self.seed, self.logdir = config, seed, logdir
        self.make_env, self.eval_every, self.on_eval, self.progress = (
            make_env,
            eval_every,
            on_eval,
            progress,
        )
        self.total_timesteps = total_timesteps or config.total_timesteps
        self.eval_at_start = eval_at_start
        self.device = resolve_device(device)
        set_determinism(config.torch_threads)
        self.gens = make_generators(seed, self.device)
        self.num_envs = config.num_envs
        self.env = make_env(self.num_envs, seed)
        self.eval_env: VectorEnv | None = None
        self.obs_size, self.action_low, self.action_high = box_bounds(self.env)
        self.act_size = int(self.action_low.shape[0])
        self.env_action_dtype = self.env.single_action_space.dtype
        clip = float(getattr(config, "obs_clip", 10.0))
        normalize = bool(getattr(config, "normalize_obs", False))
        self.normalizer = ObsNormalizer(self.obs_size, clip) if normalize else None
        self.tracker = EpisodeTracker(self.num_envs)
        self.global_step = 0
        self.iteration_index = 0
        self.last_eval: dict[str, float] = {}
        self.obs = np.zeros((self.num_envs, self.obs_size), dtype=np.float32)
        self.build()
        self.logger = RunLogger(logdir, config.model_dump(mode="json"))

    # --- supplied by each algorithm -----------------------------------------------------

    @abstractmethod
    def build(self) -> None:
        """Create networks (from ``self.gens.init``) and optimisers; set ``self.actor``."""

    @abstractmethod
    def iteration(self) -> dict[str, float]:
        """One rollout and update; returns ``losses/*`` and ``perf/rollout_s``/``update_s``."""

    @abstractmethod
    def modules(self) -> dict[str, nn.Module]:
        """Every network, by name, that a checkpoint stores (``actor`` among them)."""

    @abstractmethod
    def actor_spec(self) -> dict[str, Any]:
        """How :func:`~uavspec.algos.common.nets.build_actor` rebuilds ``self.actor``."""

    def budget_reached(self) -> bool:
        return self.global_step >= self.total_timesteps

    # --- the step interface: a game's coordinator drives learners through it -------------
    # ``act(obs) -> actions`` (N, A) for the networks' observations, then the env step, then
    # ``record(next_obs, rewards, terminated, truncated, infos)``; ``learn()`` when
    # ``ready()``. The one-agent ``iteration`` of PPO, SAC and DDPG is that same loop.

    steps_in_games: bool = True
    """Whether the algorithm can learn from steps it does not drive (REINFORCE resets every
    env at each iteration, so it cannot share games with other learners)."""

    def act(self, obs: np.ndarray) -> np.ndarray:
        raise NotImplementedError(f"{type(self).__module__} has no step interface")

    def record(
        self,
        next_obs: np.ndarray,
        rewards: np.ndarray,
        terminated: np.ndarray,
        truncated: np.ndarray,
        infos: dict[str, Any],
        valid: np.ndarray | None = None,
    ) -> None:
        """Take the step's outcome. ``valid`` (N,) bool: the rows whose agent played the step
        (a game's agent that died earlier did not: its row is kept out of learning); None:
        every row."""
        raise NotImplementedError(f"{type(self).__module__} has no step interface")

    def ready(self) -> bool:
        raise NotImplementedError(f"{type(self).__module__} has no step interface")

    def learn(self) -> dict[str, float]:
        raise NotImplementedError(f"{type(self).__module__} has no step interface")

    def freeze(self, *, seed: int = 0) -> Policy:
        """A frozen copy of the current policy (weights and observation statistics copied;
        later training does not change it): an opponent, a pool member, a teacher."""
        payload = copy.deepcopy(self.payload())
        return Policy.from_payload(payload, self.logdir, device=str(self.device), seed=seed)

    @torch.no_grad()
    def deterministic_action(self, obs: np.ndarray) -> np.ndarray:
        """Deterministic policy actions (N, A) in [-1, 1] for raw observations (no statistics
        updated): what the trainer's policy does in an evaluation game."""
        x = self.tensor(self.observe(obs, update=False))
        return np.clip(self.actor.act(x, True).cpu().numpy(), -1.0, 1.0)

    # --- helpers for iterations -----------------------------------------------------------

    def observe(self, obs: np.ndarray, update: bool = True) -> np.ndarray:
        """What the networks see: normalised (stats updated if ``update``) or float32 obs."""
        if self.normalizer is not None:
            return self.normalizer(obs, update)
        return np.asarray(obs, dtype=np.float32)

    def tensor(self, array: np.ndarray) -> torch.Tensor:
        return torch.as_tensor(array, dtype=torch.float32, device=self.device)

    def step_env(self, action: np.ndarray) -> StepResult:
        """Step with policy actions (N, A) in [-1, 1]; returns raw (obs, rewards, terminated,
        truncated, infos) and accounts the episodes and ``global_step``."""
        env_action = to_env_action(action, self.action_low, self.action_high)
        obs, rewards, terminated, truncated, infos = self.env.step(
            env_action.astype(self.env_action_dtype)
        )
        rewards = np.asarray(rewards, dtype=np.float64)
        terminated, truncated = np.asarray(terminated, bool), np.asarray(truncated, bool)
        self.tracker.step(rewards, terminated | truncated, infos)
        self.global_step += self.num_envs
        return obs, rewards, terminated, truncated, infos

    @torch.no_grad()
    def env_action(self, obs: np.ndarray) -> np.ndarray:
        """Deterministic env actions (N, A) for raw observations (evaluation)."""
        x = self.tensor(self.observe(obs, update=False))
        action = self.actor.act(x, True).cpu().numpy()
        return to_env_action(action, self.action_low, self.action_high).astype(
            self.env_action_dtype
        )

    # --- the loop -----------------------------------------------------------------------

    def train(self) -> TrainResult:
        if self.eval_at_start:
            self.run_start_eval()
        obs, _ = self.env.reset(seed=self.seed)
        self.obs = self.observe(obs)
        start = time.perf_counter()
        every = self.eval_every
        next_eval = every or 0
        stopped = False
        psutil.cpu_percent(None)
        with _progress(self.progress, self.total_timesteps) as advance:
            while not self.budget_reached():
                metrics = self.iteration()
                self.iteration_index += 1
                self.check_finite(metrics)
                metrics.update(self.tracker.pop_metrics())
                metrics.update(self.perf_metrics(start))
                self.logger.log(self.global_step, metrics)
                advance(self.global_step, metrics["perf/sps"], self.tracker.recent_metrics())
                if every is not None and self.global_step >= next_eval:
                    while next_eval <= self.global_step:
                        next_eval += every
                    if not self.run_eval():
                        stopped = True
                        break
            if every is not None and next_eval == every and not stopped:
                self.run_eval()  # ended before its first evaluation (short episodic budgets)
        final = {**self.tracker.recent_metrics(), **self.last_eval}
        final["global_step"] = float(self.global_step)
        checkpoint = self.save(self.logdir / CHECKPOINT_FILE)
        self.logger.close(final)
        return TrainResult(
            checkpoint=checkpoint,
            metrics=self.logger.metrics_path,
            final_metrics=final,
            stopped_early=stopped,
            perf=self.logger.perf_path,
        )

    def run_eval(self) -> bool:
        """Evaluate, log, and ask ``on_eval`` whether to go on."""
        metrics = dict(self.tracker.recent_metrics())
        if self.config.eval_episodes > 0:
            eval_seed = self.seed + EVAL_SEED_OFFSET
            if self.eval_env is None:
                self.eval_env = self.make_env(self.config.eval_episodes, eval_seed)
            metrics.update(evaluate_episodes(self.eval_env, self.env_action, seed=eval_seed))
            self.logger.log(self.global_step, {k: v for k, v in metrics.items() if "eval/" in k})
        self.last_eval = {k: v for k, v in metrics.items() if k.startswith("eval/")}
        return self.on_eval is None or self.on_eval(self.global_step, metrics) is not False

    def run_start_eval(self) -> None:
        """Evaluate the initial policy (the carried one with ``init_from``) at step 0, before
        any training step and before the training env's first observations enter the
        normaliser; logged and passed to ``on_eval(0, metrics)`` like the periodic ones
        (their return value is ignored, and ``final_metrics`` never take it). Needs
        ``eval_episodes > 0``; nothing happens otherwise."""
        if self.config.eval_episodes == 0:
            return
        eval_seed = self.seed + EVAL_SEED_OFFSET
        if self.eval_env is None:
            self.eval_env = self.make_env(self.config.eval_episodes, eval_seed)
        metrics = evaluate_episodes(self.eval_env, self.env_action, seed=eval_seed)
        self.logger.log(0, metrics)
        if self.on_eval is not None:
            self.on_eval(0, metrics)

    def check_finite(self, metrics: dict[str, float]) -> None:
        for name, value in metrics.items():
            if name not in NOT_CHECKED and not math.isfinite(value):
                raise DivergenceError(
                    f"{name} is {value} at step {self.global_step} (iteration "
                    f"{self.iteration_index}); lower the learning rate or check the rewards"
                )

    def perf_metrics(self, start: float) -> dict[str, float]:
        elapsed = time.perf_counter() - start
        perf = {
            "perf/sps": self.global_step / max(elapsed, 1e-9),
            "perf/wall_time_s": elapsed,
            "perf/cpu_percent": float(psutil.cpu_percent(None)),
            "perf/ram_percent": float(psutil.virtual_memory().percent),
        }
        if self.device.type == "cuda":
            with contextlib.suppress(Exception):  # needs pynvml
                perf["perf/gpu_percent"] = float(torch.cuda.utilization(self.device))
        return perf

    # --- checkpoints --------------------------------------------------------------------

    def save(self, path: Path) -> Path:
        return save_checkpoint(path, self.payload())

    def payload(self) -> dict[str, Any]:
        """What a checkpoint of this trainer holds (see :mod:`~uavspec.algos.common.checkpoint`)."""
        return {
            "algorithm": str(getattr(self.config, "kind")),  # noqa: B009
            "config": self.config.model_dump(mode="json"),
            "observation_size": self.obs_size,
            "action_size": self.act_size,
            "action_low": self.action_low.tolist(),
            "action_high": self.action_high.tolist(),
            "observation_layout": observation_layout(self.env),
            "actor_spec": self.actor_spec(),
            "modules": {name: m.state_dict() for name, m in self.modules().items()},
            "obs_normalizer": self.normalizer.state_dict() if self.normalizer else None,
            "global_step": self.global_step,
        }

    def load_initial(self, path: Path) -> None:
        """Start from a checkpoint's weights and observation statistics (``init_from``); the
        statistics keep their mean, with the count capped and the variance floored (config
        ``obs_norm_carry_count``, ``obs_norm_carry_var_floor``) so that they adapt to the new task."""
        self.load_payload(load_checkpoint(path))

    def load_payload(self, payload: dict[str, Any]) -> None:
        """:meth:`load_initial` from a checkpoint's dict (a role's part of a game checkpoint)."""
        check_compatible(
            payload,
            algorithm=str(getattr(self.config, "kind")),  # noqa: B009
            observation_size=self.obs_size,
            action_size=self.act_size,
        )
        saved_norm = payload["obs_normalizer"]
        if (saved_norm is None) != (self.normalizer is None):
            raise CompatibilityError(
                "checkpoint and config differ in normalize_obs: the weights expect "
                f"{'normalised' if saved_norm is not None else 'raw'} observations"
            )
        for name, module in self.modules().items():
            if name in payload["modules"]:
                load_module_state(module, payload["modules"][name], name)
        if self.normalizer is not None and saved_norm is not None:
            self.normalizer.load_state_dict(saved_norm)
            self.normalizer.rms.carry(
                self.config.obs_norm_carry_count, self.config.obs_norm_carry_var_floor
            )

    def close(self) -> None:
        self.env.close()
        if self.eval_env is not None:
            self.eval_env.close()
        self.logger.close_files()


@contextlib.contextmanager
def _progress(
    enabled: bool, total: int
) -> Iterator[Callable[[int, float, dict[str, float]], None]]:
    """A rich progress bar (steps, SPS, mean return, success rate), or a no-op."""
    if not enabled:
        yield lambda step, sps, recent: None
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    columns = (
        TextColumn("{task.completed:>9,.0f}/{task.total:,.0f} steps"),
        BarColumn(),
        TextColumn("{task.fields[sps]:>7,.0f} sps"),
        TextColumn("return {task.fields[ret]}"),
        TextColumn("success {task.fields[success]}"),
        TimeRemainingColumn(),
    )
    with Progress(*columns) as bar:
        task = bar.add_task("train", total=total, sps=0.0, ret="-", success="-")

        def advance(step: int, sps: float, recent: dict[str, float]) -> None:
            ret = recent.get("charts/episodic_return")
            success = recent.get("charts/success_rate")
            bar.update(
                task,
                completed=min(step, total),
                sps=sps,
                ret="-" if ret is None else f"{ret:.1f}",
                success="-" if success is None else f"{success:.0%}",
            )

        yield advance
