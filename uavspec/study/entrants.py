"""League entrants: a policy written as text, resolved to play one side of a two-sided game.

An entrant is written as ``uavspec evaluate --play`` writes a source: ``script:NAME[,key=value]``
(a registered script), a checkpoint ``path``, or ``path#role`` (one role of a game checkpoint).
A *side* is one of the game's two teams with its agents. An entrant plays a side as follows:

- a script drives every agent of the side; a script with an ``other`` field (``pursue``,
  ``evade``) that the text does not set aims at the first agent of the opposing side;
- ``path#role``: that role's policy drives every agent of the side;
- a game checkpoint's ``path``: the members of its game that played the side's agents (its
  learned roles, or the fixed policies its config names), so a checkpoint of the same game
  plays each side with the policy trained for it; when no member played them and it holds one
  learned role, that role drives every agent of the side;
- a one-agent checkpoint's ``path`` drives every agent of the side.

A relative checkpoint path starts at the working folder. Every problem is a
:class:`~uavspec.errors.UavspecError` whose one line names the entrant.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from uavspec.errors import SpecError, UavspecError
from uavspec.spec.models import Spec


@dataclass(frozen=True)
class Side:
    """One team of a two-sided game and its agents, in the spec's order."""

    team: str
    agents: tuple[str, ...]


def game_sides(spec: Spec) -> tuple[Side, Side]:
    """The two sides of ``spec``'s game, in the order its agents are listed; UavspecError for a
    spec without exactly two teams."""
    teams: dict[str, list[str]] = {}
    for agent in spec.scenario.agents:
        teams.setdefault(agent.team or agent.name, []).append(agent.name)
    if len(teams) != 2:
        raise UavspecError(
            f"a league needs a game of two sides (teams), but spec {spec.name!r} has "
            f"{len(teams)}: {', '.join(teams) or 'none'}"
        )
    first, second = (Side(team, tuple(agents)) for team, agents in teams.items())
    return first, second


def entrant_error(text: str, error: Exception) -> UavspecError:
    """One line naming the entrant and what is wrong with it."""
    if isinstance(error, SpecError):
        detail = "; ".join(f"{p.key}: {p.message}" if p.key else p.message for p in error.problems)
    else:
        detail = str(error).replace("\n", "; ")
    return UavspecError(f"entrant {text!r}: {detail}")


def entrant_source(text: str, opponent: Side) -> dict[str, Any]:
    """The policy source mapping of entrant ``text``, a script's ``other`` defaulted to the
    opponent's first agent."""
    from uavspec.policies.registry import script_class
    from uavspec.policies.sources import source_from_text

    source = source_from_text(text)
    if source["kind"] == "scripted" and "other" not in source:
        try:
            fields = script_class(str(source["script"])).Config.model_fields
        except UavspecError:
            return source  # policy_source names the unknown script, with a did-you-mean
        if "other" in fields:
            source["other"] = opponent.agents[0]
    return source


def side_members(text: str, side: Side, opponent: Side, env: Any, seed: int) -> list[Any]:
    """The :class:`~uavspec.algos.independent.members.Fixed` members with which entrant
    ``text`` plays ``side`` of the games of ``env`` (see the module docstring)."""
    try:
        return _side_members(text, side, opponent, env, seed)
    except UavspecError as error:
        raise entrant_error(text, error) from None


def _side_members(text: str, side: Side, opponent: Side, env: Any, seed: int) -> list[Any]:
    from uavspec.algos.common.checkpoint import load_checkpoint
    from uavspec.algos.independent.checkpoint import fixed_source_policy, game_members
    from uavspec.algos.independent.members import Fixed

    source = entrant_source(text, opponent)
    name = f"{side.team}:{text}"
    if source["kind"] == "checkpoint" and source["role"] is None:
        path = Path(source["path"])
        payload = load_checkpoint(path)
        if "roles" in payload:
            mine = [
                m
                for m in game_members(path, env, seed=seed)
                if m.agents and set(m.agents) <= set(side.agents)
            ]
            if {a for m in mine for a in m.agents} == set(side.agents):
                return [Fixed(f"{name}:{m.name}", m.agents, _checked(m, env, path)) for m in mine]
            if len(payload["roles"]) != 1:
                raise UavspecError(
                    f"no member of the checkpoint's game played agents {list(side.agents)} of "
                    f"side {side.team!r}: name a role, PATH#ROLE (roles: "
                    f"{', '.join(payload['roles'])})"
                )
    return [Fixed(name, side.agents, fixed_source_policy(source, side.agents, env, seed))]


def _checked(member: Any, env: Any, path: Path) -> dict[str, Any]:
    """A game member's policies, each learned one checked against its agent's sizes."""
    from uavspec.algos.common.policy import Policy
    from uavspec.policies.facts import game_facts
    from uavspec.policies.sources import CheckpointPolicy

    facts = game_facts(env.game)
    return {
        a: CheckpointPolicy(p, facts[a], path) if isinstance(p, Policy) else p
        for a, p in member.policies.items()
    }


__all__ = ["Side", "entrant_error", "entrant_source", "game_sides", "side_members"]
