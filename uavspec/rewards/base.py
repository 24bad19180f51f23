"""The contract of a reward term: a documented function of one decision step."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
from pydantic import Field

from uavspec.sim.types import SceneInfo, Transition
from uavspec.spec.base import Scalar, StrictModel


class RewardTermConfig(StrictModel):
    """Fields every reward term has. Subclasses add ``kind: Literal[...]`` and parameters."""

    name: str | None = Field(
        None, description="Unique name in info['reward_terms']; default: kind."
    )
    weight: Scalar = Field(1.0, description="Multiplies the term's value in the reward.")
    objective: str | None = Field(
        None, description="Objective this term belongs to (vector rewards); default: 'main'."
    )


class RewardTerm(ABC):
    """Computes the *unweighted* value of one term for N envs; the formula is in the docstring.

    Stateful terms (e.g. accumulated rotation) keep (N,) arrays and clear them in ``reset``.
    A term with ``needs_game`` reads ``transition.game`` (the multi-agent game's outcome):
    a spec loaded for the one-agent env refuses it. A term with ``reads_acceleration`` reads
    :attr:`~uavspec.sim.types.BodyState.acceleration` (the one-agent simulator computes it
    only when a sensor or a term reads it).
    """

    Config: ClassVar[type[RewardTermConfig]]
    needs_game: ClassVar[bool] = False
    reads_acceleration: ClassVar[bool] = False

    def __init__(self, config: RewardTermConfig, scene: SceneInfo) -> None:
        self.config = config
        self.scene = scene

    @property
    def name(self) -> str:
        return self.config.name or str(getattr(self.config, "kind"))  # noqa: B009

    def reset(self, num_envs: int, mask: np.ndarray) -> None:  # noqa: B027 - optional hook
        """Forget per-episode memory of the envs where ``mask`` (N,) is true."""

    @abstractmethod
    def __call__(self, transition: Transition) -> np.ndarray:
        """(N,) float64 unweighted value."""
