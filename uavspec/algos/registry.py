"""Algorithm registries. Configs are torch-free (the spec loader checks hyperparameters with
them); trainers are imported lazily by kind, so ``uavspec validate`` never imports torch."""

from __future__ import annotations

import difflib
from typing import Any

from uavspec.registry import Registry
from uavspec.spec.base import StrictModel

ALGORITHM_CONFIGS: Registry[type[StrictModel]] = Registry("algorithm kind")

STUDY_KEYS = ("kind", "name", "enabled")
"""Keys of an algorithm entry that belong to the study, not to the algorithm's training."""

ALIASES: dict[str, tuple[str, ...]] = {
    "lr": ("learning_rate", "policy_lr", "q_lr"),
    "actor_lr": ("policy_lr", "learning_rate"),
    "critic_lr": ("q_lr", "value_lr"),
    "pi_lr": ("policy_lr", "learning_rate"),
    "vf_lr": ("value_lr", "q_lr"),
    "n_envs": ("num_envs",),
    "n_steps": ("num_steps", "max_steps"),
    "n_epochs": ("update_epochs",),
    "epochs": ("update_epochs",),
    "minibatches": ("num_minibatches",),
    "clip_range": ("clip_coef",),
    "clip": ("clip_coef",),
    "lambda": ("gae_lambda",),
    "lam": ("gae_lambda",),
    "discount": ("gamma",),
    "timesteps": ("total_timesteps",),
    "steps": ("total_timesteps",),
    "episodes": ("num_episodes",),
    "entropy_coef": ("ent_coef",),
    "value_coef": ("vf_coef",),
    "grad_clip": ("max_grad_norm",),
    "buffer": ("buffer_size",),
    "polyak": ("tau",),
    "noise": ("exploration_noise",),
}
"""Names other libraries (SB3, CleanRL, Spinning Up) use, and ours for them, in order of
preference; only the names the algorithm has are suggested."""


def with_hyperparameter(entry: dict[str, Any], name: str, value: Any) -> dict[str, Any]:
    """``entry`` with ``name`` set to ``value``; a dotted name (``roles.pursuer.algorithm.
    learning_rate``) sets a nested key, copying the mappings along its path."""
    head, _, rest = name.partition(".")
    out = dict(entry)
    if not rest:
        out[head] = value
        return out
    inner = out.get(head)
    out[head] = with_hyperparameter(inner if isinstance(inner, dict) else {}, rest, value)
    return out


def hyperparameter_names(config: type[StrictModel]) -> list[str]:
    """The hyperparameters of an algorithm config, in declaration order (no study keys)."""
    return [name for name in config.model_fields if name not in STUDY_KEYS]


def suggest_hyperparameter(name: str, names: list[str]) -> str | None:
    """The hyperparameter ``name`` most likely means: a known alias, else the closest name."""
    for candidate in ALIASES.get(name.lower(), ()):
        if candidate in names:
            return candidate
    close = difflib.get_close_matches(name, names, n=1, cutoff=0.6)
    return close[0] if close else None


def unknown_hyperparameter(name: str, kind: str) -> str:
    """``'lr' is not a hyperparameter of ppo; did you mean 'learning_rate'? (ppo has: ...)``."""
    names = hyperparameter_names(ALGORITHM_CONFIGS.get(kind))
    guess = suggest_hyperparameter(name, names)
    hint = f"; did you mean {guess!r}?" if guess else ""
    listed = ", ".join(sorted(names))
    return f"{name!r} is not a hyperparameter of {kind}{hint} ({kind} has: {listed})"
