"""The batched simulator: N envs of one single-agent spec, all state in arrays.

:class:`BatchedSim` is the one-agent view of :mod:`uavspec.sim.world`: a world of one group of
one agent, reset and stepped by its functions (``initial``, ``transition``, ``frames_of`` and
``events_of``, all that ``terminal`` decides with one agent and no outcomes), plus the agent's
sensors' pipeline and reward function; the agent's arrays keep their one-agent names
(``state``, ``target``, ``obstacles``, ``frame``, ...). Resets write the new episodes' rows
into the state's arrays in place (``initial(..., in_place=True)``: the sim keeps only the
newest state), and the world carries accelerations only when a sensor or reward term reads
them (:attr:`~uavspec.sim.world.World.accelerations`).

One ``step`` call advances every env by one decision (``action_repeat`` physics steps); envs
are reset by mask and never frozen (an ended episode steps on until it is reset). The
gymnasium adapters in :mod:`uavspec.envs.vector` and :mod:`uavspec.envs.single` only add
autoreset bookkeeping and the gymnasium types.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from uavspec.envs.compiler import CompiledAgent, compile_agent, obstacle_widths
from uavspec.envs.randomise import DomainRandomiser, agent_parameters
from uavspec.envs.schedule import ParameterSchedule, schedule_of
from uavspec.envs.spaces import AgentSpaces, compiled_spaces
from uavspec.rewards._compose import RewardFunction
from uavspec.sensors._pipeline import ObservationPipeline
from uavspec.sim import _jit
from uavspec.sim._jit import Backend
from uavspec.sim.dynamics._quadrotor_kernel import PLANT_SCALE
from uavspec.sim.placement import padded_obstacles
from uavspec.sim.types import OUTCOMES, Frame, ObstacleArrays, State, Transition, _built
from uavspec.sim.wind import WindParams
from uavspec.sim.world import (
    Draws,
    Group,
    Streams,
    World,
    WorldState,
    events_of,
    frames_of,
    initial,
    transition,
)
from uavspec.spec.models import Spec
from uavspec.spec.study import ScheduleSegment

_OUTCOME_NAMES = np.asarray(OUTCOMES, dtype=object)


@dataclass(frozen=True)
class StepResult:
    """What one decision step returns for N envs (before any autoreset)."""

    observation: np.ndarray  # (N, D) float32
    reward: np.ndarray  # (N,) float64
    terminated: np.ndarray  # (N,) bool
    truncated: np.ndarray  # (N,) bool
    reward_terms: dict[str, np.ndarray]  # name -> (N,) weighted contribution
    reward_vector: np.ndarray  # (N, K) per objective
    outcome: np.ndarray  # (N,) int index into OUTCOMES


def _refuse_several_agents(spec: Spec) -> None:
    """The one-agent simulator never drops an agent: several agents, teams or outcomes are
    the game's (:class:`uavspec.envs.game.BatchedGame`)."""
    from uavspec.errors import Problem, SpecError

    agents = spec.scenario.agents
    problems = []
    if len(agents) > 1:
        names = ", ".join(repr(a.name) for a in agents)
        message = (
            f"BatchedSim simulates one agent, but got {len(agents)} ({names}); "
            "use uavspec.envs.game.BatchedGame for several"
        )
        problems.append(Problem(spec.name, 0, 0, "scenario.agents", message))
    for j, agent in enumerate(agents):
        if agent.team is not None:
            message = "BatchedSim has no teams; use uavspec.envs.game.BatchedGame"
            problems.append(Problem(spec.name, 0, 0, f"scenario.agents.{j}.team", message))
    if spec.outcomes:
        message = "BatchedSim plays no outcomes; use uavspec.envs.game.BatchedGame"
        problems.append(Problem(spec.name, 0, 0, "outcomes", message))
    if problems:
        raise SpecError(problems)


def _world_of(compiled: CompiledAgent, agent_index: int, rewards: RewardFunction) -> World:
    """The world of ``compiled``'s agent alone: one group of one agent, no outcomes (the
    compiled dynamics, scene and sensors themselves); it carries accelerations only when a
    sensor or a term of ``rewards`` reads them."""
    group = Group(
        (compiled.agent.name,), (agent_index,), compiled.dynamics, compiled.scene,
        compiled.sensors, compiled.locked,
    )  # fmt: skip
    accelerations = any(s.reads_acceleration for s in compiled.sensors) or any(
        t.reads_acceleration for t in rewards.terms
    )
    spec = compiled.spec
    return World(spec, (group,), (), obstacle_widths(spec), accelerations)


