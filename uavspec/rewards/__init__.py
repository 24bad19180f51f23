"""Reward terms, one file each, registered by ``kind`` (files are found on import)."""

from uavspec.registry_loader import import_plugins
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS

import_plugins(__name__, __path__)

__all__ = ["REWARD_TERMS", "RewardTerm", "RewardTermConfig"]
