"""Cross-field checks of several agents: teams, game outcomes, relative sensors, game terms.

The one-agent env (``BatchedSim``, ``uavspec run``) refuses several agents and teams
(:func:`uavspec.spec._checks.single_agent`), outcomes and the reward terms that read the
game's outcome (``needs_game``: capture, team_outcome); a spec loaded for the multi-agent game
(``several_agents=True``) accepts them. Both check that every body an outcome, a relative
sensor or a term between agents names exists (a ``between`` field of any sensor or term:
``self``, ``target`` or an agent), and a ``capture`` term's outcome.
"""

from __future__ import annotations

from uavspec.errors import Problem, did_you_mean
from uavspec.rewards._common import SELF
from uavspec.sensors.relative import TARGET
from uavspec.sim.outcomes import TIE
from uavspec.spec._yaml import KeyPath, SourceMap
from uavspec.spec.models import Spec


def teams(spec: Spec) -> dict[str, list[str]]:
    """Team name -> its agents' names, in agent order; an agent without ``team`` is a team of
    its own, named after it."""
    out: dict[str, list[str]] = {}
    for agent in spec.scenario.agents:
        out.setdefault(agent.team or agent.name, []).append(agent.name)
    return out


def _name_problem(
    name: str, known: list[str], what: str, path: KeyPath, sources: SourceMap
) -> list[Problem]:
    if name in known:
        return []
    message = (
        f"{what} must be one of {', '.join(map(repr, known))}, but got {name!r}"
        f"{did_you_mean(name, known)}"
    )
    return [sources.problem(path, message, at_value=True)]


def outcome_problems(spec: Spec, sources: SourceMap) -> list[Problem]:
    """Every outcome's bodies are agents (or ``target``), its winner a team or ``tie``, its
    name unique."""
    agents = [a.name for a in spec.scenario.agents]
    winners = [*teams(spec), TIE]
    problems: list[Problem] = []
    seen: set[str] = set()
    for i, outcome in enumerate(spec.outcomes):
        path: KeyPath = ("outcomes", i)
        if hasattr(outcome, "between"):
            if getattr(outcome, "kind", None) == "collision":
                known, what = list(dict.fromkeys([*agents, *teams(spec)])), "an agent or team"
            else:
                known, what = [*agents, TARGET], "a body"
            for k, body in enumerate(outcome.between):
                where = (*path, "between", k)
                problems += _name_problem(body, known, what, where, sources)
            if outcome.between[0] == outcome.between[1]:
                message = f"between must name two different bodies, but got {outcome.between}"
                problems.append(sources.problem((*path, "between"), message))
        if hasattr(outcome, "body"):
            problems += _name_problem(outcome.body, agents, "body", (*path, "body"), sources)
        problems += _name_problem(outcome.winner, winners, "winner", (*path, "winner"), sources)
        name = outcome.name or str(getattr(outcome, "kind", ""))
        if name in seen:
            message = f"duplicate outcome name {name!r}; give each outcome a unique 'name'"
            problems.append(sources.problem(path, message))
        seen.add(name)
    return problems


def relative_sensor_problems(spec: Spec, sources: SourceMap) -> list[Problem]:
    """A relative sensor or a closing_speed term reads another agent, or the target; every
    sensor or term with a ``between`` field names two bodies (:func:`between_problems`)."""
    names = [a.name for a in spec.scenario.agents]
    problems: list[Problem] = []
    for j, agent in enumerate(spec.scenario.agents):
        prefix: KeyPath = (
            ("sensors",) if agent.sensors is None else ("scenario", "agents", j, "sensors")
        )
        others = [n for n in names if n != agent.name] + [TARGET]
        for k, sensor in enumerate(spec.agent_sensors(j)):
            problems += between_problems(spec, agent.name, sensor, (*prefix, k), sources)
            if getattr(sensor, "kind", None) != "relative":
                continue
            what = f"other (of agent {agent.name!r})"
            problems += _name_problem(sensor.other, others, what, (*prefix, k, "other"), sources)
        terms: KeyPath = (
            ("rewards",) if agent.rewards is None else ("scenario", "agents", j, "rewards")
        )
        for k, term in enumerate(spec.agent_rewards(j).terms):
            where = (*terms, "terms", k)
            problems += between_problems(spec, agent.name, term, where, sources)
            kind = getattr(term, "kind", None)
            body_fields = {"formation": "follower", "jammer_alignment": "by"}
            if kind in body_fields:  # the agent whose distance, or cone, the term reads
                field = body_fields[str(kind)]
                body = getattr(term, field, SELF)
                if body != SELF:
                    what = f"{field} (of agent {agent.name!r})"
                    problems += _name_problem(body, names, what, (*where, field), sources)
            if kind in ("closing_speed", "agent_distance"):
                what = f"other (of agent {agent.name!r})"
                other = str(getattr(term, "other", ""))
                known = others if kind == "closing_speed" else others[:-1]  # no target
                problems += _name_problem(other, known, what, (*where, "other"), sources)
    return problems


