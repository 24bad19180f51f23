"""What the agent sees, does and is scored on: sensors, actions, rewards, termination."""

from __future__ import annotations

from pydantic import Field, model_validator

from uavspec.spec.base import Range, StrictModel
from uavspec.spec.plugins import RewardTermSpec, SensorSpec


class Actions(StrictModel):
    """The action space is the dynamics' channels in [-1, 1]; a stage may lock some of them.

    A locked channel is held at 0 (its neutral command) whatever the policy outputs, so the
    action space keeps its shape across curriculum stages and a policy carries over unchanged.
    """

    locked: list[str] = Field(default_factory=list, description="Channels held at neutral (0).")


class Preference(StrictModel):
    """One preference ``theta`` between two objectives: ``theta * first + (1 - theta) *
    second``, ``theta`` drawn uniformly from ``range`` per episode (Källström & Heintz 2020,
    Eq. 15: ``theta * time + (1 - theta) * safe + tgt``)."""

    first: str = Field(description="The objective weighted by theta.")
    second: str = Field(description="The objective weighted by 1 - theta.")
    range: Range = Field(
        description="theta's per-episode range, within [0, 1] (equal ends: fixed)."
    )
    fixed: dict[str, float] = Field(
        default_factory=dict,
        description="Weights of the other objectives (e.g. a shaping term at 1.0).",
    )
    shared: bool = Field(
        False,
        description="In a game, one theta per game for every agent whose preference is "
        "shared (the first such agent's draw; their preferences must be equal); false: each "
        "agent draws its own.",
        exclude_if=lambda value: not value,  # specs without it dump (and hash) as before
    )

    @model_validator(mode="after")
    def _valid(self) -> Preference:
        low, high = self.range
        if not 0.0 <= low <= high <= 1.0:
            raise ValueError(f"range must lie within [0, 1], but got {list(self.range)}")
        if self.first == self.second or {self.first, self.second} & set(self.fixed):
            raise ValueError("first, second and the fixed objectives must all differ")
        return self


class Scalarisation(StrictModel):
    """How objectives (groups of reward terms) combine into the scalar reward.

    Fixed ``weights`` per objective; or weights drawn per episode from ``sample`` ranges
    (normalised to sum to 1, so each in [0, 1]); or one ``preference`` theta between two
    objectives drawn per episode. With ``observe`` the drawn weights (sample) or theta
    (preference) are appended to the observation.
    """

    weights: dict[str, float] | None = Field(None, description="Fixed weight per objective.")
    sample: dict[str, Range] | None = Field(None, description="Per-episode weight ranges.")
    preference: Preference | None = Field(
        None,
        description="One per-episode preference theta between two objectives.",
        exclude_if=lambda value: value is None,
    )
    observe: bool = Field(True, description="Append sampled weights (or theta) to the observation.")

    @model_validator(mode="after")
    def _one_of(self) -> Scalarisation:
        given = [x is not None for x in (self.weights, self.sample, self.preference)]
        if sum(given) != 1:
            raise ValueError("give exactly one of 'weights', 'sample' or 'preference'")
        negative = {k: list(r) for k, r in (self.sample or {}).items() if r[0] < 0}
        if negative:
            raise ValueError(
                f"sample ranges must be >= 0 (the weights are normalised to sum to 1),"
                f" but got {negative}"
            )
        return self

    @property
    def objectives(self) -> list[str]:
        if self.preference is not None:
            p = self.preference
            return sorted([p.first, p.second, *p.fixed])
        return sorted((self.weights or self.sample or {}).keys())


class Rewards(StrictModel):
    """Named, weighted reward terms; reward = sum of weight * term (or a scalarised vector)."""

    terms: list[RewardTermSpec] = Field(min_length=1, description="Reward terms, by `kind`.")
    scalarisation: Scalarisation | None = Field(
        None, description="Combine objectives (set per term with `objective`) into one reward."
    )


class Termination(StrictModel):
    """Episode end rules (gymnasium semantics: crashes and success terminate, the limit truncates)."""

    max_steps: int = Field(500, ge=1, description="Decision steps before the episode is truncated.")
    crash_ground: bool = Field(True, description="End the episode on ground contact.")
    crash_obstacle: bool = Field(True, description="End the episode on obstacle contact.")
    out_of_bounds: bool = Field(True, description="End the episode on leaving the world.")
    elimination: bool = Field(
        True,
        description="Games of several teams: end the game (outcome `eliminated`) when every "
        "agent of a team is out of play (crashed, out of bounds, ...) while another team has "
        "one in play; the winner is the only team left, or `tie`. Tested after `outcomes`.",
        exclude_if=lambda value: value,  # specs that keep the default dump (and hash) as before
    )
    target_success: bool = Field(
        True,
        description="End an agent's episode (event `success`) when it reaches the target; "
        "false: the target is a landmark that only outcomes and rewards read (e.g. a flag that "
        "a game's `proximity` outcome decides).",
        exclude_if=lambda value: value,
    )


__all__ = ["Actions", "Rewards", "Scalarisation", "SensorSpec", "Termination"]
