"""Ray perception in the style of ML-Agents' RayPerceptionSensor, for N envs at once.

Rays fan out in azimuth (0 = forward, positive = left) on one or more elevation layers
(0 = horizontal, negative = down). Per ray the reading is ``len(tags) + 2`` numbers::

    [one-hot of the detected tag ..., miss, distance / max_length]

``miss`` is 1 when nothing detectable was hit, and the distance is then 1.

``cast_radius`` > 0 makes every ray a sphere cast, as ML-Agents' "Sphere Cast Radius" (0.5 m
by default there): the reading is how far a ball of that radius travels before it touches
something. It is computed exactly as a ray cast against the inflated scene (each solid grown
by the radius: trunks and spheres by ``r``, the ground raised, the ceiling lowered and the
walls moved in by ``r``); a trunk's top rim is grown as a flat cap, not rounded, and a ball
that starts overlapping a solid reads it at distance 0 (ML-Agents would skip that collider).
Thin obstacles between two rays are then seen from ``r / sin(spacing / 2)`` farther away. A hit on something
whose tag is not listed blocks the ray and reads as a miss (ML-Agents would report the hit
fraction with no tag). The world boundary (ceiling and walls) is virtual: it is cast, and
blocks rays, only when ``"boundary"`` is listed in ``tags``.

In a game of several agents, listing ``"agent"`` in ``tags`` makes every other agent a sphere
of ``agent_radius`` (grown by ``cast_radius``) that the rays see: the tag reads ``agent`` where
one is the nearest hit. The agent itself (the body at the ray origin) is not seen; an agent out
of play stays where it was and is still seen. One-agent frames have no other agents, and their
readings are unchanged.

With the ``numba`` backend (:mod:`uavspec.sim._jit`) a reading is one compiled call
(:mod:`uavspec.sensors._rays_kernel`: directions, casts and encoding per env); the numpy path
below is the reference.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from uavspec.sensors import _rays_kernel
from uavspec.sensors._frames import yaw_of
from uavspec.sensors.base import Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS
from uavspec.sim import _geometry_kernel, _jit
from uavspec.sim.geometry import TAG_AGENT, TAG_NAMES, Walls, cast_rays, sphere_distances
from uavspec.sim.rotation import quat_to_matrix
from uavspec.sim.types import BodyState, Frame, SceneInfo
from uavspec.spec.base import PositiveFloat

RayTag = Literal["ground", "obstacle", "target", "boundary", "agent"]


AGENT_RADIUS = 0.3
"""The default ``agent_radius`` [m]."""


def _default_tags() -> list[RayTag]:
    return ["ground", "obstacle", "target"]


class RaysConfig(SensorConfig):
    kind: Literal["rays"] = "rays"
    rays_per_direction: int = Field(
        3, ge=0, le=64, description="Rays on each side of the centre ray (fan mode)."
    )
    max_ray_degrees: float = Field(
        70.0, gt=0, le=180, description="Half angle of the fan [deg]: the outermost azimuth."
    )
    angles_deg: list[float] | None = Field(
        None, description="Explicit azimuths [deg] (0 = forward, + = left); replaces the fan."
    )
    elevations_deg: list[float] = Field(
        default_factory=lambda: [0.0],
        min_length=1,
        description="Elevation of each layer [deg] (0 = horizontal, negative = down).",
    )
    max_length: PositiveFloat = Field(20.0, description="Ray length [m].")
    tags: list[RayTag] = Field(
        default_factory=_default_tags,
        min_length=1,
        description="What the rays detect, in one-hot order; `agent`: the other agents of a "
        "game (spheres of `agent_radius`).",
    )
    agent_radius: PositiveFloat = Field(
        AGENT_RADIUS,
        description="Radius [m] of the sphere another agent is to the rays (tag `agent`).",
        exclude_if=lambda value: value == AGENT_RADIUS,  # specs dump (and hash) as before
    )
    frame: Literal["heading", "body"] = Field(
        "heading", description="Rays turn with the heading only (level) or the full attitude."
    )
    cast_radius: float = Field(
        0.0,
        ge=0.0,
        description="Sphere-cast radius [m] (ML-Agents' Sphere Cast Radius); 0 = thin rays.",
    )

    @model_validator(mode="after")
    def _check(self) -> RaysConfig:
        fan = {"rays_per_direction", "max_ray_degrees"} & self.model_fields_set
        if self.angles_deg is not None and fan:
            raise ValueError(f"give angles_deg or a fan ({', '.join(sorted(fan))}), not both")
        if self.angles_deg is not None and not self.angles_deg:
            raise ValueError("angles_deg must list at least one azimuth, but got []")
        if len(set(self.tags)) != len(self.tags):
            raise ValueError(f"tags must be unique, but got tags={self.tags}")
        if any(abs(e) > 90 for e in self.elevations_deg):
            raise ValueError(f"elevations_deg must be in [-90, 90], but got {self.elevations_deg}")
        return self

    @property
    def azimuths_deg(self) -> list[float]:
        """Azimuths [deg]; the fan is ordered as ML-Agents: centre, then right/left outwards."""
        if self.angles_deg is not None:
            return list(self.angles_deg)
        n = self.rays_per_direction
        step = self.max_ray_degrees / n if n else 0.0
        out = [0.0]
        for i in range(1, n + 1):
            out += [-i * step, i * step]
        return out


def ray_directions(azimuths_deg: list[float], elevations_deg: list[float]) -> np.ndarray:
    """(R, 3) unit vectors in the sensor frame, layer by layer: ``(cos e cos a, cos e sin a,
    sin e)`` for each elevation ``e`` (outer) and azimuth ``a`` (inner)."""
    el = np.radians(np.repeat(elevations_deg, len(azimuths_deg)))
    az = np.radians(np.tile(azimuths_deg, len(elevations_deg)))
    return np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=1)


@SENSORS.register("rays")
class Rays(Sensor):
    """Ray casts from the body position; see the module docstring for the per-ray layout."""

    Config = RaysConfig
    config: RaysConfig

    def __init__(self, config: SensorConfig, scene: SceneInfo) -> None:
        super().__init__(config, scene)
        cfg = self.config
        self.local = ray_directions(cfg.azimuths_deg, cfg.elevations_deg)
        self.codes = np.array([TAG_NAMES.index(t) for t in cfg.tags], dtype=np.int8)
        boundary = "boundary" in cfg.tags
        r = cfg.cast_radius
        self.ground = scene.ground + r
        self.target_radius = scene.target_radius + r
        self.ceiling = scene.ground + scene.ceiling - r if boundary else None
        self.walls = Walls.from_scene(scene).shrunk(r) if boundary else None
        # rays sharing a horizontal direction share the trunks' line test (heading frame only)
        self._groups = _geometry_kernel.ray_groups(
            self.local if cfg.frame == "heading" else None, len(self.local)
        )
        # and a fan under 180 degrees bounds them all: trunks outside it are never gathered
        self._fan = _geometry_kernel.ray_fan(self.local if cfg.frame == "heading" else None)
        self._walls_code = (
            (_geometry_kernel.WALLS_NONE, np.zeros(4))
            if self.walls is None
            else self.walls.kernel_code()
        )

    def components(self) -> list[tuple[str, int]]:
        per_ray = len(self.config.tags) + 2
        return [
            (f"el{e:+g}.az{a:+g}", per_ray)
            for e in self.config.elevations_deg
            for a in self.config.azimuths_deg
        ]

    def directions(self, frame: Frame) -> np.ndarray:
        """(N, R, 3) world ray directions."""
        q = frame.body.attitude
        if self.config.frame == "body":
            return np.einsum("nij,rj->nri", quat_to_matrix(q), self.local)
        yaw = yaw_of(q)
        c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
        lx, ly, lz = self.local[:, 0], self.local[:, 1], self.local[:, 2]
        return np.stack(
            [c * lx - s * ly, s * lx + c * ly, np.broadcast_to(lz, c.shape[:1] + lz.shape)], 2
        )

    def read(self, frame: Frame) -> np.ndarray:
        cfg = self.config
        others = frame.others if TAG_AGENT in self.codes else None  # None: one agent
        if _jit.backend() == "numba" and others is None:
            obs = frame.obstacles
            return _rays_kernel.read_rays(
                frame.body.position,
                frame.body.attitude,
                self.local,
                cfg.frame == "body",
                self.codes,
                cfg.max_length,
                self.ground,
                (self._grown(obs.cylinders, 2, 3), obs.cylinder_mask, self._grown(obs.boxes, 3, 6),
                 obs.box_mask, self._grown(obs.spheres, 3, 4), obs.sphere_mask),
                frame.target,
                self.target_radius,
                self.ceiling,
                self._walls_code,
                self._groups,
                self._fan,
            )  # fmt: skip
        obs = frame.obstacles
        if cfg.cast_radius > 0:
            obs = dataclasses.replace(
                obs,
                cylinders=self._grown(obs.cylinders, 2, 3),
                boxes=self._grown(obs.boxes, 3, 6),
                spheres=self._grown(obs.spheres, 3, 4),
            )
        directions = self.directions(frame)
        dist, tag = cast_rays(
            frame.body.position,
            directions,
            cfg.max_length,
            self.ground,
            obs,
            frame.target,
            self.target_radius,
            ceiling=self.ceiling,
            walls=self.walls,
        )
        if others is not None:
            dist, tag = self._with_agents(frame.body.position, others, directions, dist, tag)
        t = len(self.codes)
        out = np.empty((*tag.shape, t + 2), dtype=np.float32)
        for i, code in enumerate(self.codes):
            out[..., i] = tag == code
        seen = out[..., :t].any(axis=2)
        out[..., t] = ~seen
        out[..., t + 1] = np.where(seen, dist / cfg.max_length, 1.0)
        return out.reshape(tag.shape[0], -1)

    def _with_agents(
        self,
        origin: np.ndarray,
        others: Mapping[str, BodyState],
        directions: np.ndarray,
        dist: np.ndarray,
        tag: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(dist, tag)`` with the agents ``others`` as spheres of ``agent_radius +
        cast_radius``: tag ``agent`` where one is hit strictly nearer than the scene (and within
        ``max_length``). A body at the ray ``origin`` is the agent itself, and left out."""
        centers = np.stack([b.position for b in others.values()], axis=1)  # (N, S, 3)
        own = np.all(centers == origin[:, None], axis=2)
        radius = self.config.agent_radius + self.config.cast_radius
        t = sphere_distances(origin, directions, centers, radius, skip=own)
        hit = (t < dist) & (t <= self.config.max_length)
        return np.where(hit, t, dist), np.where(hit, TAG_AGENT, tag).astype(tag.dtype)

    def _grown(self, solids: np.ndarray, first: int, stop: int) -> np.ndarray:
        """``solids`` with the size columns ``first:stop`` (a radius, or a box's half extents)
        grown by the cast radius; the array itself when the rays are thin. A trunk's height
        stays: the ground, which it stands on, is raised by the radius already."""
        r = self.config.cast_radius
        if r == 0 or solids.shape[1] == 0:
            return solids
        grown = solids.copy()
        grown[..., first:stop] += r
        return grown

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Every element is in [0, 1]: one-hot tags, the miss flag and the distance fraction."""
        return np.zeros(self.width, np.float32), np.ones(self.width, np.float32)

    def null_value(self) -> np.ndarray:
        per_ray = np.zeros(len(self.config.tags) + 2, dtype=np.float32)
        per_ray[-2:] = 1.0
        return np.tile(per_ray, len(self.local))
