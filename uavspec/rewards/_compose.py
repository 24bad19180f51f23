"""Compose reward terms into one reward: weighted sums per objective, then scalarisation.

For terms ``i`` with weights ``w_i`` and objectives ``o(i)`` (default ``"main"``)::

    c_i      = w_i * term_i(transition)                  (N,)  info["reward_terms"][name_i]
    v_k      = sum_{i: o(i) = k} c_i                     (N, K) per-objective vector
    reward   = sum_k v_k                                 (no scalarisation)
    reward   = sum_k theta_k * v_k                       (scalarisation: fixed or sampled theta)

Sampled weights ``theta`` are drawn per episode, uniform in each objective's range, then
normalised to sum to 1; a ``preference`` draws one ``theta`` per episode and weights its two
objectives ``theta`` and ``1 - theta`` (the others fixed); with ``observe`` the weights (or the
preference's theta) are appended to the observation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uavspec.rewards.base import RewardTerm
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import SceneInfo, Transition
from uavspec.spec.task import Rewards

DEFAULT_OBJECTIVE = "main"


@dataclass(frozen=True)
class RewardOutput:
    """One step's reward for N envs."""

    reward: np.ndarray  # (N,) float64
    terms: dict[str, np.ndarray]  # term name -> (N,) weighted contribution
    vector: np.ndarray  # (N, K) per-objective sums of contributions, K = len(objective_names)


def objective_names(rewards: Rewards) -> list[str]:
    """The objectives of ``rewards`` in vector order: the terms' (sorted), or the
    scalarisation's, which must be the same set (a ``ValueError`` otherwise)."""
    used = sorted({config.objective or DEFAULT_OBJECTIVE for config in rewards.terms})
    if rewards.scalarisation is None:
        return used
    named = rewards.scalarisation.objectives
    if set(named) != set(used):
        raise ValueError(
            f"scalarisation objectives must match the terms' objectives {used}, but got "
            f"{named} (terms without `objective` belong to {DEFAULT_OBJECTIVE!r})"
        )
    return named


def observed_objectives(rewards: Rewards) -> list[str]:
    """The objectives whose sampled weights are appended to the observation, in order (none
    without ``scalarisation.sample`` or ``preference`` and ``observe``); a preference appends
    one value, theta, named by its ``first`` objective."""
    s = rewards.scalarisation
    if s is None or not s.observe:
        return []
    if s.preference is not None:
        return [s.preference.first]
    if s.sample is None:
        return []
    return objective_names(rewards)


