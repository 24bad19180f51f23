"""Episode bookkeeping from a vector env's step results (autoreset mode SAME_STEP)."""

from __future__ import annotations

from collections import deque
from statistics import fmean  # exact (fsum): np.mean can vary in the last bit
from typing import Any

import numpy as np

from uavspec.sim.types import OUTCOMES

OUTCOME_NAMES: tuple[str, ...] = OUTCOMES[1:]
"""The outcomes an ended episode of a uavspec env has (every one is logged, zeros included)."""
OTHER_OUTCOME = "other"
"""The outcome of an ended episode whose env did not name one (where others did)."""


def final_observations(obs: np.ndarray, infos: dict[str, Any]) -> np.ndarray:
    """The true next observations (N, D): ``obs`` with ``infos["final_obs"]`` where the
    episode ended (on such a step ``obs`` is already the reset observation)."""
    mask = infos.get("_final_obs")
    if mask is None or not np.any(mask):
        return obs
    out = np.array(obs, copy=True)
    out[mask] = np.stack(list(infos["final_obs"][mask]))
    return out


class EpisodeTracker:
    """Returns, lengths, reward terms and outcomes of the episodes that end.

    Returns and lengths are summed here from the rewards (no wrapper needed); ``success`` and
    ``outcome`` come from ``infos["episode"]`` where the env provides them, and the summed
    per-episode contribution of each ``infos["reward_terms"][name]`` is recorded too.
    """

    def __init__(self, num_envs: int, window: int = 100) -> None:
        self.returns = np.zeros(num_envs, dtype=np.float64)
        self.lengths = np.zeros(num_envs, dtype=np.int64)
        self.term_sums: dict[str, np.ndarray] = {}
        self.finished: list[dict[str, Any]] = []
        self.recent: deque[dict[str, Any]] = deque(maxlen=window)
        self.episodes = 0

    def discard_running(self) -> None:
        """Forget the episodes in progress (after an explicit ``env.reset()``)."""
        self.returns[:] = 0.0
        self.lengths[:] = 0
        for sums in self.term_sums.values():
            sums[:] = 0.0

    def step(self, rewards: np.ndarray, dones: np.ndarray, infos: dict[str, Any]) -> None:
        """Account one vector step: rewards, dones (N,) and the step's infos."""
        self.returns += rewards
        self.lengths += 1
        for name, values in infos.get("reward_terms", {}).items():
            sums = self.term_sums.get(name)
            if sums is None:
                sums = self.term_sums[name] = np.zeros_like(self.returns)
            sums += values
        if not dones.any():
            return
        episode = infos.get("episode", {})
        mask = infos.get("_episode", np.zeros_like(dones))
        for i in np.flatnonzero(dones):
            record: dict[str, Any] = {
                "return": float(self.returns[i]),
                "length": int(self.lengths[i]),
            }
            if mask[i] and "success" in episode:
                record["success"] = bool(episode["success"][i])
            if mask[i] and "outcome" in episode:
                record["outcome"] = str(episode["outcome"][i])
            record["terms"] = {name: float(s[i]) for name, s in self.term_sums.items()}
            if mask[i] and "randomised" in episode:
                record["randomised"] = {k: float(v[i]) for k, v in episode["randomised"].items()}
            if mask[i] and "schedule" in episode:
                record["schedule"] = {k: int(v[i]) for k, v in episode["schedule"].items()}
            self.finished.append(record)
            self.recent.append(record)
        self.episodes += int(dones.sum())
        self.returns[dones] = 0.0
        self.lengths[dones] = 0
        for sums in self.term_sums.values():
            sums[dones] = 0.0

    def pop_metrics(self) -> dict[str, float]:
        """Means over the episodes finished since the last call (empty if none)."""
        metrics = summarise(self.finished)
        self.finished = []
        return metrics

    def recent_metrics(self) -> dict[str, float]:
        """Means over the last ``window`` finished episodes."""
        return summarise(list(self.recent))


def outcome_fractions(records: list[dict[str, Any]], prefix: str) -> dict[str, float]:
    """``<prefix>outcomes/<name>``: the fraction of ``records`` that ended with each outcome.

    Every name of :data:`OUTCOME_NAMES` is present (zeros included) and the fractions sum to 1
    over all the records (those without an outcome count as :data:`OTHER_OUTCOME`); {} when
    no record has an outcome (an env that does not name them)."""
    named = [str(r["outcome"]) for r in records if "outcome" in r]
    if not named:
        return {}
    names = list(OUTCOME_NAMES) + sorted(set(named) - set(OUTCOME_NAMES))
    if len(named) < len(records):
        names.append(OTHER_OUTCOME)
    counts = {name: named.count(name) for name in names}
    counts[OTHER_OUTCOME] = counts.get(OTHER_OUTCOME, 0) + len(records) - len(named)
    return {f"{prefix}outcomes/{n}": counts[n] / len(records) for n in names}


def summarise(records: list[dict[str, Any]]) -> dict[str, float]:
    """``charts/episodic_return``, ``charts/episode_length``, ``charts/success_rate``,
    ``charts/outcomes/<name>`` (fractions summing to 1, see :func:`outcome_fractions`),
    ``reward_terms/<name>`` (mean summed contribution), ``randomised/<path>`` (mean drawn
    value of each per-episode randomised parameter) and ``charts/schedule/<path>`` (the mean
    segment index of a stage's ``parameter_schedule`` the episodes drew from). Evaluation renames ``charts/`` to
    ``eval/``, so evaluation outcomes are ``eval/outcomes/<name>``."""
    if not records:
        return {}
    metrics = {
        "charts/episodic_return": fmean([r["return"] for r in records]),
        "charts/episode_length": fmean([r["length"] for r in records]),
    }
    successes = [r["success"] for r in records if "success" in r]
    if successes:
        metrics["charts/success_rate"] = fmean(successes)
    metrics.update(outcome_fractions(records, "charts/"))
    for name in sorted(records[-1]["terms"]):
        values = [r["terms"][name] for r in records if name in r["terms"]]
        metrics[f"reward_terms/{name}"] = fmean(values)
    drawn = [r["randomised"] for r in records if "randomised" in r]
    for name in sorted(drawn[-1] if drawn else []):
        metrics[f"randomised/{name}"] = fmean([d[name] for d in drawn if name in d])
    segments = [r["schedule"] for r in records if "schedule" in r]
    for name in sorted(segments[-1] if segments else []):
        metrics[f"charts/schedule/{name}"] = fmean([s[name] for s in segments if name in s])
    return metrics
