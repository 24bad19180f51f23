"""Dense distance-to-another-agent shaping (linear penalty or exponential reward)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import other_agent
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import SceneInfo, Transition
from uavspec.spec.base import PositiveFloat


class AgentDistanceConfig(RewardTermConfig):
    kind: Literal["agent_distance"] = "agent_distance"
    other: str = Field(description="The other agent's `name`.")
    shape: Literal["linear", "exponential"] = Field(
        "linear", description="-d/scale (linear penalty) or exp(-d/scale) (reward in (0, 1])."
    )
    scale: PositiveFloat | None = Field(
        None, description="Length scale [m]; default: the world's horizontal extent."
    )


@REWARD_TERMS.register("agent_distance")
class AgentDistance(RewardTerm):
    """``d = |p - p_other|`` [m] after the step, ``p_other`` the position of agent ``other``;
    ``r = -d / scale`` (``shape: linear``) or ``r = exp(-d / scale)`` (``shape: exponential``).
    A pursuer takes a weight > 0; an evader a weight < 0 (linear: paid to keep away)."""

    Config = AgentDistanceConfig
    config: AgentDistanceConfig

    def __init__(self, config: AgentDistanceConfig, scene: SceneInfo) -> None:
        super().__init__(config, scene)
        self.scale = float(config.scale if config.scale is not None else scene.horizontal_extent)

    def __call__(self, transition: Transition) -> np.ndarray:
        after = transition.after
        other = other_agent(after, self.config.other, "agent_distance")
        d = np.linalg.norm(after.body.position - other.position, axis=1) / self.scale
        return -d if self.config.shape == "linear" else np.exp(-d)
