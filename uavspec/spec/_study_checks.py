"""Cross-field checks of the study sections (``curriculum``, ``evaluation``), at load time.

Each stage's overrides are applied to the spec data with their own marks and the result is
validated like a spec, so a bad stage value is reported at the stage's line. Search spaces
name hyperparameters of their algorithm's config (did-you-mean), budgets and searches name
algorithm labels, and every stage and the evaluation scenario keep the observation and
action sizes of the first stage (policies carry over between them).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import ValidationError

from uavspec.algos import ALGORITHM_CONFIGS
from uavspec.algos.registry import (
    hyperparameter_names,
    unknown_hyperparameter,
    with_hyperparameter,
)
from uavspec.errors import Problem, SpecError, did_you_mean
from uavspec.spec._overrides import apply_overrides_with_sources
from uavspec.spec._problems import problems_from, show
from uavspec.spec._yaml import KeyPath, SourceMap
from uavspec.spec.models import Spec
from uavspec.spec.study import Stage

STAGE_ROOTS = ("scenario", "sensors", "actions", "rewards", "termination")
"""Top-level sections a stage (or the evaluation) may override."""

METRIC_PREFIXES = ("eval/", "charts/", "reward_terms/", "losses/")
_STUDY_KEYS = ("curriculum", "evaluation")


def _marks(sources: SourceMap, path: KeyPath) -> dict[KeyPath, Any]:
    marks = sources.subtree(path)
    marks.pop((), None)
    return marks


def resolve_overrides(
    data: dict[str, Any],
    sources: SourceMap,
    overrides: dict[str, Any],
    marks_at: KeyPath,
    marks_from: SourceMap,
) -> tuple[Spec, dict[str, Any], SourceMap]:
    """``data`` (study sections dropped) with ``overrides`` applied and validated as a spec.

    The overrides' marks come from ``marks_from`` at ``marks_at``; raises :class:`SpecError`
    located there (or at the base value a problem is about).
    """
    from uavspec.spec.loader import validate_data

    base = {k: v for k, v in data.items() if k not in _STUDY_KEYS}
    marks = _marks(marks_from, marks_at)
    new, new_sources = apply_overrides_with_sources(
        base, sources, overrides, override_sources=marks
    )
    return validate_data(new, new_sources), new, new_sources


def _roots(overrides: dict[str, Any], path: KeyPath, sources: SourceMap) -> list[Problem]:
    problems = []
    for key in overrides:
        root = key.split(".", 1)[0]
        if root not in STAGE_ROOTS:
            message = (
                f"overrides may change {', '.join(STAGE_ROOTS)}, but got {key!r}"
                f"{did_you_mean(root, STAGE_ROOTS)}"
            )
            problems.append(sources.problem((*path, key), message))
    return problems


def _labels(
    names: list[str], labels: list[str], path: KeyPath, sources: SourceMap
) -> list[Problem]:
    problems = []
    for name in names:
        if name not in labels:
            message = (
                f"no algorithm labelled {name!r}{did_you_mean(name, labels)}"
                f" (algorithms: {', '.join(labels) or 'none'})"
            )
            problems.append(sources.problem((*path, name), message))
    return problems


def _unknown_label(spec: Spec) -> bool:
    """Whether an algorithm without a name has an unknown kind (reported at the kind): its
    label is then the misspelt kind, and the stages' labels are not checked against it."""
    known = ALGORITHM_CONFIGS.names()
    return bool(known) and any(a.name is None and a.kind not in known for a in spec.algorithms)


def _entry(data: dict[str, Any], index: int, config: Any) -> dict[str, Any]:
    entries = data.get("algorithms") or []
    entry = dict(entries[index]) if index < len(entries) else {}
    entry.pop("enabled", None)  # the study's switch, not a hyperparameter
    for key in ("kind", "name"):
        if key not in config.model_fields:
            entry.pop(key, None)
    return entry


def _validates(config: Any, entry: dict[str, Any]) -> bool:
    try:
        config.model_validate(entry)
    except ValidationError:
        return False
    return True


def _candidates(param: Any) -> list[tuple[str, Any]]:
    kind = param.kind
    if kind in ("uniform", "log_uniform", "int"):
        return [("low", param.low), ("high", param.high)]
    if kind == "categorical":
        return [(f"choices.{i}", v) for i, v in enumerate(param.choices)]
    if kind == "per_trial":
        return [(f"values.{i}", v) for i, v in enumerate(param.values)]
    return [("value", param.value)]