class RewardFunction:
    """The reward of one agent: its terms built from the registry, objectives and weights.

    ``rng`` draws the per-episode objective weights (``scalarisation.sample``) and nothing
    else; initial weights are drawn at construction so ``observed_weights`` is always defined.
    """

    def __init__(
        self, rewards: Rewards, scene: SceneInfo, num_envs: int, rng: np.random.Generator
    ) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be >= 1, but got num_envs={num_envs}")
        self.num_envs = num_envs
        self.scalarisation = rewards.scalarisation
        self._rng = rng
        self.terms: list[RewardTerm] = [
            REWARD_TERMS.get(config.kind)(config, scene)  # type: ignore[attr-defined]
            for config in rewards.terms
        ]
        self.term_names = [term.name for term in self.terms]
        duplicates = sorted({n for n in self.term_names if self.term_names.count(n) > 1})
        if duplicates:
            raise ValueError(
                f"reward term names must be unique (set `name`), but got duplicates {duplicates}"
            )
        term_objectives = [term.config.objective or DEFAULT_OBJECTIVE for term in self.terms]
        self.objective_names = objective_names(rewards)
        index = {name: k for k, name in enumerate(self.objective_names)}
        self._objective_index = np.array([index[o] for o in term_objectives], dtype=np.int64)
        self._plan = [  # what every step reads: term, name, weight, objective column
            (term, term.name, term.config.weight, int(k))
            for term, k in zip(self.terms, self._objective_index, strict=True)
        ]
        self._ranges = self._sample_ranges()
        self._weights = self._initial_weights()
        self._theta = np.zeros(num_envs)  # a preference's per-episode theta
        self.reset(np.ones(num_envs, dtype=bool))

    def _initial_weights(self) -> np.ndarray | None:
        """(N, K) weights: fixed ones broadcast, None without scalarisation or when sampled."""
        s = self.scalarisation
        if s is None or s.weights is None:
            return None
        row = np.array([s.weights[name] for name in self.objective_names], dtype=np.float64)
        return np.tile(row, (self.num_envs, 1))

    def _sample_ranges(self) -> np.ndarray | None:
        """(K, 2) per-objective weight ranges, or None when weights are not sampled."""
        s = self.scalarisation
        if s is None or s.sample is None:
            return None
        ranges = np.array([s.sample[name] for name in self.objective_names], dtype=np.float64)
        if np.any(ranges[:, 0] < 0) or not np.any(ranges[:, 1] > 0):
            raise ValueError(
                "scalarisation.sample ranges must be >= 0 with some positive weight, but got "
                f"{dict(zip(self.objective_names, ranges.tolist(), strict=True))}"
            )
        return ranges

    def _sample_weights(self, ranges: np.ndarray, m: int) -> np.ndarray:
        """(m, K) weights uniform in ``ranges`` (K, 2), normalised to sum to 1 per row."""
        theta = self._rng.uniform(ranges[:, 0], ranges[:, 1], size=(m, ranges.shape[0]))
        total = theta.sum(axis=1, keepdims=True)
        return np.where(total > 0, theta / np.where(total > 0, total, 1.0), 1.0 / ranges.shape[0])

    def reset(self, mask: np.ndarray) -> None:
        """New episodes where ``mask`` (N,) holds: clear stateful terms, redraw sampled weights."""
        mask = np.asarray(mask, dtype=bool)
        for term in self.terms:
            term.reset(self.num_envs, mask)
        if self._ranges is not None:
            if self._weights is None:
                self._weights = np.zeros((self.num_envs, self._ranges.shape[0]))
            self._weights[mask] = self._sample_weights(self._ranges, int(mask.sum()))
        preference = None if self.scalarisation is None else self.scalarisation.preference
        if preference is not None:
            m = int(mask.sum())
            self._set_theta(mask, self._rng.uniform(preference.range[0], preference.range[1], m))

    def _set_theta(self, mask: np.ndarray, theta: np.ndarray) -> None:
        """A preference's ``theta`` (m,) and the weights it gives, in the envs of ``mask``."""
        preference = self.scalarisation.preference if self.scalarisation is not None else None
        assert preference is not None
        if self._weights is None:
            self._weights = np.zeros((self.num_envs, len(self.objective_names)))
        self._theta[mask] = theta
        for k, name in enumerate(self.objective_names):
            if name == preference.first:
                self._weights[mask, k] = theta
            elif name == preference.second:
                self._weights[mask, k] = 1.0 - theta
            else:
                self._weights[mask, k] = preference.fixed[name]

    def share_preference(self, source: RewardFunction, mask: np.ndarray) -> None:
        """Take ``source``'s theta in the envs of ``mask`` (a ``shared`` preference: one theta
        per game); both must have a preference."""
        mask = np.asarray(mask, dtype=bool)
        self._set_theta(mask, source._theta[mask])

    def weights(self) -> np.ndarray | None:
        """(N, K) current objective weights (a copy), or None without scalarisation."""
        return None if self._weights is None else self._weights.copy()

    def observed_weights(self) -> np.ndarray | None:
        """(N, K) float32 sampled weights (or (N, 1) theta of a preference) when
        ``scalarisation.observe``, else None."""
        s = self.scalarisation
        if s is not None and s.preference is not None:
            return self._theta.astype(np.float32)[:, None] if s.observe else None
        if self._weights is None or self._ranges is None or s is None or not s.observe:
            return None
        return self._weights.astype(np.float32)

    def __call__(self, transition: Transition) -> RewardOutput:
        n = self.num_envs
        contributions: dict[str, np.ndarray] = {}
        objectives = len(self.objective_names)
        # one objective: its column summed as a contiguous (N,) (the same additions from 0)
        column = np.zeros(n) if objectives == 1 else None
        vector = np.zeros((n, objectives)) if column is None else column.reshape(n, 1)
        shape = (n,)
        for term, name, weight, k in self._plan:
            value = term(transition)
            if value.__class__ is not np.ndarray or value.dtype != np.float64:
                value = np.asarray(value, dtype=np.float64)
            if value.shape != shape:
                raise ValueError(
                    f"reward term {name!r} must return shape ({n},), but got {value.shape}"
                )
            contribution = weight * value
            contributions[name] = contribution
            if column is not None:
                column += contribution
            else:
                vector[:, k] += contribution
        if self._weights is not None:
            reward = np.einsum("nk,nk->n", vector, self._weights)
        elif column is not None:
            reward = column.copy()  # the sum of one column from 0 (never -0): the column
        else:
            reward = vector.sum(axis=1)
        return RewardOutput(reward=reward, terms=contributions, vector=vector)
