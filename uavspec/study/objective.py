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


PINNED = "slot"
"""``decided_by`` of a selection pinned by ``select.slot``."""
SLOT_ORDER = "slot order"
"""``decided_by`` when every ranked metric tied and the lowest slot won."""


def metric_mean(evaluations: Sequence[dict[str, Any]], metric: str, last_k: int) -> float | None:
    """Mean of ``metric`` over the last ``last_k`` evaluations that report it (finite values
    only); None if none does."""
    values = [
        float(e[metric])
        for e in evaluations
        if isinstance(e.get(metric), int | float) and math.isfinite(e[metric])
    ]
    if not values:
        return None
    return fmean(values[-last_k:])


def objective(evaluations: Sequence[dict[str, Any]], rule: Select) -> float | None:
    """Mean of ``rule.metric`` over the last ``rule.last_k`` evaluations that report it
    (finite values only); None if none does."""
    return metric_mean(evaluations, rule.metric, rule.last_k)


@dataclass(frozen=True)
class Selection:
    """The selected trial and what decided it: :data:`PINNED`, the select metric, the first
    tie-breaker metric that differed, or :data:`SLOT_ORDER`."""

    trial: FrozenTrial
    decided_by: str


def _signed(value: Any, mode: str) -> float:
    """Sort key of a metric value: smaller is better; missing or non-finite last."""
    if not isinstance(value, int | float) or not math.isfinite(value):
        return math.inf
    return -float(value) if mode == "max" else float(value)


def _levels(trial: FrozenTrial, rule: Select) -> tuple[float, ...]:
    """The trial's sort keys: the objective, then each tie-breaker's mean over the trial's
    own recorded evaluations (a finished trial's attributes only: --jobs safe)."""
    evaluations = trial.user_attrs.get("evaluations") or []
    keys = [_signed(trial.user_attrs.get(OBJECTIVE), rule.mode)]
    for breaker in rule.tie_breakers:
        value = metric_mean(evaluations, breaker.metric, rule.last_k)
        keys.append(_signed(value, breaker.mode))
    return tuple(keys)


def _decider(ranked: Sequence[FrozenTrial], rule: Select) -> str:
    if len(ranked) < 2:
        return rule.metric
    names = [rule.metric, *(b.metric for b in rule.tie_breakers)]
    best, runner_up = _levels(ranked[0], rule), _levels(ranked[1], rule)
    for name, a, b in zip(names, best, runner_up, strict=True):
        if a != b:
            return name
    return SLOT_ORDER


def selection(trials: Sequence[FrozenTrial], rule: Select) -> Selection | None:
    """The trial of slot ``rule.slot`` if it finished (COMPLETE or PRUNED); else the best
    COMPLETE trial by ``rule`` (ties: ``rule.tie_breakers`` in order, then the lowest slot);
    if none completed, the best PRUNED one; None when neither exists."""
    finished = (TrialState.COMPLETE, TrialState.PRUNED)
    if rule.slot is not None:
        pinned = [
            t for t in trials if t.state in finished and t.user_attrs.get("slot") == rule.slot
        ]
        if pinned:
            return Selection(pinned[0], PINNED)
    for state in finished:
        pool = [t for t in trials if t.state == state]
        if pool:
            ranked = sorted(pool, key=lambda t: (*_levels(t, rule), int(t.user_attrs["slot"])))
            return Selection(ranked[0], _decider(ranked, rule))
    return None


def select(trials: Sequence[FrozenTrial], rule: Select) -> FrozenTrial | None:
    """The trial :func:`selection` selects (None when there is none)."""
    chosen = selection(trials, rule)
    return None if chosen is None else chosen.trial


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


CARRIED_STEP = 0
"""The step of the evaluation of a carried-over policy before its stage trains."""


@dataclass
class EvalCallback:
    """``on_eval`` of one trial: records each evaluation, reports the select metric to Optuna
    (pruning when it says so) and stops once the advance criterion holds on the training
    env's :class:`EpisodeWindow` (``windows[0]``, filled when the trainer makes its env).

    The evaluation at step 0 (:data:`CARRIED_STEP`: the carried policy before any training,
    see ``train(eval_at_start=True)``) is kept apart as ``carried``: it is not among
    ``evaluations``, so the objective's ``last_k`` window and the tie-breakers never average
    it in, it is not reported to Optuna (its value says nothing of the trial's
    hyperparameters, so the pruner must not compare it) and it cannot advance the stage."""

    trial: optuna.Trial | None
    rule: Select
    prune: bool
    advance: Advance | None = None
    windows: list[EpisodeWindow] = field(default_factory=list)
    on_step: Callable[[int], None] | None = None
    evaluations: list[dict[str, Any]] = field(default_factory=list)
    carried: dict[str, Any] | None = None
    pruned_at: int | None = None
    advanced_at: int | None = None

    def __call__(self, step: int, metrics: dict[str, float]) -> bool:
        record = {"step": int(step), **{k: float(v) for k, v in sorted(metrics.items())}}
        if step == CARRIED_STEP:
            self.carried = record
            return True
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