def _search(
    spec: Spec, data: dict[str, Any], stage: Stage, path: KeyPath, sources: SourceMap
) -> list[Problem]:
    """Search names are hyperparameters of the algorithm, and its bounds are valid values."""
    problems: list[Problem] = []
    labels = [a.label for a in spec.algorithms]
    for label, space in stage.search.items():
        if label not in labels or len(ALGORITHM_CONFIGS) == 0:
            continue
        index = labels.index(label)
        algorithm = spec.algorithms[index]
        if algorithm.kind not in ALGORITHM_CONFIGS:
            continue
        config = ALGORITHM_CONFIGS.get(algorithm.kind)
        names = hyperparameter_names(config)
        entry = _entry(data, index, config)
        valid_entry = _validates(config, entry)  # if not, that is reported at the entry
        for name, param in space.items():
            here = (*path, "search", label, name)
            if name.partition(".")[0] not in names:
                problems.append(sources.problem(here, unknown_hyperparameter(name, algorithm.kind)))
                continue
            if param.kind == "per_trial" and len(param.values) != stage.trials:
                message = (
                    f"per_trial needs one value per trial: {len(param.values)} values for "
                    f"trials={stage.trials}"
                )
                problems.append(sources.problem((*here, "values"), message))
            for key, value in _candidates(param) if valid_entry else []:
                try:
                    config.model_validate(with_hyperparameter(entry, name, value))
                except ValidationError as error:
                    found = problems_from(error, config, {name: value}, SourceMap())
                    why = "; ".join(f"{p.key}: {p.message}" for p in found)
                    message = f"{name}={show(value)} is not valid for {label!r}: {why}"
                    problems.append(
                        sources.problem((*here, *key.split(".")), message, at_value=True)
                    )
    return problems


def _budgets(spec: Spec, stage: Stage, path: KeyPath, sources: SourceMap) -> list[Problem]:
    problems: list[Problem] = []
    for algorithm in spec.algorithms:
        budget = stage.budget_for(algorithm.label)
        if budget.num_episodes is None or algorithm.kind not in ALGORITHM_CONFIGS:
            continue
        if "num_episodes" not in ALGORITHM_CONFIGS.get(algorithm.kind).model_fields:
            where = (
                (*path, "budgets", algorithm.label, "num_episodes")
                if algorithm.label in stage.budgets
                else (*path, "budget", "num_episodes")
            )
            message = (
                f"{algorithm.kind} has no episode budget (algorithm {algorithm.label!r}); "
                "give total_timesteps, or a per-algorithm entry under budgets"
            )
            problems.append(sources.problem(where, message))
    return problems


def _metric(metric: str, stage: Stage, here: KeyPath, sources: SourceMap) -> list[Problem]:
    if not metric.startswith(METRIC_PREFIXES):
        message = f"metric must start with one of {', '.join(METRIC_PREFIXES)}, got {metric!r}"
        if metric.startswith("outcomes/"):
            message += (
                f"; outcomes are eval/{metric} (evaluation episodes) or charts/{metric} "
                "(training episodes)"
            )
        return [sources.problem(here, message, at_value=True)]
    if metric.startswith("eval/") and stage.eval_episodes == 0:
        message = f"{metric} needs eval_episodes > 0 (or select a charts/* training metric)"
        return [sources.problem(here, message, at_value=True)]
    return []


def _select(stage: Stage, path: KeyPath, sources: SourceMap) -> list[Problem]:
    rule = stage.select
    problems = _metric(rule.metric, stage, (*path, "select", "metric"), sources)
    for j, breaker in enumerate(rule.tie_breakers):
        here = (*path, "select", "tie_breakers", j, "metric")
        problems += _metric(breaker.metric, stage, here, sources)
    slots = rule.slot if isinstance(rule.slot, dict) else {"": rule.slot}
    for label, slot in slots.items():
        if slot is not None and slot >= stage.trials:
            here = (*path, "select", "slot", *((label,) if label else ()))
            message = (
                f"select.slot must be < trials, but got select.slot={slot}, "
                f"trials={stage.trials} (slots count from 0)"
            )
            problems.append(sources.problem(here, message, at_value=True))
    return problems


