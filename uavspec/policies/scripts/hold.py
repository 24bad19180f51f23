"""Hold position: a zero velocity set-point (brake, then hover where the agent is)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.policies.base import GameView
from uavspec.policies.registry import SCRIPTS
from uavspec.policies.scripts.base import Script, ScriptConfig
from uavspec.sim.types import BodyState


class HoldConfig(ScriptConfig):
    script: Literal["hold"] = "hold"


@SCRIPTS.register("hold")
class Hold(Script):
    """``v = 0``: every channel 0 (velocity control brakes to a stop and holds there)."""

    Config = HoldConfig
    config: HoldConfig

    def velocity(self, view: GameView, body: BodyState) -> np.ndarray:
        return np.zeros_like(body.position)
