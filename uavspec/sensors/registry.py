"""The sensor registry: ``kind`` -> :class:`~uavspec.sensors.base.Sensor` subclass."""

from __future__ import annotations

from uavspec.registry import Registry
from uavspec.sensors.base import Sensor

SENSORS: Registry[type[Sensor]] = Registry("sensor kind")