def _schedule(
    data: dict[str, Any], stage: Stage, path: KeyPath, sources: SourceMap
) -> list[Problem]:
    """Segments end in increasing order, and each path takes the segment's bounds."""
    problems: list[Problem] = []
    last: dict[str, int] = {}
    for j, segment in enumerate(stage.parameter_schedule):
        here = (*path, "parameter_schedule", j)
        final = j == len(stage.parameter_schedule) - 1
        key = "until_episode" if segment.until_episode is not None else "until_step"
        until = segment.until_episode or segment.until_step
        if until is None and not final:
            problems.append(sources.problem(here, "only the last segment may omit until_*"))
        elif until is not None:
            if until <= last.get(key, 0):
                message = f"{key} must increase along the schedule, but got {until}"
                problems.append(sources.problem((*here, key), message, at_value=True))
            last[key] = until
        for bound in ("low", "high"):
            overrides = {segment.path: getattr(segment, bound)}
            try:
                resolve_overrides(data, sources, overrides, (), SourceMap())
            except SpecError as error:
                why = "; ".join(f"{p.key}: {p.message}" for p in error.problems)
                message = f"{segment.path}={getattr(segment, bound):g} is not valid: {why}"
                problems.append(sources.problem((*here, "path"), message, at_value=True))
                break
    return problems


def _sizes(spec: Spec) -> tuple[int, int]:
    """Observation and action sizes of ``spec``'s agent, from its compiled sensors, reward and
    dynamics (no simulator is built)."""
    from uavspec.envs.spaces import agent_spaces

    spaces = agent_spaces(spec)
    return spaces.observation_size, spaces.action_size


def _compatible(
    reference: tuple[str, tuple[int, int]], spec: Spec, what: str, where: Problem
) -> list[Problem]:
    try:
        sizes = _sizes(spec)
    except SpecError as error:
        return list(error.problems)
    name, (obs, act) = reference
    if sizes == (obs, act):
        return []
    message = (
        f"{what} has {sizes[0]} observations and {sizes[1]} actions, stage {name!r} "
        f"{obs} and {act}: policies carry over only between equal spaces (lock action "
        "channels instead of removing them; keep the sensors)"
    )
    return [Problem(where.file, where.line, where.column, where.key, message)]


def _spec_file(
    spec_name: str, key: KeyPath, sources: SourceMap
) -> tuple[dict[str, Any], SourceMap] | list[Problem]:
    """The data and marks of the spec file named at ``key`` (relative to the file naming it)."""
    from uavspec.spec.loader import load_spec_with_source

    where = sources.problem(key, "", at_value=True)
    path = Path(where.file).parent / spec_name
    if not path.is_file():
        message = f"evaluation spec {spec_name!r} not found (looked for {path})"
        return [sources.problem(key, message, at_value=True)]
    try:
        _, info = load_spec_with_source(path, overrides=None)
    except SpecError as error:
        return list(error.problems)
    return info.data, info.sources


def _evaluation_base(
    spec: Spec, data: dict[str, Any], sources: SourceMap
) -> tuple[dict[str, Any], SourceMap] | list[Problem]:
    """The data the evaluation's overrides apply to: its spec file's, or ``data``."""
    assert spec.evaluation is not None
    if spec.evaluation.spec is None:
        return data, sources
    return _spec_file(spec.evaluation.spec, ("evaluation", "spec"), sources)


def _resolve(
    base: tuple[dict[str, Any], SourceMap],
    overrides: dict[str, Any],
    path: KeyPath,
    sources: SourceMap,
) -> tuple[list[Problem], tuple[Spec, dict[str, Any], SourceMap] | None]:
    problems = _roots(overrides, path, sources)
    if problems:
        return problems, None
    try:
        return [], resolve_overrides(base[0], base[1], overrides, path, sources)
    except SpecError as error:
        return list(error.problems), None


def _scenarios(
    spec: Spec, sources: SourceMap, base: tuple[dict[str, Any], SourceMap]
) -> tuple[list[Problem], list[tuple[str, Spec, Problem]]]:
    """Every named evaluation scenario: ``base`` (the evaluation scenario), or its own spec
    file with the evaluation's overrides, with its overrides applied."""
    assert spec.evaluation is not None
    problems: list[Problem] = []
    resolved: list[tuple[str, Spec, Problem]] = []
    for index, cell in enumerate(spec.evaluation.scenarios):
        path: KeyPath = ("evaluation", "scenarios", index)
        own = base
        if cell.spec is not None:
            found = _spec_file(cell.spec, (*path, "spec"), sources)
            if isinstance(found, list):
                problems += found
                continue
            shared = ("evaluation", "overrides")
            errors, done = _resolve(found, spec.evaluation.overrides, shared, sources)
            if done is None:
                problems += errors
                continue
            own = (done[1], done[2])
        errors, done = _resolve(own, cell.overrides, (*path, "overrides"), sources)
        if done is None:
            problems += errors
            continue
        where = sources.problem((*path, "name"), "")
        resolved.append((f"evaluation scenario {cell.name!r}", done[0], where))
    return problems, resolved


