"""Fly to the scenario's target and settle on it."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.policies.base import GameView
from uavspec.policies.registry import SCRIPTS
from uavspec.policies.scripts._velocity import unit
from uavspec.policies.scripts.base import Script, ScriptConfig
from uavspec.sim.types import BodyState
from uavspec.spec.base import PositiveFloat


class GotoTargetConfig(ScriptConfig):
    script: Literal["goto_target"] = "goto_target"
    speed: PositiveFloat | None = Field(
        None, description="Cruise speed [m/s], capped at the agent's full speed; default: full."
    )
    approach_time: PositiveFloat = Field(
        1.0,
        description="Within `speed * approach_time` of the target the speed is distance / "
        "approach_time [s], so the agent settles on it instead of overshooting.",
    )


@SCRIPTS.register("goto_target")
class GotoTarget(Script):
    """``v = min(s, d / approach_time) * unit(target - p)``, ``d = |target - p|`` and ``s``
    the full speed along that direction (or ``speed``)."""

    Config = GotoTargetConfig
    config: GotoTargetConfig

    def velocity(self, view: GameView, body: BodyState) -> np.ndarray:
        offset = view.target - body.position
        direction = unit(offset)
        distance = np.linalg.norm(offset, axis=1)
        speed = np.minimum(
            self.speed(direction, self.config.speed), distance / self.config.approach_time
        )
        return direction * speed[:, None]
