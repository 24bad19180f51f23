"""Fixed policy sources a spec can name for an agent: a script, or a frozen checkpoint.

>>> source = policy_source({"kind": "scripted", "script": "pursue", "other": "evader"})
>>> policy = make_policy(source, agent="pursuer", facts=game_facts(game), base_dir=Path("."),
...                      seed=0)
>>> actions = policy.act(obs["pursuer"], view=game.view("pursuer"))      # (N, A) in [-1, 1]

``PolicySource`` is a union discriminated by ``kind``: ``scripted`` (itself discriminated by
``script``, one member per registered script, so an error names the script and its key) or
``checkpoint`` (:class:`CheckpointSource`). :func:`policy_source` validates a mapping and raises
:class:`~uavspec.errors.SpecError` naming the key.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, Union

import numpy as np
from pydantic import Field, ValidationError

from uavspec.errors import (
    CompatibilityError,
    SpecError,
    UavspecError,
    UnknownKindError,
    did_you_mean,
)
from uavspec.policies.base import GameView, Policy
from uavspec.policies.facts import AgentFacts
from uavspec.policies.registry import SCRIPTS, script_class
from uavspec.policies.scripts import ScriptConfig
from uavspec.spec.base import StrictModel

if TYPE_CHECKING:
    from uavspec.algos.common.policy import Policy as TrainedPolicy


class CheckpointSource(StrictModel):
    """A frozen checkpoint (``checkpoint.pt`` of ``uavspec run`` or ``train``): a one-agent
    policy, or one ``role`` of a game's."""

    kind: Literal["checkpoint"] = "checkpoint"
    path: str = Field(
        min_length=1,
        description="The checkpoint file; a relative path starts at the spec's folder.",
    )
    role: str | None = Field(
        None,
        description="The role to read from a game's checkpoint (one of several roles); "
        "null: a one-agent checkpoint, or a game checkpoint of one learned role.",
    )


def _scripted_union() -> Any:
    configs = [cls.Config for _, cls in SCRIPTS.items()]
    if len(configs) == 1:
        return configs[0]
    return Annotated[Union[tuple(configs)], Field(discriminator="script")]  # noqa: UP007


if TYPE_CHECKING:
    ScriptedSource = ScriptConfig
    PolicySource = ScriptConfig | CheckpointSource
else:
    ScriptedSource = _scripted_union()
    PolicySource = Annotated[Union[ScriptedSource, CheckpointSource], Field(discriminator="kind")]  # noqa: UP007


def policy_source(
    data: Any, *, key: tuple[str | int, ...] = ("policy",), file: str = "<policy>"
) -> PolicySource:
    """``data`` validated as a :data:`PolicySource`: first its ``kind``, then (``scripted``)
    its ``script``, then the fields of that script's config or of :class:`CheckpointSource`.
    Every problem goes in one :class:`~uavspec.errors.SpecError`, each naming its key under
    ``key`` (dotted) with a did-you-mean hint for a misspelt kind, script or field."""
    from uavspec.spec._problems import problems_from
    from uavspec.spec._yaml import SourceMap

    def fail(path: tuple[str | int, ...], message: str) -> SpecError:
        return SpecError([replace(SourceMap().problem((*key, *path), message), file=file)])

    if not isinstance(data, Mapping):
        raise fail((), f"must be a mapping with a kind (scripted, checkpoint), but got {data!r}")
    kind = data.get("kind")
    model: type[StrictModel]
    if kind == "checkpoint":
        model = CheckpointSource
    elif kind == "scripted":
        if "script" not in data:
            raise fail(("script",), f"missing required key 'script' (known: {', '.join(_names())})")
        try:
            model = script_class(str(data["script"])).Config
        except UnknownKindError as error:
            raise fail(("script",), str(error)) from None
    else:
        hint = did_you_mean(str(kind), _KINDS) if kind is not None else ""
        raise fail(("kind",), f"must be one of {', '.join(_KINDS)}, but got kind={kind!r}{hint}")
    try:
        return model.model_validate(dict(data))
    except ValidationError as error:
        problems = problems_from(error, model, dict(data), SourceMap(), prefix=key)
        raise SpecError([replace(p, file=file) for p in problems]) from None


