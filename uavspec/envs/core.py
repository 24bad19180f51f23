"""The batched simulator: N envs of one single-agent spec, all state in arrays.

One ``step`` call advances every env by one decision (``action_repeat`` physics steps); envs are
reset by mask. The gymnasium adapters in :mod:`uavspec.envs.vector` and
:mod:`uavspec.envs.single` only add autoreset bookkeeping and the gymnasium types.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from uavspec.envs.compiler import CompiledAgent, compile_agent
from uavspec.envs.randomise import DomainRandomiser, agent_parameters, spawn_parameters
from uavspec.envs.schedule import ParameterSchedule, schedule_of
from uavspec.envs.spaces import AgentSpaces, compiled_spaces
from uavspec.rewards._compose import RewardFunction
from uavspec.sensors._pipeline import ObservationPipeline
from uavspec.sim import _jit
from uavspec.sim._jit import Backend
from uavspec.sim.dynamics._quadrotor_kernel import PLANT_SCALE
from uavspec.sim.events import detect_events
from uavspec.sim.layout import sample_obstacles
from uavspec.sim.placement import clear_of_obstacles, padded_obstacles, size_fixed_obstacles
from uavspec.sim.spawn import sample_spawn
from uavspec.sim.types import OUTCOMES, Frame, ObstacleArrays, State, Transition
from uavspec.sim.wind import WindParams, air_velocity, wind_init, wind_step
from uavspec.spec.models import Spec
from uavspec.spec.scenario import SpawnDistribution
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


def _padded(arrays: ObstacleArrays, widths: tuple[int, int, int]) -> ObstacleArrays:
    """Pad (or keep) obstacle arrays to fixed widths (:func:`padded_obstacles`)."""
    return padded_obstacles(arrays, widths)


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
        streams = np.random.SeedSequence(seed).spawn(4)
        self._rng_scenario, self._rng_wind, rng_obs, rng_reward = (
            np.random.default_rng(s) for s in streams
        )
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
        self._apply_randomised(np.ones(num_envs, dtype=bool))
        self.rewards = RewardFunction(
            spec.agent_rewards(agent_index), self.scene, num_envs, rng_reward
        )
        self._accelerations = any(s.reads_acceleration for s in self.compiled.sensors) or any(
            t.reads_acceleration for t in self.rewards.terms
        )
        obstacles = spec.scenario.obstacles
        fixed_kinds = [o.kind for o in obstacles.fixed]
        self._obstacle_widths = (
            fixed_kinds.count("cylinder") + obstacles.count_range[1],
            fixed_kinds.count("box"),
            fixed_kinds.count("sphere"),
        )
        self.spaces: AgentSpaces = compiled_spaces(self.compiled, spec.agent_rewards(agent_index))
        self.action_size = self.spaces.action_size
        self.weights_size = self.spaces.weights_size
        self.observation_size = self.spaces.observation_size
        self.observation_low = self.spaces.observation_low
        self.observation_high = self.spaces.observation_high
        self.observation_layout: list[tuple[str, slice]] = list(self.spaces.observation_layout)
        self.state: State = {}
        self.target = np.zeros((num_envs, 3))
        self.obstacles = _padded(ObstacleArrays.empty(num_envs), self._obstacle_widths)
        self.action = np.zeros((num_envs, self.action_size))
        self.steps = np.zeros(num_envs, dtype=np.int64)
        self.gust = np.zeros((num_envs, 3))
        self.frame: Frame | None = None

    # --- reset ----------------------------------------------------------------------------

    def reset(self, mask: np.ndarray | None = None) -> np.ndarray:
        """Start new episodes where ``mask`` (N,) is true (all when None); returns observations."""
        if self.backend is not None:
            with _jit.backend_scope(self.backend):
                return self._reset(mask)
        return self._reset(mask)

    def _reset(self, mask: np.ndarray | None) -> np.ndarray:
        mask = np.ones(self.num_envs, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        m = int(mask.sum())
        if m:
            self._reset_rows(mask, m)
        return self._observe(reset_mask=mask)

    def _reset_rows(self, mask: np.ndarray, m: int) -> None:
        self.randomiser.reset(mask)
        self._apply_randomised(mask)
        scenario = self.spec.scenario
        world, rng = scenario.world, self._rng_scenario
        agent = self.compiled.agent
        params = spawn_parameters(self.randomiser.values, mask)
        target = sample_spawn(scenario.target.spawn, world, m, rng, params)
        start = sample_spawn(agent.spawn, world, m, rng, params)
        keep_out = np.stack([start, target], axis=1)
        layout = _padded(
            sample_obstacles(scenario.obstacles, world, m, rng, keep_out), self._obstacle_widths
        )
        self._size_fixed_obstacles(layout, mask)
        keep_out = float(getattr(scenario.obstacles, "keep_out", 0.0))
        start = self._clear(start, agent.spawn, layout, max(keep_out, self._spawn_gap), params)
        target = self._clear(target, scenario.target.spawn, layout, keep_out, params)
        yaw = np.deg2rad(rng.uniform(agent.yaw_deg[0], agent.yaw_deg[1], size=m))
        if agent.face_target:
            delta = target - start
            yaw = yaw + np.arctan2(delta[:, 1], delta[:, 0])
        fresh = self.dynamics.initial_state(start, yaw)
        if PLANT_SCALE in fresh:  # this episode's airframe (mass, thrust coefficient) factors
            fresh[PLANT_SCALE] = np.stack([self.randomiser.values[p][mask] for p in self._plant], 1)
        if not self.state:
            self.state = {k: np.zeros((self.num_envs, *v.shape[1:])) for k, v in fresh.items()}
        for key, value in fresh.items():
            self.state[key][mask] = value
        self.target[mask] = target
        for name in ("cylinders", "cylinder_mask", "boxes", "box_mask", "spheres", "sphere_mask"):
            getattr(self.obstacles, name)[mask] = getattr(layout, name)
        self.action[mask] = 0.0
        self.steps[mask] = 0
        self._running[mask] = True
        self.gust[mask] = wind_init(self.wind.take(mask), m, self._rng_wind)
        self.rewards.reset(mask)

    def _apply_randomised(self, mask: np.ndarray) -> None:
        """Hand the randomiser's values of the envs where ``mask`` is true to the sensors and
        the wind (the whole wind is rebuilt: its rows of other envs keep their values)."""
        values = self.randomiser.values
        sensors = [p.rsplit(".", 1)[0] for p in values if p.endswith(".noise_std")]
        self.pipeline.set_levels(
            mask,
            np.array([values[f"{s}.noise_std"][mask] for s in sensors]).reshape(len(sensors), -1),
            np.array([values[f"{s}.dropout"][mask] for s in sensors]).reshape(len(sensors), -1),
        )
        wind = self.spec.scenario.wind
        self.wind = WindParams.from_values(
            wind,
            values["scenario.wind.speed"],
            values["scenario.wind.direction_deg"],
            values["scenario.wind.gust_std"],
        )

    def _size_fixed_obstacles(self, layout: ObstacleArrays, mask: np.ndarray) -> None:
        """Give the fixed obstacles of ``layout`` (the envs of ``mask``, laid out at their
        largest sizes) each env's drawn sizes and boxes' yaw, in place
        (:func:`~uavspec.sim.placement.size_fixed_obstacles`)."""
        size_fixed_obstacles(
            layout,
            self.spec.scenario.obstacles.fixed,
            self.randomiser.values,
            self.randomiser.random,
            mask,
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

    @property
    def _spawn_gap(self) -> float:
        return self.scene.collision_radius + self.scene.trigger_margin

    def _clear(
        self,
        points: np.ndarray,
        spawn: SpawnDistribution,
        layout: ObstacleArrays,
        gap: float,
        params: dict[str, np.ndarray],
    ) -> np.ndarray:
        """Redraw the ``points`` (spawns or targets) within ``gap`` [m] of an obstacle's
        surface (:func:`~uavspec.sim.placement.clear_of_obstacles`)."""
        return clear_of_obstacles(
            points, spawn, layout, gap, self.spec.scenario.world, self.scene.ground,
            self._rng_scenario, params,
        )  # fmt: skip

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
        if self.frame is None:
            raise RuntimeError("call reset() before step()")
        action = np.clip(np.asarray(action, dtype=np.float64).reshape(self.num_envs, -1), -1, 1)
        if action.shape[1] != self.action_size:
            raise ValueError(
                f"action must have shape (N, {self.action_size}), but got {action.shape}"
            )
        action[:, self.compiled.locked] = 0.0
        before = self.frame
        physics = self.spec.scenario.physics
        wind_cfg = self.wind  # per env: the spec's wind with this episode's draws
        winds = np.empty((physics.action_repeat, self.num_envs, 3))
        for k in range(physics.action_repeat):  # the wind has its own stream: drawn first
            self.gust = wind_step(self.gust, wind_cfg, physics.dt, self._rng_wind)
            winds[k] = air_velocity(wind_cfg, self.gust)
        start = before.body.position
        self.state, flown = self.dynamics.step_path(self.state, action, winds, physics.dt)
        self.action = action
        self.steps = self.steps + 1
        after = self._frame(action, self.steps)
        if self._accelerations:
            velocity = after.body.velocity - before.body.velocity
            acceleration = velocity / physics.control_period
            after = replace(after, body=replace(after.body, acceleration=acceleration))
        path = np.concatenate([start[None], flown])
        events = detect_events(after, self.scene, self.spec.termination, path)
        out = self.rewards(
            Transition(before, after, events, physics.control_period, self.scene.max_steps)
        )
        self.frame = after
        terminated, truncated = events.terminated, events.truncated
        finished = terminated | truncated
        if self.schedule is not None:  # count the running episodes' steps and ends
            live = self._running
            self.schedule.record(np.count_nonzero(finished & live), np.count_nonzero(live))
            self._running = live & ~finished
        outcome = (
            np.where(finished, events.outcome_codes(), 0)
            if finished.any()
            else np.zeros(self.num_envs, dtype=np.int64)
        )
        return StepResult(
            observation=self._observe(reset_mask=None),
            reward=out.reward,
            terminated=terminated,
            truncated=truncated,
            reward_terms=out.terms,
            reward_vector=out.vector,
            outcome=outcome,
        )

    # --- views ----------------------------------------------------------------------------

    @property
    def current_frame(self) -> Frame:
        """The frame of the last reset or step (a ``RuntimeError`` before the first reset)."""
        if self.frame is None:
            raise RuntimeError("call reset() before reading the frame")
        return self.frame

    def _frame(self, action: np.ndarray, steps: np.ndarray) -> Frame:
        return Frame(
            body=self.dynamics.body(self.state),
            target=self.target,
            obstacles=self.obstacles,
            action=action,
            step=steps,
        )

    def _observe(self, reset_mask: np.ndarray | None) -> np.ndarray:
        """Read the sensors: of the frame just stepped to, or after a reset of ``reset_mask``."""
        if reset_mask is None:
            obs = self.pipeline.observe(self.current_frame)
        else:
            frame = self._frame(self.action, self.steps)
            if self._accelerations:  # 0 where an episode starts, the last step's elsewhere
                last = None if self.frame is None else self.frame.body.acceleration
                kept = np.zeros_like(frame.body.velocity) if last is None else last.copy()
                kept[reset_mask] = 0.0
                frame = replace(frame, body=replace(frame.body, acceleration=kept))
            self.frame = frame
            obs = self.pipeline.reset(frame, reset_mask)
        weights = self.rewards.observed_weights()
        if weights is not None:
            obs = np.concatenate([obs, weights.astype(np.float32)], axis=1)
        return obs

    def outcome_names(self, codes: np.ndarray) -> np.ndarray:
        """(N,) int codes -> (N,) object array of outcome names."""
        return _OUTCOME_NAMES[codes]