def _evaluation(
    spec: Spec, data: dict[str, Any], sources: SourceMap, last: tuple[dict[str, Any], SourceMap]
) -> tuple[list[Problem], Spec | None, list[tuple[str, Spec, Problem]]]:
    if spec.evaluation is None:
        return [], None, []
    base = _evaluation_base(spec, data, sources) if spec.evaluation.spec is not None else last
    if isinstance(base, list):
        return base, None, []
    problems = _roots(spec.evaluation.overrides, ("evaluation", "overrides"), sources)
    if problems:
        return problems, None, []
    try:
        evaluated, new, new_sources = resolve_overrides(
            base[0], base[1], spec.evaluation.overrides, ("evaluation", "overrides"), sources
        )
    except SpecError as error:
        return list(error.problems), None, []
    found, scenarios = _scenarios(spec, sources, (new, new_sources))
    return found, evaluated, scenarios


def _stage(
    spec: Spec, data: dict[str, Any], sources: SourceMap, index: int, stage: Stage
) -> tuple[list[Problem], tuple[Spec, dict[str, Any], SourceMap] | None]:
    path: KeyPath = ("curriculum", "stages", index)
    labels = [a.label for a in spec.algorithms]
    problems = _roots(stage.overrides, (*path, "overrides"), sources)
    overrides = {k: v for k, v in stage.overrides.items() if k.split(".")[0] in STAGE_ROOTS}
    if not _unknown_label(spec):  # else a missing label may be the unknown kind's own
        problems += _labels(list(stage.budgets), labels, (*path, "budgets"), sources)
        problems += _labels(list(stage.search), labels, (*path, "search"), sources)
        if isinstance(stage.select.slot, dict):
            slots = list(stage.select.slot)
            problems += _labels(slots, labels, (*path, "select", "slot"), sources)
    problems += _search(spec, data, stage, path, sources)
    problems += _budgets(spec, stage, path, sources)
    problems += _select(stage, path, sources)
    problems += _schedule(data, stage, path, sources)
    try:
        resolved = resolve_overrides(data, sources, overrides, (*path, "overrides"), sources)
    except SpecError as error:
        return [*problems, *error.problems], None
    return problems, resolved


def _names(spec: Spec, sources: SourceMap) -> list[Problem]:
    assert spec.curriculum is not None
    problems, seen = [], set()
    for i, stage in enumerate(spec.curriculum.stages):
        if stage.name in seen:
            message = f"duplicate stage name {stage.name!r}; give each stage a unique name"
            problems.append(sources.problem(("curriculum", "stages", i, "name"), message))
        seen.add(stage.name)
    return problems


def study_checks(spec: Spec, data: dict[str, Any], sources: SourceMap) -> list[Problem]:
    """Every check of ``curriculum`` and ``evaluation`` (nothing when neither is given)."""
    if spec.curriculum is None and spec.evaluation is None:
        return []
    problems: list[Problem] = []
    base = {k: v for k, v in data.items() if k not in _STUDY_KEYS}
    last: tuple[Spec, dict[str, Any], SourceMap] = (spec, base, sources)
    specs: list[tuple[str, Spec, Problem]] = []
    if spec.curriculum is not None:
        problems += _names(spec, sources)
        for i, stage in enumerate(spec.curriculum.stages):
            found, resolved = _stage(spec, data, sources, i, stage)
            problems += found
            if resolved is not None:
                last = resolved
                where = sources.problem(("curriculum", "stages", i, "name"), "")
                specs.append((stage.name, resolved[0], where))
    else:
        specs.append(("main", spec, sources.problem((), "")))
    found, evaluated, scenarios = _evaluation(spec, data, sources, (last[1], last[2]))
    problems += found
    if evaluated is not None:
        key = "spec" if spec.evaluation and spec.evaluation.spec else "overrides"
        specs.append(("evaluation", evaluated, sources.problem(("evaluation", key), "")))
    specs += scenarios
    if problems or not specs:
        return list(dict.fromkeys(problems))
    try:
        reference = (specs[0][0], _sizes(specs[0][1]))
    except SpecError as error:
        return list(error.problems)
    for name, stage_spec, where in specs[1:]:
        if name == "evaluation":
            what = "the evaluation scenario"
        elif name.startswith("evaluation scenario"):
            what = name
        else:
            what = f"stage {name!r}"
        problems += _compatible(reference, stage_spec, what, where)
    return list(dict.fromkeys(problems))