def between_problems(
    spec: Spec, agent: str, config: object, path: KeyPath, sources: SourceMap
) -> list[Problem]:
    """The bodies of a sensor's or a reward term's ``between`` (if it has one): ``self``,
    ``target``, or an agent of the game; a scenario of one agent has no other agent to read
    (its frames carry none), so there only ``self`` and ``target`` are bodies."""
    between = getattr(config, "between", None)
    if between is None:
        return []
    agents = [a.name for a in spec.scenario.agents]
    known = [SELF, TARGET, *(agents if len(agents) > 1 else [])]
    what = f"a body (of agent {agent!r})"
    problems: list[Problem] = []
    for k, body in enumerate(between):
        problems += _name_problem(str(body), known, what, (*path, "between", k), sources)
    if len(between) == 2 and between[0] == between[1]:
        message = f"between must name two different bodies, but got {list(between)}"
        problems.append(sources.problem((*path, "between"), message))
    return problems


def game_term_problems(spec: Spec, sources: SourceMap, *, several_agents: bool) -> list[Problem]:
    """Terms that read the game's outcome (``needs_game``) are the multi-agent game's; a
    ``capture`` term names an outcome the game has."""
    from uavspec.rewards.registry import REWARD_TERMS
    from uavspec.sim.world import ALL_ENDED, ELIMINATED, TIMEOUT

    outcomes = [o.name or str(getattr(o, "kind", "")) for o in spec.outcomes]
    outcomes += [*([ELIMINATED] if spec.termination.elimination else []), ALL_ENDED, TIMEOUT]
    problems: list[Problem] = []
    for j, agent in enumerate(spec.scenario.agents):
        terms: KeyPath = (
            ("rewards",) if agent.rewards is None else ("scenario", "agents", j, "rewards")
        )
        for k, term in enumerate(spec.agent_rewards(j).terms):
            kind = str(getattr(term, "kind", ""))
            if kind not in REWARD_TERMS.names() or not REWARD_TERMS.get(kind).needs_game:
                continue
            where: KeyPath = (*terms, "terms", k)
            if not several_agents:
                message = (
                    f"reward term {kind!r} reads the game's outcome, which only the multi-agent "
                    "game has (uavspec.envs.game.BatchedGame, a spec loaded with "
                    "several_agents=True); the one-agent env has none"
                )
                problems.append(sources.problem((*where, "kind"), message, at_value=True))
            elif kind == "capture":
                name = str(getattr(term, "outcome", ""))
                what = f"outcome (of agent {agent.name!r})"
                problems += _name_problem(name, outcomes, what, (*where, "outcome"), sources)
        if several_agents:
            continue
        prefix: KeyPath = (
            ("sensors",) if agent.sensors is None else ("scenario", "agents", j, "sensors")
        )
        for k, sensor in enumerate(spec.agent_sensors(j)):
            if getattr(sensor, "kind", None) == "game_end":
                message = (
                    "sensor 'game_end' reads how a game ended, which only the multi-agent game "
                    "has (a spec loaded with several_agents=True); the one-agent env has none"
                )
                problems.append(sources.problem((*prefix, k, "kind"), message, at_value=True))
    return problems


def plays_games(spec: Spec) -> bool:
    """Whether an algorithm entry of ``spec`` trains roles in games (``kind: independent``):
    then several agents, teams and outcomes are the study's, not a mistake."""
    from uavspec.algos.registry import ALGORITHM_CONFIGS

    return any(
        a.kind in ALGORITHM_CONFIGS and getattr(ALGORITHM_CONFIGS.get(a.kind), "plays_games", False)
        for a in spec.algorithms
    )


def is_game(spec: Spec) -> bool:
    """Several agents, a team or an outcome: ``spec`` is played as a game."""
    agents = spec.scenario.agents
    return len(agents) > 1 or any(a.team for a in agents) or bool(spec.outcomes)


