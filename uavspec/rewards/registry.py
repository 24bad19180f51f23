"""The reward-term registry: ``kind`` -> :class:`~uavspec.rewards.base.RewardTerm` subclass."""

from __future__ import annotations

from uavspec.registry import Registry
from uavspec.rewards.base import RewardTerm

REWARD_TERMS: Registry[type[RewardTerm]] = Registry("reward term")
