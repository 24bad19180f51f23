"""Checks of a fleet study that need more than its own fields: the scripts it names exist."""

from __future__ import annotations

from uavspec.errors import Problem, did_you_mean
from uavspec.fleet.scripts import SCRIPTS
from uavspec.selfplay.config import PRETRAINED
from uavspec.selfplay.scripts import panel_variants
from uavspec.selfplay.spec import FleetStudy
from uavspec.spec._yaml import KeyPath, SourceMap


def name_problems(study: FleetStudy, sources: SourceMap) -> list[Problem]:
    """Every script name that is neither registered nor a panel variant, and a ``pretrained``
    initial entry without a ``pretrain`` section, each located through ``sources``."""
    variants = panel_variants(study.evaluation.panel, study.evaluation.panel_seed)
    known = set(SCRIPTS.names())
    named: list[tuple[KeyPath, str]] = [
        (("self_play", "scripts", i), n) for i, n in enumerate(study.self_play.scripts)
    ]
    named += [(("self_play", "initial", i), n) for i, n in enumerate(study.self_play.initial)]
    named += [(("evaluation", "rules", i), n) for i, n in enumerate(study.evaluation.rules)]
    if study.pretrain is not None:
        named.append((("pretrain", "teacher"), study.pretrain.teacher))
        named += [(("pretrain", "opponents", i), n) for i, n in enumerate(study.pretrain.opponents)]
    problems = [
        sources.problem(
            path,
            f"unknown script {name!r}{did_you_mean(name, known)} (known: "
            f"{', '.join(sorted(known))}, and the panel's rule_000..rule_{len(variants) - 1:03d})",
            at_value=True,
        )
        for path, name in named
        if name not in known and name not in variants and name not in ("pretrained", "scratch")
    ]
    if PRETRAINED in study.self_play.initial and study.pretrain is None:
        index = study.self_play.initial.index(PRETRAINED)
        problems.append(
            sources.problem(
                ("self_play", "initial", index),
                "'pretrained' needs a pretrain section (the cloned policy it names)",
                at_value=True,
            )
        )
    return problems