def role_problems(spec: Spec, sources: SourceMap) -> list[Problem]:
    """The roles of each game algorithm name agents and teams of the scenario, and cover
    every agent once; one-agent algorithms are refused on a game (they would train one)."""
    from uavspec.algos.registry import ALGORITHM_CONFIGS

    agents = [a.name for a in spec.scenario.agents]
    known_teams = teams(spec)
    problems: list[Problem] = []
    for i, algorithm in enumerate(spec.algorithms):
        if algorithm.kind not in ALGORITHM_CONFIGS:
            continue  # reported by algorithm_configs
        if not getattr(ALGORITHM_CONFIGS.get(algorithm.kind), "plays_games", False):
            several = len(agents) > 1 or any(a.team for a in spec.scenario.agents)
            if several and algorithm.enabled:
                message = (
                    f"{algorithm.kind} trains one agent, but this scenario is a game of "
                    f"{len(agents)} agents: train them in roles (kind: independent, roles: ...)"
                )
                problems.append(sources.problem(("algorithms", i, "kind"), message, at_value=True))
            continue
        roles = algorithm.hyperparameters.get("roles")
        if not isinstance(roles, dict):
            continue  # reported by algorithm_configs
        claimed: dict[str, str] = {}
        for role, entry in roles.items():
            if not isinstance(entry, dict):
                continue
            path: KeyPath = ("algorithms", i, "roles", role)
            names: list[str] = []
            if isinstance(entry.get("agents"), list):
                for k, name in enumerate(entry["agents"]):
                    problems += _name_problem(
                        str(name), agents, "an agent", (*path, "agents", k), sources
                    )
                    names.append(str(name))
            elif isinstance(entry.get("team"), str):
                problems += _name_problem(
                    entry["team"], list(known_teams), "team", (*path, "team"), sources
                )
                names = known_teams.get(entry["team"], [])
            for name in names:
                if name in claimed:
                    message = f"agent {name!r} is in roles {claimed[name]!r} and {role!r}"
                    problems.append(sources.problem(path, message))
                claimed[name] = role
        missing = [a for a in agents if a not in claimed]
        if missing:
            message = (
                f"agents {', '.join(map(repr, missing))} have no role: every agent needs a "
                "learner (`algorithm`) or a fixed `policy`"
            )
            problems.append(sources.problem(("algorithms", i, "roles"), message))
    return problems


def game_stage_problems(spec: Spec, sources: SourceMap) -> list[Problem]:
    """A game's stages end at their budget: ``advance`` reads one agent's training episodes."""
    if not plays_games(spec) or spec.curriculum is None:
        return []
    return [
        sources.problem(
            ("curriculum", "stages", i, "advance"),
            "advance reads one agent's training episodes; the stages of a game end at their "
            "budget (leave advance out)",
        )
        for i, stage in enumerate(spec.curriculum.stages)
        if stage.advance is not None
    ]


def points_problems(spec: Spec, sources: SourceMap, *, several_agents: bool) -> list[Problem]:
    """``scenario.points`` is a game's; the ``points`` sensor, the ``points_visited`` term and
    the ``all_visited`` outcome need it."""
    problems: list[Problem] = []
    has_points = spec.scenario.points is not None
    if has_points and not several_agents:
        message = (
            "points of interest are played by the multi-agent game only (a spec loaded with "
            "several_agents=True, or with a game algorithm); the one-agent env has none"
        )
        problems.append(sources.problem(("scenario", "points"), message))
    if has_points:
        return problems
    need = "needs scenario.points (the points of interest to visit)"
    for j, agent in enumerate(spec.scenario.agents):
        prefix: KeyPath = (
            ("sensors",) if agent.sensors is None else ("scenario", "agents", j, "sensors")
        )
        for k, sensor in enumerate(spec.agent_sensors(j)):
            if getattr(sensor, "kind", None) == "points":
                problems.append(sources.problem((*prefix, k, "kind"), f"sensor 'points' {need}"))
        terms: KeyPath = (
            ("rewards",) if agent.rewards is None else ("scenario", "agents", j, "rewards")
        )
        for k, term in enumerate(spec.agent_rewards(j).terms):
            if getattr(term, "kind", None) == "points_visited":
                where = (*terms, "terms", k, "kind")
                problems.append(sources.problem(where, f"reward term 'points_visited' {need}"))
    for i, outcome in enumerate(spec.outcomes):
        if getattr(outcome, "kind", None) == "all_visited":
            problems.append(
                sources.problem(("outcomes", i, "kind"), f"outcome 'all_visited' {need}")
            )
    return problems


