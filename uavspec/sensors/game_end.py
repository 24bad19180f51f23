"""How the game ended for the aircraft: Chen et al. (2024)'s state 13, the end code."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.sensors.base import Sensor, SensorConfig, constant_bounds
from uavspec.sensors.registry import SENSORS
from uavspec.sim.types import END_CODES, Frame
from uavspec.spec.base import PositiveFloat


class GameEndConfig(SensorConfig):
    kind: Literal["game_end"] = "game_end"
    scale: PositiveFloat = Field(
        1.0,
        description="Code that maps to 1 (the paper's raw codes 0-4: 1; 4 maps them to [0, 1]).",
    )


@SENSORS.register("game_end")
class GameEnd(Sensor):
    """``code / scale`` with ``code`` the index in :data:`~uavspec.sim.types.END_CODES` of how
    the last step ended the game for this agent: 0 while it goes on, 1 crashed (its own crash
    or a ``below_height`` outcome naming it), 2 won, 3 lost, 4 tie or time limit.

    Nonzero only in the observation that ends an agent's episode (the terminal observation of
    ``infos["final_obs"]``), never in one a policy acts on; an off-policy learner meets it in
    the next-state of its last transition (bootstrapped where the time limit cut the game).
    Games only: a one-agent spec with this sensor is refused at load time (the one-agent
    simulator has no game to end).
    """

    Config = GameEndConfig
    config: GameEndConfig

    @property
    def reads_end_code(self) -> bool:
        return True

    def components(self) -> list[tuple[str, int]]:
        return [("code", 1)]

    def read(self, frame: Frame) -> np.ndarray:
        if frame.end_code is None:  # no step led here (a reset), or no game (refused at load)
            return np.zeros((frame.step.shape[0], 1), dtype=np.float32)
        return (frame.end_code / self.config.scale).astype(np.float32)[:, None]

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return constant_bounds(self.width, 0.0, (len(END_CODES) - 1) / self.config.scale)
