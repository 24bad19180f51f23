"""Optuna pieces of a stage: its sampler (seeded per slot), pruner and search-space suggestions.

``per_trial`` values are suggested as a categorical whose value the sampler fixes to the
slot's entry, so Optuna records them as parameters like the sampled ones.

A fresh sampler is made for each ask, seeded from the slot (see :mod:`uavspec.study.plan`):
TPE with ``constant_liar=False`` then depends only on the finished trials, so an interrupted
and resumed study samples what an uninterrupted one would. A retried slot reuses its earlier
parameters through :class:`optuna.samplers.PartialFixedSampler`.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from typing import Any

import optuna

from uavspec.spec.study import Pruner, Sampler


def make_sampler(
    spec: Sampler, seed: int, fixed: Mapping[str, Any] | None = None
) -> optuna.samplers.BaseSampler:
    """The stage's sampler seeded with ``seed``; ``fixed`` parameters are returned as given."""
    base: optuna.samplers.BaseSampler
    if spec.kind == "random":
        base = optuna.samplers.RandomSampler(seed=seed)
    else:
        base = optuna.samplers.TPESampler(
            seed=seed, n_startup_trials=spec.n_startup_trials, constant_liar=False
        )
    if fixed:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            return optuna.samplers.PartialFixedSampler(dict(fixed), base)
    return base


def make_pruner(spec: Pruner) -> optuna.pruners.BasePruner:
    if spec.kind == "none":
        return optuna.pruners.NopPruner()
    return optuna.pruners.MedianPruner(
        n_startup_trials=spec.n_startup_trials, n_warmup_steps=spec.n_warmup_steps
    )


def suggest(trial: optuna.Trial, space: Mapping[str, Any]) -> dict[str, Any]:
    """Draw every parameter of ``space`` (in its order); ``fixed`` ones are set, not drawn."""
    params: dict[str, Any] = {}
    for name, p in space.items():
        if p.kind == "uniform":
            params[name] = trial.suggest_float(name, p.low, p.high, step=p.step)
        elif p.kind == "log_uniform":
            params[name] = trial.suggest_float(name, p.low, p.high, log=True)
        elif p.kind == "int":
            params[name] = trial.suggest_int(name, p.low, p.high, step=p.step, log=p.log)
        elif p.kind in ("categorical", "per_trial"):  # per_trial: fixed by the sampler
            choices = p.choices if p.kind == "categorical" else list(dict.fromkeys(p.values))
            params[name] = trial.suggest_categorical(name, list(choices))
        else:
            params[name] = p.value
    return params


def sampled_names(space: Mapping[str, Any]) -> list[str]:
    """The names Optuna draws (every kind but ``fixed`` and ``per_trial``)."""
    return [name for name, p in space.items() if p.kind not in ("fixed", "per_trial")]


def per_trial_values(space: Mapping[str, Any], slot: int) -> dict[str, Any]:
    """The ``per_trial`` values of slot ``slot`` (the sampler returns them as given)."""
    return {name: p.values[slot] for name, p in space.items() if p.kind == "per_trial"}