def goal_choice_problems(spec: Spec, sources: SourceMap, *, several_agents: bool) -> list[Problem]:
    """A ``goal_choice`` (a tuple action) is a game's, drives dynamics with an unlocked
    ``heading`` channel, and names bodies of the scenario other than its own agent."""
    from uavspec.sim.dynamics import DYNAMICS
    from uavspec.sim.goals import HEADING

    agents = [a.name for a in spec.scenario.agents]
    problems: list[Problem] = []
    for j, agent in enumerate(spec.scenario.agents):
        choice = agent.goal_choice
        if choice is None:
            continue
        path: KeyPath = ("scenario", "agents", j, "goal_choice")
        if not several_agents:
            message = (
                "goal_choice (a tuple action) is played by the multi-agent game only (a spec "
                "loaded with several_agents=True, or with a game algorithm such as maddpg); "
                "the one-agent env takes Box actions"
            )
            problems.append(sources.problem(path, message))
        kind = getattr(agent.dynamics, "kind", "?")
        channels = DYNAMICS.get(kind)(agent.dynamics).action_names
        if HEADING not in channels:
            message = (
                f"goal_choice sets the dynamics' {HEADING!r} channel, but {kind} here has "
                f"channels {', '.join(channels)} (use fixed_wing_planar with control: heading)"
            )
            problems.append(sources.problem(("scenario", "agents", j, "dynamics"), message))
        if HEADING in spec.actions.locked:
            message = f"goal_choice sets the {HEADING!r} channel: it cannot be locked"
            problems.append(sources.problem(("actions", "locked"), message))
        others = [a for a in agents if a != agent.name]
        for k, goal in enumerate(choice.goals):
            where: KeyPath = (*path, "goals", k)
            problems += _name_problem(
                goal.body, [*others, TARGET], "a body (another agent or target)",
                (*where, "body"), sources,
            )  # fmt: skip
            if goal.behind > 0:
                problems += _name_problem(
                    goal.toward, [*agents, TARGET], "a body", (*where, "toward"), sources
                )
                if goal.toward == goal.body:
                    message = f"toward must differ from body ({goal.body!r}) to set a line"
                    problems.append(sources.problem((*where, "toward"), message))
    problems += _independent_goal_problems(spec, sources)
    return problems


def _independent_goal_problems(spec: Spec, sources: SourceMap) -> list[Problem]:
    """The roles of ``kind: independent`` (one-agent learners, fixed policies) take Box
    actions: none may play an agent with a goal choice."""
    goal_agents = {a.name for a in spec.scenario.agents if a.goal_choice is not None}
    if not goal_agents:
        return []
    known_teams = teams(spec)
    problems: list[Problem] = []
    for i, algorithm in enumerate(spec.algorithms):
        roles = algorithm.hyperparameters.get("roles")
        if algorithm.kind != "independent" or not algorithm.enabled or not isinstance(roles, dict):
            continue
        for role, entry in roles.items():
            if not isinstance(entry, dict):
                continue
            names = entry.get("agents") or known_teams.get(str(entry.get("team")), [])
            hit = sorted(goal_agents & {str(n) for n in names})
            if hit:
                message = (
                    f"agent {hit[0]!r} has a tuple action (goal_choice), but independent roles "
                    "take Box actions: train it with kind: maddpg (centralised: false for "
                    "independent DDPG learners)"
                )
                problems.append(sources.problem(("algorithms", i, "roles", role), message))
    return problems


def shared_preference_problems(spec: Spec, sources: SourceMap) -> list[Problem]:
    """The agents whose preference is ``shared`` (one theta per game) have equal
    preferences."""
    shared = []
    for j, agent in enumerate(spec.scenario.agents):
        scalarisation = spec.agent_rewards(j).scalarisation
        preference = None if scalarisation is None else scalarisation.preference
        if preference is not None and preference.shared:
            base: KeyPath = ("rewards",) if agent.rewards is None else ("scenario", "agents", j)
            if agent.rewards is not None:
                base = (*base, "rewards")
            shared.append((preference, (*base, "scalarisation", "preference")))
    if not shared:
        return []
    first = shared[0][0]
    return [
        sources.problem(
            where,
            "a shared preference must equal every other agent's shared preference (one theta "
            f"per game), but got {other.model_dump()} and {first.model_dump()}",
        )
        for other, where in shared[1:]
        if other != first
    ]


def game_checks(spec: Spec, sources: SourceMap, *, several_agents: bool) -> list[Problem]:
    """The checks of this module; without ``several_agents``, ``outcomes`` are refused."""
    problems = outcome_problems(spec, sources) + relative_sensor_problems(spec, sources)
    problems += goal_choice_problems(spec, sources, several_agents=several_agents)
    problems += shared_preference_problems(spec, sources)
    problems += points_problems(spec, sources, several_agents=several_agents)
    problems += role_problems(spec, sources) + game_stage_problems(spec, sources)
    problems += game_term_problems(spec, sources, several_agents=several_agents)
    if spec.outcomes and not several_agents:
        message = (
            "outcomes are played by the multi-agent game only (uavspec.envs.game.BatchedGame, "
            "a spec loaded with several_agents=True); the one-agent env would ignore them"
        )
        problems.append(sources.problem(("outcomes",), message))
    return problems
