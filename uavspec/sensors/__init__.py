"""Observation sensors, one file each, registered by ``kind`` (files are found on import)."""

from uavspec.registry_loader import import_plugins
from uavspec.sensors.base import Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS

import_plugins(__name__, __path__)

__all__ = ["SENSORS", "Sensor", "SensorConfig"]
