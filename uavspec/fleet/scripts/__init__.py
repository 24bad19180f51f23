"""Scripted (rule-based) sides of the fleet game, one file each, registered by name.

``idle`` and ``random`` are sanity baselines; ``air_to_air_cooperative`` and
``joint_air_defence`` are Song et al.'s two rule algorithms (Table 2), both points of the
parameterised ``rule_family`` (:class:`~uavspec.fleet.scripts.rule_family.RuleParams`), whose
:func:`~uavspec.fleet.scripts.rule_family.panel` draws the evaluation panel.
"""

from uavspec.fleet.scripts.base import FleetScript, ScriptFactory, command_masks, valid_commands
from uavspec.fleet.scripts.registry import SCRIPTS, make_script
from uavspec.registry_loader import import_plugins

import_plugins(__name__, __path__)

__all__ = [
    "SCRIPTS",
    "FleetScript",
    "ScriptFactory",
    "command_masks",
    "make_script",
    "valid_commands",
]
