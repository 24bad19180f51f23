"""Formation flying: a penalty on the distance to a reference point behind a leader
(Källström & Heintz 2020, Eqs. 10-11)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import SELF, body_at
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.goals import point_behind
from uavspec.sim.types import Transition
from uavspec.spec.base import NonNegativeFloat, PositiveFloat


class FormationConfig(RewardTermConfig):
    kind: Literal["formation"] = "formation"
    between: tuple[str, str] = Field(
        description="[leader, goal]: the reference point lies `behind` metres behind the leader "
        "(another agent's `name`) on the line from the goal (`target`, or an agent) through it."
    )
    behind: NonNegativeFloat = Field(5000.0, description="Distance [m] behind the leader.")
    follower: str = Field(
        SELF,
        description="Whose distance to the reference point is penalised: `self` (this agent) "
        "or another agent's `name` (a reward shared by every agent of a formation).",
        exclude_if=lambda value: value == SELF,  # specs without it dump (and hash) as before
    )
    scale: PositiveFloat = Field(
        1000.0, description="Length [m] that maps to 1 (the paper's distances are in km)."
    )


@REWARD_TERMS.register("formation")
class Formation(RewardTerm):
    """With ``between = [leader, goal]``, ``u = (p_goal - p_leader) / |p_goal - p_leader|``
    (the leader's line to the goal) and ``p_ref = p_leader - behind * u``:
    ``r = |p - p_ref| / scale`` after the step, ``p`` the ``follower``'s position (``u = 0`` when
    the leader is at the goal). Weight -0.2 with ``scale`` 1 km is the paper's
    ``r_form = -0.2 d_form`` [km] (Källström & Heintz 2020, Eqs. 10-11)."""

    Config = FormationConfig
    config: FormationConfig

    def reference(self, transition: Transition) -> np.ndarray:
        """(N, 3) the reference point [m] after the step."""
        frame = transition.after
        leader, _ = body_at(frame, self.config.between[0], "formation")
        goal, _ = body_at(frame, self.config.between[1], "formation")
        return point_behind(leader, goal, self.config.behind)

    def __call__(self, transition: Transition) -> np.ndarray:
        own, _ = body_at(transition.after, self.config.follower, "formation")
        d = own - self.reference(transition)
        return np.sqrt(np.sum(d * d, axis=1)) / self.config.scale
