"""Fly away from another agent at full speed, turning along the world's walls, the ground and
the ceiling instead of into them."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.policies.base import GameView
from uavspec.policies.facts import AgentFacts
from uavspec.policies.registry import SCRIPTS
from uavspec.policies.scripts._velocity import unit
from uavspec.policies.scripts.base import Script, ScriptConfig
from uavspec.sim.types import BodyState
from uavspec.spec.base import NonNegativeFloat, PositiveFloat

_PASSES = 3
"""Sweeps of the slide over every surface (three settle a corner of three surfaces)."""


class EvadeConfig(ScriptConfig):
    script: Literal["evade"] = "evade"
    other: str = Field(description="The agent evaded: another agent's `name`.")
    margin: PositiveFloat = Field(
        4.0,
        description="Distance [m] beyond `clearance` from a wall, the ground or the ceiling "
        "at which the evader starts to turn along it.",
    )
    clearance: NonNegativeFloat = Field(
        1.0,
        description="Gap [m] between the body and a surface at which no motion into it is "
        "left; closer, the evader backs away from it.",
    )
    speed: PositiveFloat | None = Field(
        None, description="Speed [m/s], capped at the agent's full speed; default: full speed."
    )


@SCRIPTS.register("evade")
class Evade(Script):
    """Start from ``d = unit(p - p_o)``, away from the other. For each surface of the world
    (inward normal ``n``, gap ``g`` between it and the body) with weight
    ``w = clip(1 - (g - clearance) / margin, 0, 1)``, the part of ``d`` into it,
    ``c = min(d . n, 0)``, is replaced by a slide along it: ``d <- d - w c n + w |c| t``, ``t``
    the unit tangential part of ``d`` (or a horizontal tangent when there is none), in
    ``_PASSES`` sweeps over the walls, then the ground and the ceiling. Then
    ``v = s unit(d)``, ``s`` the full speed along it (or ``speed``), and a last sweep fades
    what is left of ``v`` into each surface, ``v <- v - w min(v . n, 0) n`` (no approach at
    the clearance), and backs away inside it: ``v <- v + clip(1 - g / clearance, 0, 1) s n``.
    ``v = 0`` once the other is out of play."""

    Config = EvadeConfig
    config: EvadeConfig

    def __init__(
        self, config: EvadeConfig, agent: AgentFacts, agents: Mapping[str, AgentFacts]
    ) -> None:
        super().__init__(config, agent, agents)
        self.other = self.other_agent("other")

    def velocity(self, view: GameView, body: BodyState) -> np.ndarray:
        c, p = self.config, body.position
        d = unit(p - view.bodies[self.other].position)
        d[np.linalg.norm(d, axis=1) == 0.0] = (1.0, 0.0, 0.0)  # on top of each other
        surfaces = [
            (normal, np.clip(1.0 - (gap - c.clearance) / c.margin, 0.0, 1.0)[:, None], gap)
            for normal, gap in self._surfaces(p)
        ]
        for _ in range(_PASSES):  # a slide along one surface may lead into another (corners)
            for normal, w, _gap in surfaces:
                into = np.minimum(np.sum(d * normal, axis=1), 0.0)[:, None]
                d = d - w * into * normal + w * np.abs(into) * _tangent(d, normal)
        direction = unit(d)
        s = self.speed(direction, c.speed)[:, None]
        v = direction * s
        for normal, w, gap in surfaces:  # what is left into a surface fades; inside, back off
            into = np.minimum(np.sum(v * normal, axis=1), 0.0)[:, None]
            v = v - w * into * normal
            if c.clearance > 0.0:
                v = v + np.clip(1.0 - gap / c.clearance, 0.0, 1.0)[:, None] * s * normal
        return np.where(view.alive[self.other][:, None], v, 0.0)

    def _surfaces(self, p: np.ndarray) -> Iterator[tuple[np.ndarray, np.ndarray]]:
        """(inward unit normal (N, 3), gap (N,) [m] from the body's surface) of each bound."""
        scene, r, n = self.agent.scene, self.agent.scene.collision_radius, p.shape[0]

        def axis(k: int, sign: float) -> np.ndarray:
            out = np.zeros((n, 3))
            out[:, k] = sign
            return out

        if scene.world_shape != "cylinder":  # box or planar
            for k, (low, high) in enumerate((scene.world_x, scene.world_y)):
                yield axis(k, 1.0), p[:, k] - low - r
                yield axis(k, -1.0), high - p[:, k] - r
        else:
            offset = np.zeros((n, 3))
            offset[:, :2] = p[:, :2] - np.asarray(scene.world_center)
            rho = np.linalg.norm(offset, axis=1)
            inward = -unit(offset)
            inward[rho == 0.0] = (1.0, 0.0, 0.0)  # at the centre: far from the wall anyway
            yield inward, scene.world_radius - rho - r
        top = scene.ground + scene.ceiling  # the vertical bounds last: the slides end on them
        yield axis(2, 1.0), p[:, 2] - scene.ground - r
        yield axis(2, -1.0), top - p[:, 2] - r


def _tangent(d: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Unit part of ``d`` (N, 3) along the surface of ``normal``; where ``d`` is straight into
    it, the horizontal tangent ``z x n`` (walls) or +x (the ground and the ceiling)."""
    along = unit(d - np.sum(d * normal, axis=1)[:, None] * normal)
    fallback = np.stack([-normal[:, 1], normal[:, 0], np.zeros(len(d))], axis=1)
    fallback[np.linalg.norm(fallback, axis=1) == 0.0] = (1.0, 0.0, 0.0)
    none = np.linalg.norm(along, axis=1) == 0.0
    return np.where(none[:, None], fallback, along)