class BatchedSim:
    """N independent episodes of agent ``agent_index`` of ``spec``, stepped together.

    Randomness: one ``np.random.Generator`` seeded from ``seed`` spawns independent streams for
    scenario sampling, wind, sensor noise and reward weights, so the same seed and N give
    bit-identical trajectories. Randomised parameters (a distribution where the spec takes a
    number: sensor noise and dropout, wind) are redrawn per env at each reset, each from its own
    stream (:mod:`uavspec.envs.randomise`); :meth:`randomised` gives their current values.

    ``backend`` (``"numba"`` or ``"numpy"``, :mod:`uavspec.sim._jit`) fixes the implementation
    every reset and step of this sim runs (dynamics, sensors, events), whatever the
    process-wide choice; ``None`` (the default) follows the process-wide one.

    ``schedule`` (a stage's ``parameter_schedule``, :mod:`uavspec.envs.schedule`) draws its
    paths per env and episode from the segment current at the sim's count of finished
    episodes (or env steps); :attr:`schedule` holds the counts and :meth:`scheduled` each
    env's segment.

    ``world_state`` is the :class:`~uavspec.sim.world.WorldState` of :attr:`world` (None
    before the first reset); ``state``, ``target``, ``obstacles``, ``action``, ``steps``,
    ``gust`` and ``wind`` read its arrays of the one agent.
    """

    def __init__(
        self,
        spec: Spec,
        num_envs: int,
        seed: int,
        agent_index: int = 0,
        *,
        backend: Backend | None = None,
        schedule: Sequence[ScheduleSegment] = (),
    ) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be >= 1, but got num_envs={num_envs}")
        _refuse_several_agents(spec)
        self.spec = spec
        self.num_envs = num_envs
        self.backend: Backend | None = None if backend is None else _jit.checked(backend)
        self.compiled: CompiledAgent = compile_agent(spec, agent_index, backend=self.backend)
        self.scene = self.compiled.scene
        self.dynamics = self.compiled.dynamics
        self._agent = self.compiled.agent.name
        streams = np.random.SeedSequence(seed).spawn(4)
        rng_scenario, rng_wind, rng_obs, rng_reward = (np.random.default_rng(s) for s in streams)
        self.streams = Streams(rng_scenario, rng_wind)
        self.pipeline = ObservationPipeline(self.compiled.sensors, num_envs, rng_obs)
        self.schedule: ParameterSchedule | None = schedule_of(schedule, num_envs)
        self.randomiser = DomainRandomiser(
            agent_parameters(spec, agent_index), num_envs, seed, self.schedule
        )
        self._running = np.zeros(num_envs, dtype=bool)  # an episode goes on (for the counts)
        self._plant = (
            f"scenario.agents.{agent_index}.mass_scale",
            f"scenario.agents.{agent_index}.thrust_scale",
        )
        self._check_plant_factors()
        values = self.randomiser.values  # drawn in place at each reset: one Draws holds them
        self._draws = Draws(values, self.randomiser.random)
        self._level_sensors = [p.rsplit(".", 1)[0] for p in values if p.endswith(".noise_std")]
        levels = [f"{s}.{k}" for s in self._level_sensors for k in ("noise_std", "dropout")]
        self._random_levels = not set(self.randomiser.random).isdisjoint(levels)
        self._apply_levels(np.ones(num_envs, dtype=bool))
        self.rewards = RewardFunction(
            spec.agent_rewards(agent_index), self.scene, num_envs, rng_reward
        )
        self.world: World = _world_of(self.compiled, agent_index, self.rewards)
        self.spaces: AgentSpaces = compiled_spaces(self.compiled, spec.agent_rewards(agent_index))
        self.action_size = self.spaces.action_size
        self.weights_size = self.spaces.weights_size
        self.observation_size = self.spaces.observation_size
        self.observation_low = self.spaces.observation_low
        self.observation_high = self.spaces.observation_high
        self.observation_layout: list[tuple[str, slice]] = list(self.spaces.observation_layout)
        self.world_state: WorldState | None = None
        self.frame: Frame | None = None

    # --- the one agent's arrays of the world state -----------------------------------------

    @property
    def state(self) -> State:
        """The dynamics state, key -> (N, ...) (empty before the first reset)."""
        return {} if self.world_state is None else self.world_state.dynamics[0]

    @property
    def target(self) -> np.ndarray:
        """(N, 3) target positions [m]."""
        s = self.world_state
        return np.zeros((self.num_envs, 3)) if s is None else s.target

    @property
    def obstacles(self) -> ObstacleArrays:
        """Each env's obstacles, padded to the spec's widths."""
        if self.world_state is None:
            return padded_obstacles(ObstacleArrays.empty(self.num_envs), self.world.obstacle_widths)
        return self.world_state.obstacles[0]

    @property
    def action(self) -> np.ndarray:
        """(N, A) the last action applied (clipped, locked channels at zero)."""
        s = self.world_state
        return np.zeros((self.num_envs, self.action_size)) if s is None else s.action[0]

    @property
    def steps(self) -> np.ndarray:
        """(N,) decisions since each env's reset."""
        s = self.world_state
        return np.zeros(self.num_envs, dtype=np.int64) if s is None else s.steps

    @property
    def gust(self) -> np.ndarray:
        """(N, 3) the gust part of the wind [m/s]."""
        return np.zeros((self.num_envs, 3)) if self.world_state is None else self.world_state.gust

    @property
    def wind(self) -> WindParams:
        """Each env's wind (the spec's, with this episode's draws)."""
        if self.world_state is not None:
            return self.world_state.wind
        values = self.randomiser.values
        return WindParams.from_values(
            self.spec.scenario.wind,
            values["scenario.wind.speed"],
            values["scenario.wind.direction_deg"],
            values["scenario.wind.gust_std"],
        )

    # --- reset ----------------------------------------------------------------------------

    def reset(self, mask: np.ndarray | None = None) -> np.ndarray:
        """Start new episodes where ``mask`` (N,) is true (all when None; the first reset must
        start every env); returns observations."""
        if self.backend is not None:
            with _jit.backend_scope(self.backend):
                return self._reset(mask)
        return self._reset(mask)

    def reset_rows(self, mask: np.ndarray) -> np.ndarray:
        """:meth:`reset` of the envs where ``mask`` (N,) is true, returning their observations
        alone: (M, size), ``reset(mask)[mask]`` without building the other rows."""
        if self.backend is not None:
            with _jit.backend_scope(self.backend):
                return self._reset(mask, rows_only=True)
        return self._reset(mask, rows_only=True)

    def _reset(self, mask: np.ndarray | None, rows_only: bool = False) -> np.ndarray:
        mask = np.ones(self.num_envs, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        m = int(np.count_nonzero(mask))
        if m or self.world_state is None:
            self._reset_rows(mask, m)
        return self._observe(reset_mask=mask, rows_only=rows_only)

    def _reset_rows(self, mask: np.ndarray, m: int) -> None:
        """New draws, then :func:`~uavspec.sim.world.initial`, for the ``m`` envs of ``mask``."""
        self.randomiser.reset(mask)
        if self._random_levels:
            self._apply_levels(mask)
        # in place, as the simulator always reset its arrays: it keeps only the newest state
        state = initial(
            self.world, self._draws, mask, self.streams, self.world_state, in_place=True
        )
        self.world_state = state
        self._running[mask] = True
        self.rewards.reset(mask)

    def _apply_levels(self, mask: np.ndarray) -> None:
        """Hand the randomiser's sensor noise and dropout of the envs of ``mask`` to the
        sensors (the wind's draws are the world state's, :func:`~uavspec.sim.world.initial`);
        at resets only where some level is drawn (:attr:`_random_levels`: numbers stay as
        they were set at the start)."""
        values = self.randomiser.values
        sensors = self._level_sensors
        self.pipeline.set_levels(
            mask,
            np.array([values[f"{s}.noise_std"][mask] for s in sensors]).reshape(len(sensors), -1),
            np.array([values[f"{s}.dropout"][mask] for s in sensors]).reshape(len(sensors), -1),
        )

    def _check_plant_factors(self) -> None:
        """Airframe factors other than 1 need dynamics that carry them in their state."""
        values = self.randomiser.parameters
        changed = [p for p in self._plant if p in self.randomiser.random or values[p] != 1.0]
        probe = self.dynamics.initial_state(np.zeros((1, 3)), np.zeros(1))
        if changed and PLANT_SCALE not in probe:
            from uavspec.errors import Problem, SpecError

            kind = getattr(self.compiled.agent.dynamics, "kind", "?")
            raise SpecError(
                [
                    Problem(self.spec.name, 0, 0, path, f"{kind} dynamics have no airframe "
                            "factors; mass_scale and thrust_scale must be 1 (quadrotor has them)")
                    for path in changed
                ]
            )  # fmt: skip

    def randomised(self) -> dict[str, np.ndarray]:
        """The current per-env values of every randomised parameter, dotted path -> (N,)
        (empty when the spec randomises nothing)."""
        return self.randomiser.current()

    def scheduled(self) -> dict[str, np.ndarray]:
        """Each scheduled path -> (N,) the segment index its env's current episode was drawn
        from (empty without a schedule)."""
        return {} if self.schedule is None else self.schedule.current()

    # --- step -----------------------------------------------------------------------------

    def step(self, action: np.ndarray) -> StepResult:
        """Advance every env one decision step with ``action`` (N, A) in [-1, 1].

        Events are decided along the path flown, physics step by physics step (swept tests
        of each step's segment, :func:`uavspec.sim.events.detect_events`), so no trunk or
        target is passed through between two decisions; the first event on the path wins.
        """
        if self.backend is not None:
            with _jit.backend_scope(self.backend):
                return self._step(action)
        return self._step(action)

    def _step(self, action: np.ndarray) -> StepResult:
        before = self.frame
        if self.world_state is None or before is None:
            raise RuntimeError("call reset() before step()")
        world = self.world
        state, paths = transition(world, self.world_state, {self._agent: action}, self.streams)
        self.world_state = state  # alive stays all true: an ended episode steps on
        frames = frames_of(world, state)
        events = events_of(world, frames, paths)[0]  # no outcomes: terminal's first part
        after = frames[0]
        control_period, max_steps = self._transition_constants
        out = self.rewards(
            _built(Transition, {"before": before, "after": after, "events": events,
                                "control_period": control_period, "max_steps": max_steps,
                                "game": None})
        )  # fmt: skip
        self.frame = after
        terminated, truncated = events.terminated, events.truncated
        finished = terminated | truncated
        if self.schedule is not None:  # count the running episodes' steps and ends
            live = self._running
            self.schedule.record(np.count_nonzero(finished & live), np.count_nonzero(live))
            self._running = live & ~finished
        outcome = (
            np.where(finished, events.outcome_codes(), 0)
            if np.count_nonzero(finished)
            else np.zeros(self.num_envs, dtype=np.int64)
        )
        return _built(  # StepResult(**these), without its __init__'s cost
            StepResult,
            {"observation": self._observe(reset_mask=None), "reward": out.reward,
             "terminated": terminated, "truncated": truncated, "reward_terms": out.terms,
             "reward_vector": out.vector, "outcome": outcome},
        )  # fmt: skip

    @cached_property
    def _transition_constants(self) -> tuple[float, int]:
        """``(control period [s], max_steps)`` of every step's :class:`Transition`."""
        return self.spec.scenario.physics.control_period, self.scene.max_steps

    # --- views ----------------------------------------------------------------------------

    @property
    def current_frame(self) -> Frame:
        """The frame of the last reset or step (a ``RuntimeError`` before the first reset)."""
        if self.frame is None:
            raise RuntimeError("call reset() before reading the frame")
        return self.frame

    def _observe(self, reset_mask: np.ndarray | None, rows_only: bool = False) -> np.ndarray:
        """Read the sensors: of the frame just stepped to, or after a reset of ``reset_mask``
        (with ``rows_only``, the observations of the reset envs alone)."""
        if reset_mask is None:
            obs = self.pipeline.observe(self.current_frame)
        else:
            state, before = self.world_state, self.frame
            assert state is not None  # set by the first reset
            if before is None or reset_mask.all():
                self.frame = frames_of(self.world, state)[0]
            else:  # the last frame is the state's but in the reset envs: derive those only
                self.frame = frames_of(self.world, state, (before,), reset_mask)[0]
            obs = self.pipeline.reset(self.frame, reset_mask, rows_only)
        weights = self.rewards.observed_weights()
        if weights is not None:
            if rows_only and reset_mask is not None:
                weights = weights[reset_mask]
            obs = np.concatenate([obs, weights.astype(np.float32)], axis=1)
        return obs

    def outcome_names(self, codes: np.ndarray) -> np.ndarray:
        """(N,) int codes -> (N,) object array of outcome names."""
        return _OUTCOME_NAMES[codes]