_KINDS = ("scripted", "checkpoint")


def source_from_text(text: str) -> dict[str, Any]:
    """A policy source written on a command line, as a mapping for :func:`policy_source`:
    ``script:NAME[,key=value...]`` (values parsed as YAML) or a checkpoint ``path`` (``path#role``
    for one role of a game checkpoint). UavspecError for a ``key=value`` pair without ``=``."""
    import yaml

    if text.startswith("script:"):
        name, *pairs = text[len("script:") :].split(",")
        mapping: dict[str, Any] = {"kind": "scripted", "script": name}
        for pair in pairs:
            key, eq, value = pair.partition("=")
            if not eq:
                raise UavspecError(f"{pair!r} is not key=value")
            mapping[key] = yaml.safe_load(value)
        return mapping
    path, _, role = text.partition("#")
    return {"kind": "checkpoint", "path": path, "role": role or None}


def _names() -> list[str]:
    import uavspec.policies.scripts  # noqa: F401 - registers every script file

    return SCRIPTS.names()


class CheckpointPolicy:
    """A one-agent checkpoint driving an agent of a game; satisfies
    :class:`~uavspec.policies.base.Policy` (the view is not read)."""

    def __init__(self, trained: TrainedPolicy, agent: AgentFacts, path: Path) -> None:
        want_d, got_d = agent.spaces.observation_size, trained.observation_size
        if got_d != want_d:
            raise CompatibilityError(
                f"checkpoint {str(path)!r} takes observations of size {got_d}, but agent"
                f" {agent.name!r} observes {want_d}"
            )
        want_a, got_a = agent.spaces.action_size, trained.action_size
        if got_a != want_a:
            raise CompatibilityError(
                f"checkpoint {str(path)!r} gives actions of size {got_a}, but agent"
                f" {agent.name!r} takes {want_a} ({', '.join(agent.spaces.action_names)})"
            )
        if not (np.all(trained.action_low == -1.0) and np.all(trained.action_high == 1.0)):
            raise CompatibilityError(
                f"checkpoint {str(path)!r} gives actions in [{trained.action_low.tolist()},"
                f" {trained.action_high.tolist()}], but agent {agent.name!r} takes [-1, 1]"
            )
        self.trained = trained
        self.agent = agent
        self.path = path

    def act(
        self, obs: np.ndarray, *, deterministic: bool = True, view: GameView | None = None
    ) -> np.ndarray:
        """The checkpoint's actions (N, A) float32 in [-1, 1] for ``obs`` (N, D)."""
        return self.trained.act(obs, deterministic)


def make_policy(
    source: PolicySource,
    *,
    agent: str,
    facts: Mapping[str, AgentFacts],
    base_dir: Path,
    seed: int,
) -> Policy:
    """The policy ``source`` describes for ``agent`` of the game ``facts`` describes
    (:func:`~uavspec.policies.facts.game_facts`). ``base_dir``: where a relative checkpoint
    path starts; ``seed``: the checkpoint's stochastic actions (scripts draw nothing).

    Raises :class:`~uavspec.errors.UavspecError` for an unknown agent, a script that cannot
    drive the agent, or a ``role`` the checkpoint lacks; :class:`~uavspec.errors.CompatibilityError` for a
    checkpoint whose sizes or bounds differ from the agent's.
    """
    if agent not in facts:
        raise UavspecError(f"no agent named {agent!r}; agents: {', '.join(facts)}")
    if isinstance(source, CheckpointSource):
        from uavspec.algos.independent.checkpoint import load_role

        path = Path(source.path)
        path = path if path.is_absolute() else Path(base_dir) / path
        return CheckpointPolicy(load_role(path, source.role, seed=seed), facts[agent], path)
    script = str(getattr(source, "script"))  # noqa: B009
    return script_class(script)(source, facts[agent], facts)


__all__ = [
    "CheckpointPolicy",
    "CheckpointSource",
    "PolicySource",
    "ScriptedSource",
    "make_policy",
    "policy_source",
    "source_from_text",
]
