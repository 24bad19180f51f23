"""Discriminated unions of plugin configs, built from the registries.

Adding a plugin file (a dynamics model, a sensor, a reward term) adds its ``Config`` here; the
spec never lists plugins by hand.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, Union

from pydantic import Field

from uavspec.rewards import REWARD_TERMS
from uavspec.sensors import SENSORS
from uavspec.sim.dynamics import DYNAMICS
from uavspec.sim.outcomes import OUTCOME_KINDS


def _union(configs: list[type[Any]]) -> Any:
    if len(configs) == 1:
        return configs[0]
    return Annotated[Union[tuple(configs)], Field(discriminator="kind")]  # noqa: UP007


if TYPE_CHECKING:
    from uavspec.rewards.base import RewardTermConfig as RewardTermSpec
    from uavspec.sensors.base import SensorConfig as SensorSpec
    from uavspec.sim.outcomes import OutcomeConfig as OutcomeSpec
    from uavspec.spec.base import StrictModel as DynamicsConfig
else:
    DynamicsConfig = _union([cls.Config for _, cls in DYNAMICS.items()])
    SensorSpec = _union([cls.Config for _, cls in SENSORS.items()])
    RewardTermSpec = _union([cls.Config for _, cls in REWARD_TERMS.items()])
    OutcomeSpec = _union([cls.Config for _, cls in OUTCOME_KINDS.items()])

__all__ = ["DynamicsConfig", "OutcomeSpec", "RewardTermSpec", "SensorSpec"]
