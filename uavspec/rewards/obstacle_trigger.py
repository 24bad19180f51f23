"""Penalty for entering an obstacle's proximity zone (quadrotor study)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import event_penalty
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import SceneInfo, Transition


class ObstacleTriggerConfig(RewardTermConfig):
    kind: Literal["obstacle_trigger"] = "obstacle_trigger"
    mode: Literal["per_step", "on_entry"] = Field(
        "per_step",
        description="per_step: every step inside the zone (a dense proximity cost); on_entry: "
        "once each time the UAV enters it (the paper's 'trigger event', as a Unity trigger "
        "collider's OnTriggerEnter).",
    )


@REWARD_TERMS.register("obstacle_trigger")
class ObstacleTrigger(RewardTerm):
    """``z_t = events.obstacle_trigger`` (inside an obstacle's ``trigger_margin`` without
    touching it). per_step: ``r = -1`` if ``z_t`` else ``0``; on_entry (stateful):
    ``r = -1`` if ``z_t and not z_{t-1}`` (``z`` is false at reset) else ``0``."""

    Config = ObstacleTriggerConfig
    config: ObstacleTriggerConfig

    def __init__(self, config: ObstacleTriggerConfig, scene: SceneInfo) -> None:
        super().__init__(config, scene)
        self.inside = np.zeros(0, dtype=bool)  # (N,) z_{t-1}, sized on the first reset or call

    def reset(self, num_envs: int, mask: np.ndarray) -> None:
        if self.inside.shape != (num_envs,):
            self.inside = np.zeros(num_envs, dtype=bool)
        self.inside[mask] = False

    def __call__(self, transition: Transition) -> np.ndarray:
        now = np.asarray(transition.events.obstacle_trigger, dtype=bool)
        if self.config.mode == "per_step":
            return event_penalty(now)
        if self.inside.shape != now.shape:
            self.inside = np.zeros(now.shape, dtype=bool)
        entered = now & ~self.inside
        self.inside = now.copy()
        return event_penalty(entered)
