"""N games of a spec of several agents, stepped in one array call (VMAS style: dicts by agent).

:class:`BatchedGame` is the stateful adapter over the pure functions of :mod:`uavspec.sim.world`:
it holds the state, the generators, the sensors' pipelines (one per group) and the agents'
reward functions, and returns every quantity as a dict keyed by agent name. Games are reset
by mask (no autoreset): ``done`` says which are over.

>>> spec = load_spec("specs/pursuit_1v1.yaml", several_agents=True)
>>> game = BatchedGame(spec, num_envs=64, seed=0)
>>> obs = game.reset()                                   # name -> (N, D) float32
>>> obs, reward, terminated, truncated, infos = game.step({"pursuer": a, "evader": b})
>>> game.reset(game.done)                                # start the finished games again

``schedule`` (a stage's ``parameter_schedule``, :mod:`uavspec.envs.schedule`) draws its paths
per game from the segment current at the count of finished games (or env steps).

Randomness: the seed's streams are the one-agent simulator's (scenario, wind, observation
noise, reward weights, and the per-parameter randomisation streams), so a one-agent spec gives
:class:`~uavspec.envs.core.BatchedSim`'s numbers.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from functools import cached_property
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from uavspec.envs.compiler import compile_world
from uavspec.envs.randomise import DomainRandomiser, agent_parameters
from uavspec.envs.schedule import ParameterSchedule, schedule_of
from uavspec.envs.spaces import AgentSpaces, compiled_spaces
from uavspec.errors import Problem, SpecError
from uavspec.rewards._compose import RewardFunction
from uavspec.sensors._pipeline import ObservationPipeline
from uavspec.sim import _jit, _terminal_kernel
from uavspec.sim._jit import Backend
from uavspec.sim.goals import flat_action
from uavspec.sim.types import OUTCOMES, Events, Frame, GameResult, Transition, _built
from uavspec.sim.world import (
    GAME_EVENTS,
    Draws,
    Streams,
    Terminal,
    World,
    WorldState,
    agent_events,
    agent_frame,
    end_codes,
    frames_of,
    initial,
    terminal,
    transition,
    with_alive,
)
from uavspec.spec.models import Spec
from uavspec.spec.study import ScheduleSegment

if TYPE_CHECKING:
    from uavspec.policies.base import GameView

_EVENT_NAMES = np.asarray(GAME_EVENTS, dtype=object)
_CRASH_AGENT = len(OUTCOMES)  # the code of crash_agent in GAME_EVENTS

Obs = dict[str, np.ndarray]
Action = np.ndarray | tuple[np.ndarray, np.ndarray]
"""One agent's batched action: (N, A), or a goal-choice agent's ``(index (N,), box (N, C))``."""


class GameStep(NamedTuple):
    """What :meth:`BatchedGame.step` returns, each a dict keyed by agent name.

    ``observation`` (N, D) float32; ``reward`` (N,) float64 (0 after the agent's death
    step); ``terminated`` / ``truncated`` (N,) bool (the step that ended the agent's episode);
    ``infos[name]``: ``reward_terms`` (term -> (N,)), ``reward_vector`` (N, K), ``event`` (N,)
    the agent's own event (:data:`~uavspec.sim.world.GAME_EVENTS`), ``alive`` (N,), and the
    game's ``outcome`` (N,) names (:attr:`World.outcome_names`) and ``winner`` (N,) team,
    ``tie`` or ``""``.
    """

    observation: Obs
    reward: dict[str, np.ndarray]
    terminated: dict[str, np.ndarray]
    truncated: dict[str, np.ndarray]
    infos: dict[str, dict[str, Any]]


def teams_of(spec: Spec) -> dict[str, str]:
    """Agent name -> team (its ``team``, else its own name)."""
    return {a.name: a.team or a.name for a in spec.scenario.agents}


class BatchedGame:
    """N independent games of every agent of ``spec``; see the module docstring."""

    def __init__(
        self,
        spec: Spec,
        num_envs: int,
        seed: int,
        *,
        backend: Backend | None = None,
        schedule: Sequence[ScheduleSegment] = (),
    ) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be >= 1, but got num_envs={num_envs}")
        self.spec = spec
        self.num_envs = num_envs
        self.backend: Backend | None = None if backend is None else _jit.checked(backend)
        self.world: World = compile_world(spec, backend=self.backend)
        self.agents: tuple[str, ...] = self.world.agents
        self.teams = teams_of(spec)
        streams = np.random.SeedSequence(seed).spawn(4)
        rng_scenario, rng_wind, rng_obs, rng_reward = (np.random.default_rng(s) for s in streams)
        self.streams = Streams(rng_scenario, rng_wind)
        self.pipelines = [
            ObservationPipeline(g.sensors, num_envs * g.size, rng_obs) for g in self.world.groups
        ]
        parameters: dict[str, Any] = {}
        for i in range(len(self.agents)):
            parameters.update(agent_parameters(spec, i))
        self.schedule: ParameterSchedule | None = schedule_of(schedule, num_envs)
        self.randomiser = DomainRandomiser(parameters, num_envs, seed, self.schedule)
        self._check_plant_factors()
        self._apply_levels(np.ones(num_envs, dtype=bool), fixed_too=True)
        self.rewards: dict[str, RewardFunction] = {}
        self.spaces: dict[str, AgentSpaces] = {}
        for i, name in enumerate(self.agents):  # scenario order: the reward stream's order
            group = self.world.groups[self.world.place(name)[0]]
            rewards = spec.agent_rewards(i)
            self.rewards[name] = RewardFunction(rewards, group.scene, num_envs, rng_reward)
            compiled = _Compiled(group.sensors, group.scene.action_names)
            goals = () if group.goal_choice is None else group.goal_choice.names
            self.spaces[name] = compiled_spaces(compiled, rewards, goals)  # type: ignore[arg-type]
        self._outcome_names = np.asarray(self.world.outcome_names, dtype=object)
        self.state: WorldState | None = None
        self.frames: tuple[Frame, ...] = ()
        self._framed: WorldState | None = None  # the state whose bodies ``frames`` show
        self.done = np.zeros(num_envs, dtype=bool)
        self._zeros = np.zeros(num_envs, dtype=np.int64)

    # --- reset ----------------------------------------------------------------------------

    def reset(self, mask: np.ndarray | None = None) -> Obs:
        """Start new games where ``mask`` (N,) is true (all when None); observations by agent."""
        if self.backend is None:  # the backend in effect: no scope to enter
            return self._reset(mask)
        with _jit.backend_scope(self.backend):
            return self._reset(mask)

    def _reset(self, mask: np.ndarray | None) -> Obs:
        mask = np.ones(self.num_envs, dtype=bool) if mask is None else np.asarray(mask, bool)
        if self.state is None and not mask.all():
            raise RuntimeError("the first reset() must start every game (mask None)")
        if mask.any():
            self.randomiser.reset(mask)
            self._apply_levels(mask)
            draws = Draws(self.randomiser.values, self.randomiser.random)
            before = self.state
            self.state = initial(self.world, draws, mask, self.streams, before)
            for reward in self.rewards.values():
                reward.reset(mask)
            shared = self._shared_preferences
            for reward in shared[1:]:  # one theta per game: the first shared agent's draw
                reward.share_preference(shared[0], mask)
            self.done = self.done & ~mask
            if before is not None and before is self._framed and not mask.all():
                self.frames = frames_of(self.world, self.state, self.frames, mask)
            else:
                self.frames = frames_of(self.world, self.state)
            self._framed = self.state
        assert self.state is not None  # set by the first reset (mask all true)
        return self._observe(mask)

    @cached_property
    def _shared_preferences(self) -> list[RewardFunction]:
        """The reward functions whose preference is ``shared``, in scenario order."""
        out = []
        for reward in self.rewards.values():
            s = reward.scalarisation
            if s is not None and s.preference is not None and s.preference.shared:
                out.append(reward)
        return out

    def _apply_levels(self, mask: np.ndarray, *, fixed_too: bool = False) -> None:
        """Each group's sensor noise and dropout of the envs of ``mask`` (its agents' draws);
        a group whose levels are all numbers only with ``fixed_too`` (they never change)."""
        values = self.randomiser.values
        for group, pipeline, keys, drawn in zip(
            self.world.groups, self.pipelines, self._level_keys, self._levels_drawn, strict=True
        ):
            if not fixed_too and not drawn:
                continue
            noise = [[values[p][mask] for p in agent_noise] for agent_noise, _ in keys]
            dropout = [[values[p][mask] for p in agent_dropout] for _, agent_dropout in keys]
            s = len(group.sensors)
            pipeline.set_levels(
                np.repeat(mask, group.size),
                np.stack([np.reshape(x, (s, -1)) for x in noise], axis=2).reshape(s, -1),
                np.stack([np.reshape(x, (s, -1)) for x in dropout], axis=2).reshape(s, -1),
            )

    @cached_property
    def _level_keys(self) -> list[list[tuple[list[str], list[str]]]]:
        """Per group and agent, the randomiser paths of its sensors' noise std and dropout."""
        out = []
        for group in self.world.groups:
            per_agent = []
            for i in group.indices:
                agent = self.spec.scenario.agents[i]
                prefix = "sensors" if agent.sensors is None else f"scenario.agents.{i}.sensors"
                count = range(len(group.sensors))
                per_agent.append(
                    ([f"{prefix}.{k}.noise_std" for k in count],
                     [f"{prefix}.{k}.dropout" for k in count])
                )  # fmt: skip
            out.append(per_agent)
        return out

    @cached_property
    def _levels_drawn(self) -> list[bool]:
        """Per group, whether some noise std or dropout of its sensors is drawn (randomised)."""
        random = set(self.randomiser.random)
        return [
            not random.isdisjoint(p for noise, dropout in keys for p in noise + dropout)
            for keys in self._level_keys
        ]

    def _check_plant_factors(self) -> None:
        """Airframe factors other than 1 need dynamics that carry them (the quadrotor)."""
        from uavspec.sim.dynamics._quadrotor_kernel import PLANT_SCALE

        problems = []
        for group in self.world.groups:
            probe = group.dynamics.initial_state(np.zeros((1, 3)), np.zeros(1))
            if PLANT_SCALE in probe:
                continue
            for i in group.indices:
                for p in (f"scenario.agents.{i}.mass_scale", f"scenario.agents.{i}.thrust_scale"):
                    if p in self.randomiser.random or self.randomiser.parameters[p] != 1.0:
                        message = "these dynamics have no airframe factors; it must be 1"
                        problems.append(Problem(self.spec.name, 0, 0, p, message))
        if problems:
            raise SpecError(problems)

    # --- step -----------------------------------------------------------------------------

    def step(self, actions: Mapping[str, Action]) -> GameStep:
        """Advance every game one decision with ``actions`` (agent name -> (N, A) in [-1, 1];
        every agent, dead ones too: their actions are ignored). A goal-choice agent's action
        (a tuple action) is its flat (N, 1 + C) array, a goal index then its Box channels, or
        the tuple ``(index (N,), box (N, C))`` (gymnasium's batched Tuple)."""
        flat = {name: self._flat(name, a) for name, a in actions.items()}
        if self.backend is None:  # the backend in effect: no scope to enter
            return self._step(flat)
        with _jit.backend_scope(self.backend):
            return self._step(flat)

    def _flat(self, agent: str, action: Action) -> np.ndarray:
        """``action`` of ``agent`` as one array (a tuple action's index and Box joined)."""
        if isinstance(action, tuple):
            spaces = self.spaces.get(agent)
            if spaces is None or not spaces.goals or len(action) != 2:
                raise ValueError(
                    f"a tuple action is (goal index, box) of an agent with goal_choice, but "
                    f"got a tuple of {len(action)} for {agent!r}"
                )
            return flat_action(action[0], action[1])
        return np.asarray(action)

    def _step(self, actions: Mapping[str, np.ndarray]) -> GameStep:
        if self.state is None:
            raise RuntimeError("call reset() before step()")
        before, frames_before = self.state, self.frames
        after, paths = transition(self.world, before, actions, self.streams)
        frames = frames_of(self.world, after)
        end = terminal(self.world, after, frames, paths)
        self.state = self._framed = with_alive(after, end.alive)
        if self._reads_end_code:
            frames = self._with_end_codes(frames, end)
        self.frames = frames
        if self.schedule is not None:  # a game is one episode: count the running ones
            live = ~self.done
            self.schedule.record(np.count_nonzero(end.done & live), np.count_nonzero(live))
        self.done = self.done | end.done
        outcome = self._outcome_names[end.outcome]
        rewards, infos = self._rewards(frames_before, frames, end, outcome, before.alive)
        observation = self._observe(None)
        terminated, truncated = {}, {}
        for i, name in enumerate(self.agents):
            terminated[name], truncated[name] = end.terminated[:, i], end.truncated[:, i]
            infos[name].update(outcome=outcome, winner=end.winner, alive=end.alive[:, i])
        return GameStep(observation, rewards, terminated, truncated, infos)

    @cached_property
    def _reads_end_code(self) -> bool:
        """Some sensor reads how the game ended (:class:`~uavspec.sensors.game_end.GameEnd`)."""
        return any(s.reads_end_code for g in self.world.groups for s in g.sensors)

    def _with_end_codes(self, frames: tuple[Frame, ...], end: Terminal) -> tuple[Frame, ...]:
        """``frames`` with each row's :attr:`~uavspec.sim.types.Frame.end_code` of ``end``."""
        codes = end_codes(self.world, end)
        out = []
        for group, frame in zip(self.world.groups, frames, strict=True):
            rows = codes[:, list(group.indices)].T.reshape(-1)  # agent-major, as the group
            out.append(replace(frame, end_code=rows))
        return tuple(out)

    def _rewards(
        self,
        before: tuple[Frame, ...],
        after: tuple[Frame, ...],
        end: Terminal,
        outcome: np.ndarray,
        alive: np.ndarray,
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Each agent's reward from its rows' transition (with the game's ``outcome`` names);
        0 after its death step."""
        control_period = self.spec.scenario.physics.control_period
        max_steps = self.spec.termination.max_steps
        rewards, infos = {}, {}
        decided = end.outcome != 0  # code 0: running
        everyone_alive = bool(alive.all())
        for g, group in enumerate(self.world.groups):
            for k, (name, i) in enumerate(zip(group.agents, group.indices, strict=True)):
                events = agent_events(group, end.events[g], k)
                game = _built(  # GameResult(...) and Transition(...), without their __init__
                    GameResult,
                    {"team": self.teams[name], "outcome": outcome, "winner": end.winner,
                     "collided": end.collided[:, i], "decided": decided},
                )  # fmt: skip
                transition_k = _built(
                    Transition,
                    {"before": agent_frame(group, before[g], k),
                     "after": agent_frame(group, after[g], k), "events": events,
                     "control_period": control_period, "max_steps": max_steps, "game": game},
                )  # fmt: skip
                out = self.rewards[name](transition_k)
                reward, terms, vector = out.reward, out.terms, out.vector
                if not everyone_alive and not alive[:, i].all():
                    dead = ~alive[:, i]
                    reward, vector = _zeroed(reward, dead), _zeroed(vector, dead)
                    terms = {t: _zeroed(v, dead) for t, v in terms.items()}
                ended = end.terminated[:, i] | end.truncated[:, i]
                code = _event_codes(events, ended, end.collided[:, i], self._zeros)
                rewards[name] = reward
                infos[name] = {
                    "reward_terms": terms,
                    "reward_vector": vector,
                    "event": _EVENT_NAMES[code],
                }
        return {n: rewards[n] for n in self.agents}, {n: infos[n] for n in self.agents}

    # --- views ----------------------------------------------------------------------------

    def scheduled(self) -> dict[str, np.ndarray]:
        """Each scheduled path -> (N,) the segment index its game was drawn from (empty
        without a schedule); :attr:`schedule` holds the counts (finished games, steps)."""
        return {} if self.schedule is None else self.schedule.current()

    def randomised(self) -> dict[str, np.ndarray]:
        """The current per-env values of every randomised (or scheduled) parameter."""
        return self.randomiser.current()

    def _observe(self, reset_mask: np.ndarray | None) -> Obs:
        """Every agent's observation of the current frames (after a reset of ``reset_mask``)."""
        out: Obs = {}
        for group, pipeline, frame in zip(
            self.world.groups, self.pipelines, self.frames, strict=True
        ):
            if reset_mask is None:
                obs = pipeline.observe(frame)
            else:
                rows = reset_mask if group.size == 1 else np.repeat(reset_mask, group.size)
                obs = pipeline.reset(frame, rows)
            for k, name in enumerate(group.agents):
                mine = obs if group.size == 1 else obs[group.rows(self.num_envs, k)]
                weights = self.rewards[name].observed_weights()
                if weights is not None:
                    mine = np.concatenate([mine, weights.astype(np.float32)], axis=1)
                out[name] = mine
        return {n: out[n] for n in self.agents}

    def positions(self) -> dict[str, np.ndarray]:
        """Agent name -> (N, 3) position [m] now."""
        from uavspec.sim.world import bodies

        if self.state is None:
            raise RuntimeError("call reset() before reading positions")
        return {n: b.position for n, b in bodies(self.world, self.state).items()}

    def points_of_interest(self) -> np.ndarray | None:
        """(N, K, 3) points of interest [m] of the games now (``scenario.points``); None
        without them."""
        if self.state is None:
            raise RuntimeError("call reset() before reading points")
        return None if self.state.points is None else self.state.points.copy()

    def view(self, agent: str) -> GameView:
        """What a policy of ``agent`` may read of the N games now: every body, the target, the
        agent's action channels (its group's ``scene.action_names``) and the alive masks."""
        from uavspec.policies.base import GameView
        from uavspec.sim.world import bodies

        if self.state is None:
            raise RuntimeError("call reset() before reading a view")
        if agent not in self.agents:
            raise KeyError(f"no agent named {agent!r}; agents: {', '.join(self.agents)}")
        group = self.world.groups[self.world.place(agent)[0]]
        alive = {name: self.state.alive[:, i] for i, name in enumerate(self.agents)}
        return GameView(
            agent,
            bodies(self.world, self.state),
            self.state.target,
            group.scene.action_names,
            alive,
        )


def _event_codes(
    events: Events, ended: np.ndarray, collided: np.ndarray, zeros: np.ndarray
) -> np.ndarray:
    """(N,) int64 an agent's own ``event`` code (:data:`GAME_EVENTS`): where its episode
    ``ended``, its first event (:meth:`Events.outcome_codes`), else 0; ``crash_agent`` where
    it ``collided`` (N,) and no event holds. ``zeros`` (N,) int64 is returned when every code
    is 0 (a shared array: callers index it, never write it)."""
    if not ended.any() and not collided.any():
        return zeros
    if _jit.backend() == "numba":
        return _terminal_kernel.event_codes(
            events.success, events.crash_ground, events.crash_obstacle, events.out_of_bounds,
            events.timeout, ended, collided, _CRASH_AGENT,
        )  # fmt: skip
    code = np.where(ended, events.outcome_codes(), 0)
    return np.where(collided & (code == 0), _CRASH_AGENT, code)


def _zeroed(values: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """A copy of ``values`` (N, ...) with the ``rows`` (N,) bool set to 0."""
    out = np.array(values, dtype=np.float64)
    out[rows] = 0.0
    return out


class _Compiled(NamedTuple):
    """What :func:`compiled_spaces` reads of a compiled agent."""

    sensors: list[Any]
    action_names: tuple[str, ...]


def action_space(spaces: AgentSpaces) -> Any:
    """The gymnasium action space of one agent: a Box of its channels (each in [-1, 1]), or
    with a goal choice ``Tuple((Discrete(K), Box(-1, 1, (C,))))``."""
    import gymnasium

    box = gymnasium.spaces.Box(-1.0, 1.0, (len(spaces.box_names),), np.float32)
    if not spaces.goals:
        return box
    return gymnasium.spaces.Tuple((gymnasium.spaces.Discrete(len(spaces.goals)), box))


def gymnasium_spaces(
    spaces: Mapping[str, AgentSpaces],
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Agent -> its gymnasium observation Box and action space (:func:`action_space`)."""
    import gymnasium

    observations = {
        a: gymnasium.spaces.Box(
            s.observation_low, s.observation_high, (s.observation_size,), np.float32
        )
        for a, s in spaces.items()
    }
    return observations, {a: action_space(s) for a, s in spaces.items()}


__all__ = ["Action", "BatchedGame", "GameStep", "action_space", "gymnasium_spaces", "teams_of"]
