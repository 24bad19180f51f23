"""Scripted opponents by name: a registered script, or a variant of the study's panel.

A panel variant's name is ``rule_NNN`` (:func:`~uavspec.fleet.scripts.rule_family.panel`, drawn
from ``evaluation.panel_seed``); every other name is looked up in
:data:`~uavspec.fleet.scripts.SCRIPTS`. Scripts are seeded from the study's seed.
"""

from __future__ import annotations

from functools import cache

from uavspec.fleet.scripts import FleetScript, make_script
from uavspec.fleet.scripts.rule_family import RuleParams, RuleScript, panel
from uavspec.selfplay.spec import FleetStudy


@cache
def panel_variants(n: int, seed: int) -> dict[str, RuleParams]:
    """The panel's variants by name."""
    return dict(panel(n, seed=seed))


def script_named(name: str, study: FleetStudy) -> FleetScript:
    """A new script for ``name`` (a panel variant or a registered script)."""
    variants = panel_variants(study.evaluation.panel, study.evaluation.panel_seed)
    if name in variants:
        return RuleScript(variants[name], seed=study.seed)
    return make_script(name, seed=study.seed)
