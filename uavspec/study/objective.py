"""A trial's objective (the stage's select rule), the selection of a stage's best trial, and
the evaluation callback that feeds Optuna's pruner and the stage's advance criterion."""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from statistics import fmean  # exact (fsum): np.mean can vary in the last bit
from typing import Any

import numpy as np
import optuna
from gymnasium.vector import VectorEnv, VectorWrapper
from optuna.trial import FrozenTrial, TrialState

from uavspec.spec.study import Advance, Select

OBJECTIVE = "objective"


def objective(evaluations: Sequence[dict[str, Any]], rule: Select) -> float | None:
    """Mean of ``rule.metric`` over the last ``rule.last_k`` evaluations that report it
    (finite values only); None if none does."""
    values = [
        float(e[rule.metric])
        for e in evaluations
        if isinstance(e.get(rule.metric), int | float) and math.isfinite(e[rule.metric])
    ]
    if not values:
        return None
    return fmean(values[-rule.last_k :])


def _rank(trial: FrozenTrial, rule: Select) -> tuple[float, int]:
    value = trial.user_attrs.get(OBJECTIVE)
    if not isinstance(value, int | float) or not math.isfinite(value):
        return (math.inf, int(trial.user_attrs.get("slot", 0)))
    return (-float(value) if rule.mode == "max" else float(value), int(trial.user_attrs["slot"]))


def select(trials: Sequence[FrozenTrial], rule: Select) -> FrozenTrial | None:
    """The best COMPLETE trial by ``rule`` (ties: lowest slot); if none completed, the best
    PRUNED one; None when neither exists."""
    for state in (TrialState.COMPLETE, TrialState.PRUNED):
        pool = [t for t in trials if t.state == state]
        if pool:
            return min(pool, key=lambda t: _rank(t, rule))
    return None


class EpisodeWindow(VectorWrapper):
    """Keeps the last ``n`` finished training episodes' success, return and length."""

    def __init__(self, env: VectorEnv, n: int) -> None:
        super().__init__(env)
        self.window: deque[dict[str, float]] = deque(maxlen=n)

    def step(self, actions: Any) -> Any:
        obs, rewards, terminated, truncated, infos = self.env.step(actions)
        mask = infos.get("_episode")
        if mask is not None and np.any(mask):
            episode = infos["episode"]
            for i in np.flatnonzero(mask):
                self.window.append(
                    {
                        "success_rate": float(bool(episode["success"][i])),
                        "episodic_return": float(episode["r"][i]),
                        "episode_length": float(episode["l"][i]),
                    }
                )
        return obs, rewards, terminated, truncated, infos

    def holds(self, rule: Advance) -> bool:
        """Whether the window is full and its mean of ``rule.metric`` >= ``rule.threshold``."""
        if len(self.window) < (self.window.maxlen or 0):
            return False
        return fmean([e[rule.metric] for e in self.window]) >= rule.threshold


@dataclass
class EvalCallback:
    """``on_eval`` of one trial: records each evaluation, reports the select metric to Optuna
    (pruning when it says so) and stops once the advance criterion holds on the training
    env's :class:`EpisodeWindow` (``windows[0]``, filled when the trainer makes its env)."""

    trial: optuna.Trial | None
    rule: Select
    prune: bool
    advance: Advance | None = None
    windows: list[EpisodeWindow] = field(default_factory=list)
    on_step: Callable[[int], None] | None = None
    evaluations: list[dict[str, Any]] = field(default_factory=list)
    pruned_at: int | None = None
    advanced_at: int | None = None

    def __call__(self, step: int, metrics: dict[str, float]) -> bool:
        record = {"step": int(step), **{k: float(v) for k, v in sorted(metrics.items())}}
        self.evaluations.append(record)
        if self.on_step is not None:
            self.on_step(step)
        value = record.get(self.rule.metric)
        if self.trial is not None and value is not None and math.isfinite(value):
            self.trial.report(value, int(step))
            if self.prune and self.trial.should_prune():
                self.pruned_at = int(step)
                return False
        if self.advance is not None and self.windows and self.windows[0].holds(self.advance):
            self.advanced_at = int(step)
            return False
        return True
