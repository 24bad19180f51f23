"""Scripted policies, one file each, registered by ``script`` name (files are found on import).

Every script turns a desired world-frame velocity into the action channels of a
velocity-controlled agent (:mod:`uavspec.policies.scripts._velocity`); see
:class:`~uavspec.policies.scripts.base.Script`.
"""

from uavspec.policies.registry import SCRIPTS
from uavspec.policies.scripts.base import Script, ScriptConfig
from uavspec.registry_loader import import_plugins

import_plugins(__name__, __path__)

__all__ = ["SCRIPTS", "Script", "ScriptConfig"]
