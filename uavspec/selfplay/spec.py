"""A self-play study of the fleet game as one spec: the game, the cloning stage, PPO, the
self-play section and the final test against a panel of scripts.

>>> spec = load_fleet_spec("specs/song2023/pbdb.yaml")
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pydantic import Field, ValidationError, field_validator

from uavspec.errors import SpecError
from uavspec.fleet.config import FleetGame
from uavspec.selfplay.config import SelfPlay
from uavspec.selfplay.ppo_config import FleetPPO
from uavspec.spec._problems import problems_from
from uavspec.spec.base import StrictModel
from uavspec.spec.loader import load_spec_data


class Pretrain(StrictModel):
    """Behaviour cloning before self-play: a teacher script's games, then supervised fitting."""

    teacher: str = Field("air_to_air_cooperative", description="The script imitated (plays red).")
    opponents: list[str] = Field(
        default_factory=lambda: ["air_to_air_cooperative", "joint_air_defence"],
        min_length=1,
        description="Scripts the teacher plays against while its games are recorded (games "
        "split evenly among them).",
    )
    games: int = Field(128, ge=1, le=1_000_000, description="Recorded games.")
    held_out: float = Field(0.2, ge=0, lt=1, description="Share of games kept out for accuracy.")
    epochs: int = Field(20, ge=1, le=10_000, description="Passes over the recorded steps.")
    minibatch: int = Field(512, ge=1, le=1_000_000, description="Steps per gradient step.")
    learning_rate: float = Field(1e-3, gt=0, le=1, description="Adam learning rate.")
    test_games: int = Field(
        64, ge=1, le=1_000_000, description="Games of the clone against its teacher."
    )


class FleetEvaluation(StrictModel):
    """The final test: the policy against a panel of rule algorithms (Table 2)."""

    panel: int = Field(50, ge=1, le=10_000, description="Variants of the rule family in the panel.")
    panel_seed: int = Field(2023, ge=0, description="Seed that draws the panel's variants.")
    games: int = Field(
        1000, ge=1, le=10_000_000, description="Test games against the panel (spread evenly)."
    )
    rules: list[str] = Field(
        default_factory=lambda: ["air_to_air_cooperative", "joint_air_defence"],
        description="Named rule algorithms also tested against the panel (Table 2's first columns).",
    )
    deterministic: bool = Field(
        False, description="Test the policy's most likely commands instead of samples."
    )
    rule_games: int = Field(
        100,
        ge=0,
        le=1_000_000,
        description="Test games of the final policy against each named rule (on top of the "
        "panel); 0: none.",
    )
    curve_every: int = Field(
        0,
        ge=0,
        le=100_000,
        description="Every this many rounds (and before the first) play curve_games against "
        "the named rules for a learning curve against fixed opponents; 0: none.",
    )
    curve_games: int = Field(
        32, ge=1, le=100_000, description="Games of each curve point (spread over the rules)."
    )


class FleetStudy(StrictModel):
    """One self-play run of the fleet game (Song et al. 2023)."""

    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$", description="Run name (used in paths).")
    seed: int = Field(0, ge=0, description="Master seed; every generator derives from it.")
    seeds: list[int] | None = Field(
        None,
        min_length=1,
        description="Training seeds, each a run in RUN/seed-S and a work unit that workers "
        "share through the storage (uavspec.selfplay.work); none: one run of `seed`.",
        exclude_if=lambda value: value is None,  # one-seed studies dump (and hash) as before
    )
    description: str = Field("", description="Free text for reports.")
    game: FleetGame = Field(default_factory=FleetGame)
    pretrain: Pretrain | None = Field(
        None, description="Behaviour cloning first; none: from scratch."
    )
    ppo: FleetPPO = Field(default_factory=FleetPPO)
    self_play: SelfPlay = Field(default_factory=SelfPlay)
    evaluation: FleetEvaluation = Field(default_factory=FleetEvaluation)

    @field_validator("seeds")
    @classmethod
    def _distinct(cls, seeds: list[int] | None) -> list[int] | None:
        if seeds is not None and (len(set(seeds)) != len(seeds) or min(seeds) < 0):
            raise ValueError(f"seeds must be distinct and >= 0, but got seeds={seeds}")
        return seeds


def is_fleet_study(data: Mapping[str, Any]) -> bool:
    """Whether resolved spec data is a fleet self-play study (it has ``game`` and ``self_play``)."""
    return "self_play" in data and "game" in data and "scenario" not in data


def load_fleet_study(path: str | Path, overrides: Mapping[str, Any] | None = None) -> FleetStudy:
    """Load (``extends`` and ``overrides`` as for every spec) and validate a fleet study;
    :class:`SpecError` with file:line:key for every problem."""
    from uavspec.selfplay._checks import name_problems

    data, sources = load_spec_data(path, overrides)
    try:
        study = FleetStudy.model_validate(data)
    except ValidationError as error:
        problems = problems_from(error, FleetStudy, data, sources)
        raise SpecError(sorted(problems, key=lambda p: (p.file, p.line, p.column))) from None
    problems = name_problems(study, sources)
    if problems:
        raise SpecError(sorted(problems, key=lambda p: (p.file, p.line, p.column)))
    return study
