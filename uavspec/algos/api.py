"""The trainers' public entry points. Torch is imported only when a function runs."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel, ValidationError

from uavspec.algos.registry import ALGORITHM_CONFIGS
from uavspec.errors import UavspecError
from uavspec.spec.base import StrictModel
from uavspec.spec.models import AlgorithmSpec

if TYPE_CHECKING:
    from gymnasium.vector import VectorEnv

    from uavspec.algos.common.policy import Policy

MakeEnv = Callable[[int, int], "VectorEnv"]
"""``make_env(num_envs, seed)``: a vector env (Box obs (N, D), Box actions (N, A), SAME_STEP)."""

OnEval = Callable[[int, dict[str, float]], bool]
"""``on_eval(step, metrics)``; returning False stops training (e.g. an Optuna prune)."""


@dataclass(frozen=True)
class TrainResult:
    """What a finished (or stopped) run leaves behind."""

    checkpoint: Path
    metrics: Path
    final_metrics: dict[str, float] = field(default_factory=dict)
    stopped_early: bool = False
    perf: Path | None = None


def algorithm_config(algo: AlgorithmSpec | BaseModel) -> StrictModel:
    """The validated config model of ``algo`` (a spec entry or an already built config).

    Raises :class:`~uavspec.errors.UnknownKindError` for an unknown kind and
    :class:`~uavspec.errors.UavspecError` for invalid hyperparameters.
    """
    if isinstance(algo, AlgorithmSpec):
        cls = ALGORITHM_CONFIGS.get(algo.kind)
        try:
            return cls.model_validate(
                {"kind": algo.kind, "name": algo.name, **algo.hyperparameters}
            )
        except ValidationError as error:
            raise UavspecError(f"algorithm {algo.label!r}: {error}") from None
    kind = getattr(algo, "kind", None)
    if not isinstance(algo, StrictModel) or kind is None:
        raise UavspecError(f"algo must be an AlgorithmSpec or a config model, but got {algo!r}")
    if not isinstance(algo, ALGORITHM_CONFIGS.get(str(kind))):
        raise UavspecError(f"config of kind {kind!r} is a {type(algo).__name__}")
    return algo


def train(
    algo: AlgorithmSpec | StrictModel,
    make_env: MakeEnv,
    *,
    seed: int,
    logdir: Path,
    total_timesteps: int | None = None,
    init_from: Path | None = None,
    device: str = "cpu",
    eval_every: int | None = None,
    on_eval: OnEval | None = None,
    progress: bool = False,
    eval_at_start: bool = False,
) -> TrainResult:
    """Train ``algo`` on envs from ``make_env`` and write TensorBoard events, ``metrics.jsonl``
    (learning metrics, identical for identical seeds), ``perf.jsonl`` (timing/resources) and
    ``checkpoint.pt`` into ``logdir``.

    ``total_timesteps`` overrides the config's budget; ``init_from`` starts from a checkpoint's
    weights and observation normaliser (:class:`~uavspec.errors.CompatibilityError` if the
    algorithm or the observation/action sizes differ). Every ``eval_every`` env steps
    ``on_eval(step, metrics)`` is called (once at the end when training ends before the first
    of them); False stops training (``stopped_early``). ``eval_at_start`` also evaluates the
    initial policy (``init_from``'s, untrained) at step 0 and calls ``on_eval(0, metrics)``
    (its answer ignored; a periodic evaluation is never at step 0). NaN or
    infinite losses raise :class:`~uavspec.errors.DivergenceError`.
    """
    trainer = build_trainer(
        algorithm_config(algo),
        make_env,
        seed=seed,
        logdir=Path(logdir),
        total_timesteps=total_timesteps,
        device=device,
        eval_every=eval_every,
        on_eval=on_eval,
        progress=progress,
        eval_at_start=eval_at_start,
    )
    try:
        if init_from is not None:
            trainer.load_initial(Path(init_from))
        result: TrainResult = trainer.train()
    finally:
        trainer.close()
    return result


def build_trainer(config: StrictModel, make_env: MakeEnv, **options: Any) -> Any:
    """The trainer of ``config``'s kind (``uavspec.algos.<kind>.trainer.Trainer``), built with
    the keyword ``options`` of :func:`train` (seed, logdir, total_timesteps, device,
    eval_every, on_eval, progress, eval_at_start)."""
    kind = str(getattr(config, "kind"))  # noqa: B009 - every algorithm config has one
    module = importlib.import_module(f"uavspec.algos.{kind}.trainer")
    return module.Trainer(config, make_env, **options)


def load_policy(path: Path, *, device: str = "cpu", seed: int = 0) -> Policy:
    """The policy of a checkpoint: ``act(obs (N, D), deterministic=True) -> actions (N, A)``
    in the env's action bounds; ``seed`` seeds stochastic actions."""
    from uavspec.algos.common.policy import Policy

    return Policy.load(Path(path), device=device, seed=seed)
