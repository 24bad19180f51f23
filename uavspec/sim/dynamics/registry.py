"""The dynamics registry: ``kind`` -> :class:`~uavspec.sim.dynamics.base.Dynamics` subclass."""

from __future__ import annotations

from typing import Any

from uavspec.registry import Registry
from uavspec.sim.dynamics.base import Dynamics

DYNAMICS: Registry[type[Dynamics[Any]]] = Registry("dynamics kind")
