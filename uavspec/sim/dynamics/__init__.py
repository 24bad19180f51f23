"""Flight dynamics models, one file each, registered by ``kind`` (files are found on import)."""

from uavspec.registry_loader import import_plugins
from uavspec.sim.dynamics.base import Dynamics
from uavspec.sim.dynamics.registry import DYNAMICS

import_plugins(__name__, __path__)

__all__ = ["DYNAMICS", "Dynamics"]
