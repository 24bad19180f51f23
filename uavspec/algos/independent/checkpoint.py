"""Game checkpoints: every learner of a game in one file, and the policies they hold.

Layout (beside the one-agent keys of :mod:`uavspec.algos.common.checkpoint`): ``algorithm``
(``independent`` or ``maddpg``, whose checkpoints add ``critics``), ``config``, ``agents`` (member -> its agents), ``roles`` (learner -> the
one-agent checkpoint dict of its trainer), ``global_step``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from uavspec.algos.common.checkpoint import load_checkpoint
from uavspec.algos.common.policy import Policy
from uavspec.errors import CompatibilityError, UavspecError


@dataclass(frozen=True)
class RolePolicy:
    """A trained role: the agents it played and its policy."""

    agents: tuple[str, ...]
    policy: Policy


def role_payloads(payload: dict[str, Any], path: Path) -> dict[str, dict[str, Any]]:
    """Learner name -> its checkpoint dict; CompatibilityError for a one-agent checkpoint."""
    if "roles" not in payload:
        raise CompatibilityError(
            f"checkpoint {str(path)!r} is a one-agent {payload.get('algorithm')} checkpoint, "
            "not a game's (its roles are missing)"
        )
    return dict(payload["roles"])


def load_roles(path: Path, *, device: str = "cpu", seed: int = 0) -> dict[str, RolePolicy]:
    """Every learned role of a game checkpoint: name -> its agents and policy."""
    payload = load_checkpoint(Path(path))
    roles = role_payloads(payload, Path(path))
    return {
        name: RolePolicy(
            tuple(payload["agents"][name]),
            Policy.from_payload(part, Path(path), device=device, seed=seed),
        )
        for name, part in roles.items()
    }


def load_role(path: Path, role: str | None, *, device: str = "cpu", seed: int = 0) -> Policy:
    """One policy of a checkpoint: a one-agent checkpoint's (``role`` None), or ``role`` of a
    game checkpoint (its only role when None)."""
    payload = load_checkpoint(Path(path))
    if "roles" not in payload:
        if role is not None:
            raise UavspecError(
                f"checkpoint {str(path)!r} is a one-agent checkpoint: no role {role!r}"
            )
        return Policy.from_payload(payload, Path(path), device=device, seed=seed)
    roles = payload["roles"]
    if role is None:
        if len(roles) != 1:
            raise UavspecError(
                f"checkpoint {str(path)!r} holds roles {', '.join(roles)}: name one with `role`"
            )
        role = next(iter(roles))
    if role not in roles:
        raise UavspecError(
            f"checkpoint {str(path)!r} has no role {role!r} (it has: {', '.join(roles)})"
        )
    return Policy.from_payload(roles[role], Path(path), device=device, seed=seed)


def fixed_policy(source: dict[str, Any], agents: tuple[str, ...], env: Any, trainer: Any) -> Any:
    """The fixed policy a role's ``policy`` entry names, for ``agents`` of ``env``."""
    return fixed_source_policy(source, agents, env, trainer.seed)


def game_members(path: Path, env: Any, *, device: str = "cpu", seed: int = 0) -> list[Any]:
    """Every member of the game a checkpoint was trained in, frozen: its learned roles'
    policies and the fixed policies its config names, as
    :class:`~uavspec.algos.independent.members.Fixed` members (what evaluation games play)."""
    from uavspec.algos.independent.config import IndependentConfig
    from uavspec.algos.independent.members import Fixed

    payload = load_checkpoint(Path(path))
    roles = role_payloads(payload, Path(path))
    config: IndependentConfig | None = None  # read only for fixed roles (a MADDPG game has none)
    members: list[Any] = []
    for name, agents in payload["agents"].items():
        agents = tuple(agents)
        if name in roles:
            policy = Policy.from_payload(roles[name], Path(path), device=device, seed=seed)
            members.append(Fixed(name, agents, dict.fromkeys(agents, policy)))
            continue
        if config is None:
            config = IndependentConfig.model_validate(payload["config"])
        role = config.roles[name.split(".")[0]]
        assert role.policy is not None
        members.append(Fixed(name, agents, fixed_source_policy(role.policy, agents, env, seed)))
    return members


def fixed_source_policy(
    source: dict[str, Any], agents: tuple[str, ...], env: Any, seed: int
) -> dict[str, Any]:
    """Agent -> the policy a role's ``policy`` entry names for it in the games of ``env``
    (a relative checkpoint path starts at the working folder)."""
    from uavspec.policies.facts import game_facts
    from uavspec.policies.sources import make_policy, policy_source

    parsed = policy_source(source, key=("policy",))
    facts = game_facts(env.game)
    return {
        a: make_policy(parsed, agent=a, facts=facts, base_dir=Path.cwd(), seed=seed) for a in agents
    }


__all__ = [
    "RolePolicy",
    "fixed_policy",
    "fixed_source_policy",
    "game_members",
    "load_role",
    "load_roles",
    "role_payloads",
]
