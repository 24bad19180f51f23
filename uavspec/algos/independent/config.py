"""Roles of a game and the learners that play them (torch-free).

A *role* names the agents it controls (``agents``, or every agent of a ``team``) and what
chooses their actions: an ``algorithm`` entry (any registered algorithm that can learn from
steps it does not drive: PPO, SAC, DDPG), or a fixed ``policy`` (a script or a checkpoint).
With ``share_parameters`` (the default) the role's agents are one learner whose batch holds
every agent's rows; without it each agent learns alone. Every learner trains at the same time
in the same games (independent learners, Tan 1993; BenchMARL's IPPO / ISAC / IDDPG).

The game sets each learner's ``num_envs`` (games x the agents it controls) and budget, so a
role's algorithm entry leaves them out.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any, ClassVar, Literal

from pydantic import Field, ValidationError, model_validator

from uavspec.algos.registry import ALGORITHM_CONFIGS
from uavspec.spec.base import StrictModel

SET_BY_GAME = ("num_envs", "total_timesteps", "eval_episodes", "num_episodes", "device")
"""Keys of a role's algorithm that the game sets."""


class RoleConfig(StrictModel):
    """Who a role controls and what acts for it."""

    agents: tuple[str, ...] | None = Field(
        None, min_length=1, description="The agents (scenario names) this role controls."
    )
    team: str | None = Field(None, description="Or: every agent of this team.")
    algorithm: dict[str, Any] | None = Field(
        None,
        description="The learner: an algorithm entry (`kind` and its hyperparameters, as in "
        "`algorithms`), of an algorithm that learns from steps it does not drive (ppo, sac, "
        "ddpg); num_envs and the budget are the game's.",
    )
    policy: dict[str, Any] | None = Field(
        None,
        description="Or a fixed policy: `{kind: scripted, script: pursue, ...}` or "
        "`{kind: checkpoint, path: ..., role: ...}` (a path relative to the spec file).",
    )
    share_parameters: bool = Field(
        True,
        description="One learner for all the role's agents (their rows in one batch); false: "
        "one learner per agent.",
    )

    @model_validator(mode="after")
    def _one_of_each(self) -> RoleConfig:
        if (self.agents is None) == (self.team is None):
            raise ValueError("a role names either `agents` or a `team`")
        if (self.algorithm is None) == (self.policy is None):
            raise ValueError("a role has either an `algorithm` (it learns) or a fixed `policy`")
        if self.algorithm is not None:
            self.learner_config()
        return self

    def learner_config(self, **game: Any) -> StrictModel:
        """The validated config of the role's algorithm, with the game's ``game`` keys set
        (``num_envs``, ``total_timesteps``, ...). ValueError for a bad entry."""
        entry = dict(self.algorithm or {})
        kind = entry.get("kind")
        if not isinstance(kind, str):
            raise ValueError("a role's algorithm needs a `kind` (ppo, sac, ddpg)")
        cls = ALGORITHM_CONFIGS.get(kind)
        if getattr(cls, "plays_games", False) or not getattr(cls, "learns_in_games", True):
            raise ValueError(
                f"{kind} cannot learn in a role: it must learn from steps it does not drive "
                "(reinforce resets every env at each iteration); use ppo, sac or ddpg"
            )
        given = [k for k in SET_BY_GAME if k in entry]
        if given:
            raise ValueError(f"{', '.join(given)}: set by the game, not by a role's algorithm")
        try:
            return cls.model_validate({**entry, **game})
        except ValidationError as error:
            raise ValueError(f"algorithm of kind {kind!r}: {_brief(error, cls)}") from None


def _brief(error: ValidationError, cls: type[StrictModel]) -> str:
    """A pydantic error as one line per problem: ``key: message`` (unknown keys with the
    allowed ones), instead of pydantic's multi-line report."""
    from uavspec.errors import did_you_mean

    allowed = list(cls.model_fields)
    parts = []
    for item in error.errors():
        key = ".".join(str(p) for p in item["loc"]) or "(entry)"
        if item["type"] == "extra_forbidden":
            hint = did_you_mean(key, allowed) or f" (allowed: {', '.join(allowed)})"
            parts.append(f"{key}: unknown key {key!r}{hint}")
        else:
            parts.append(f"{key}: {item['msg']}")
    return "; ".join(parts)


RESERVED_ROLE_NAMES = ("game", "eval", "charts", "losses", "perf")


def check_role_names(names: Iterable[str]) -> None:
    """A role's name heads its metrics (``<role>/charts/...``): no reserved word, no ``/``."""
    for name in names:
        if name in RESERVED_ROLE_NAMES or "/" in name:
            raise ValueError(f"role name {name!r} is reserved or has a '/'")


class GameAlgorithmConfig(StrictModel):
    """Fields every algorithm that plays games has (``independent``, ``maddpg``): the game's
    budget, its games at once, its evaluations, logging and torch settings."""

    plays_games: ClassVar[bool] = True

    name: str | None = Field(None, description="Unique name in the study; default: kind.")
    total_timesteps: int = Field(
        200_000, ge=1, description="Training budget in game steps, summed over the games."
    )
    total_games: int | None = Field(
        None,
        ge=1,
        description="Stop once this many games have finished (a paper's '500 episodes'); "
        "`total_timesteps` still caps the steps. null: no game budget.",
        exclude_if=lambda value: value is None,  # specs without it dump (and hash) as before
    )
    num_envs: int = Field(64, ge=1, description="Games stepped at once.")
    eval_episodes: int = Field(
        0, ge=0, description="Deterministic evaluation games at each `eval_every`; 0: none."
    )
    log_every: int = Field(
        2_048, ge=1, description="Game steps between the game's metric lines (win rates)."
    )
    device: Literal["auto", "cpu", "cuda"] = Field("cpu", description="Torch device.")
    torch_threads: int = Field(
        1, ge=1, le=256, description="torch.set_num_threads while training (determinism)."
    )

    @property
    def label(self) -> str:
        return self.name or str(getattr(self, "kind"))  # noqa: B009


@ALGORITHM_CONFIGS.register("independent")
class IndependentConfig(GameAlgorithmConfig):
    """Independent learners in the same games: one entry per role (see the module)."""

    kind: Literal["independent"] = "independent"
    roles: dict[str, RoleConfig] = Field(
        ..., min_length=1, description="Role name -> who it controls and what acts for it."
    )

    @model_validator(mode="after")
    def _names(self) -> IndependentConfig:
        check_role_names(self.roles)
        if all(r.algorithm is None for r in self.roles.values()):
            raise ValueError("at least one role must learn (have an `algorithm`)")
        return self


__all__ = [
    "SET_BY_GAME",
    "GameAlgorithmConfig",
    "IndependentConfig",
    "RoleConfig",
    "check_role_names",
]
