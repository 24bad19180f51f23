"""Independent learners in the same games: the coordinator owns the rollout.

Each step every member acts for its agents (learners explore through their trainer's
``act``; fixed policies act deterministically), the games advance once, and each learner
``record``s its rows and ``learn``s when its algorithm says it is ``ready`` (a PPO rollout is
full, an off-policy training phase is due). One learner's data never enter another's.

A dead agent's rows until its game ends are fed to its learner as terminal steps with reward
0 (no value is bootstrapped past a death), are not counted as episodes and are kept out of
learning (``valid``: no replay entry, no PPO sample); the step it died in is learned from.

Training stops at ``total_timesteps`` game steps, or once ``total_games`` games have finished.

Logs: ``logdir/games.jsonl`` has one line per finished game, in the order they finished
(``game``, ``step`` (game steps when it finished), ``outcome``, ``winner``, ``length``
(decisions), ``returns``: agent -> its undiscounted return, unscaled, and ``terms``: agent ->
reward term -> its weighted sum over the game);
``logdir/metrics.jsonl`` and TensorBoard hold the game's metrics (``charts/win_rate/
<team>``, ``charts/tie_rate``, ``charts/outcomes/<name>``, each role's ``<role>/charts/
episodic_return`` and ``<role>/charts/success_rate`` = its team's win rate) and the
evaluations (``eval/win_rate/<team>``, ..., ``eval/success_rate``: the first learning role's
team's win rate); ``logdir/roles/<role>/`` holds each learner's own
(losses, returns) under the one-agent names, so TensorBoard overlays the roles.
``checkpoint.pt`` holds every learner (:mod:`uavspec.algos.independent.checkpoint`).
"""

from __future__ import annotations

import contextlib
import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import psutil

from uavspec.algos.api import MakeEnv, OnEval, TrainResult
from uavspec.algos.common.checkpoint import CHECKPOINT_FILE, load_checkpoint, save_checkpoint
from uavspec.algos.common.logger import RunLogger
from uavspec.algos.common.seeding import EVAL_SEED_OFFSET, set_determinism
from uavspec.algos.independent.checkpoint import fixed_policy, role_payloads
from uavspec.algos.independent.config import IndependentConfig
from uavspec.algos.independent.games import (
    evaluation_metrics,
    game_metrics,
    play_evaluation,
    views,
)
from uavspec.algos.independent.members import (
    Fixed,
    Learner,
    build_learner,
    member_groups,
    stack_infos,
    stack_rows,
)
from uavspec.envs.multi_vector import GAME, GameVectorEnv
from uavspec.errors import CompatibilityError, DivergenceError

GAMES_FILE = "games.jsonl"


def member_seed(seed: int, index: int) -> int:
    """The training seed of member ``index`` (0: the game's seed itself)."""
    if index == 0:
        return seed
    return int(np.random.SeedSequence([seed, index]).generate_state(1)[0])


class Trainer:
    """See the module docstring and :func:`uavspec.algos.train` for the arguments."""

    def __init__(
        self,
        config: IndependentConfig,
        make_env: MakeEnv,
        *,
        seed: int,
        logdir: Path,
        total_timesteps: int | None,
        device: str,
        eval_every: int | None,
        on_eval: OnEval | None,
        progress: bool,
        eval_at_start: bool = False,
    ) -> None:
        self.config, self.seed, self.logdir = config, seed, logdir
        self.make_env, self.eval_every, self.on_eval = make_env, eval_every, on_eval
        self.progress, self.eval_at_start = progress, eval_at_start
        self.total_timesteps = total_timesteps or config.total_timesteps
        self.device = device
        set_determinism(config.torch_threads)
        env = make_env(config.num_envs, seed)
        if not isinstance(env, GameVectorEnv):
            raise CompatibilityError(
                "independent learners play games: the spec needs several agents "
                f"(make_env gave a {type(env).__name__})"
            )
        self.env: GameVectorEnv = env
        self.teams = sorted(set(env.teams.values()))
        self.eval_env: GameVectorEnv | None = None
        self.members: list[Learner | Fixed] = self._members()
        self.learners = [m for m in self.members if isinstance(m, Learner)]
        self.global_step = 0
        self.finished_games: list[tuple[str, str]] = []
        self.last_eval: dict[str, float] = {}
        self.logger = RunLogger(logdir, config.model_dump(mode="json"))
        self.game_returns = np.zeros((env.num_envs, len(env.agents)))
        self.game_lengths = np.zeros(env.num_envs, dtype=np.int64)
        self.game_terms: dict[str, dict[str, np.ndarray]] = {}  # agent -> term -> (N,) sums
        self.in_play = {a: np.ones(env.num_envs, dtype=bool) for a in env.agents}  # this step
        self.games_log = (logdir / GAMES_FILE).open("w", encoding="utf-8")

    # --- members ------------------------------------------------------------------------

    def _members(self) -> list[Learner | Fixed]:
        env = self.env
        out: list[Learner | Fixed] = []
        for name, group, role_name in member_groups(env, self.config.roles):
            role = self.config.roles[role_name]
            if role.policy is not None:
                out.append(Fixed(name, group, fixed_policy(role.policy, group, env, self)))
                continue
            k = len(group)
            config = role.learner_config(num_envs=env.num_envs * k)
            out.append(
                build_learner(
                    name,
                    group,
                    config,
                    env,
                    seed=member_seed(self.seed, len(out)),
                    logdir=self.logdir / "roles" / name,
                    total_timesteps=self.total_timesteps * k,
                    device=self.device,
                )
            )
        return out

    def load_initial(self, path: Path) -> None:
        """Start every learner from its role in a game checkpoint (``init_from``); a learner
        whose role the checkpoint lacks starts fresh. CompatibilityError for a one-agent
        checkpoint or a role whose sizes or algorithm differ."""
        payloads = role_payloads(load_checkpoint(path), path)
        for learner in self.learners:
            payload = payloads.get(learner.name)
            if payload is not None:
                try:
                    learner.trainer.load_payload(payload)
                except CompatibilityError as error:
                    raise CompatibilityError(f"role {learner.name!r}: {error}") from None

    # --- the loop -----------------------------------------------------------------------

    def train(self) -> TrainResult:
        if self.eval_at_start:
            self._evaluate(0, at_start=True)
        obs, _ = self.env.reset(seed=self.seed)
        for learner in self.learners:
            learner.trainer.obs = learner.trainer.observe(stack_rows(obs, learner.agents))
        every = self.eval_every
        next_eval, next_log = every or 0, self.config.log_every
        stopped, evaluated = False, False
        start = time.perf_counter()
        psutil.cpu_percent(None)
        with _progress(self.progress, self.total_timesteps) as advance:
            while self.global_step < self.total_timesteps and not self._games_done():
                obs = self._step(obs)
                last = self.global_step >= self.total_timesteps or self._games_done()
                if self.global_step >= next_log or last:
                    while next_log <= self.global_step:
                        next_log += self.config.log_every
                    self._log(start)
                    advance(self.global_step, self._recent_win_rates())
                if every is not None and self.global_step >= next_eval:
                    while next_eval <= self.global_step:
                        next_eval += every
                    evaluated = True
                    if not self._evaluate(self.global_step):
                        stopped = True
                        break
            if every is not None and not evaluated:
                self._evaluate(self.global_step)
        final = {**self._recent(), **self.last_eval, "global_step": float(self.global_step)}
        checkpoint = self.save(self.logdir / CHECKPOINT_FILE)
        self.logger.close(final)
        for learner in self.learners:
            learner.trainer.logger.close(
                {**learner.trainer.tracker.recent_metrics(), "global_step": self.global_step}
            )
        return TrainResult(
            checkpoint=checkpoint,
            metrics=self.logger.metrics_path,
            final_metrics=final,
            stopped_early=stopped,
            perf=self.logger.perf_path,
        )

    def _step(self, obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        fixed_agents = [
            a for m in self.members if isinstance(m, Fixed) and m.needs_view for a in m.agents
        ]
        now = views(self.env, fixed_agents) if fixed_agents else {}
        actions: dict[str, np.ndarray] = {}
        for member in self.members:
            actions.update(member.act(obs, now))
        next_obs, rewards, terminated, truncated, infos = self.env.step(actions)
        n = self.env.num_envs
        for learner in self.learners:
            self._feed(learner, next_obs, rewards, terminated, truncated, infos, n)
        restarted = infos[GAME]["done"]  # a game that ended starts again with everyone in play
        self.in_play = {a: infos[a]["alive"] | restarted for a in self.env.agents}
        self.global_step += n
        self._count_games(rewards, infos)
        return next_obs

    def _count_games(self, rewards: dict[str, np.ndarray], infos: dict[str, Any]) -> None:
        """Add the step's rewards (and each term's) to each game's returns; log and reset the
        games that ended."""
        agents, game = self.env.agents, infos[GAME]
        self.game_returns += np.stack([rewards[a] for a in agents], axis=1)
        self.game_lengths += 1
        for a in agents:
            sums = self.game_terms.setdefault(a, {})
            for term, value in (infos[a].get("reward_terms") or {}).items():
                sums[term] = sums.get(term, 0.0) + np.asarray(value, dtype=np.float64)
        for i in np.flatnonzero(game["done"]):
            winner, outcome = str(game["winner"][i]), str(game["outcome"][i])
            self.finished_games.append((winner, outcome))
            line = {
                "game": len(self.finished_games) - 1,
                "step": self.global_step,
                "outcome": outcome,
                "winner": winner,
                "length": int(self.game_lengths[i]),
                "returns": {a: float(r) for a, r in zip(agents, self.game_returns[i], strict=True)},
                "terms": {a: {t: float(v[i]) for t, v in self.game_terms.get(a, {}).items()}
                          for a in agents},
            }  # fmt: skip
            self.games_log.write(json.dumps(line, sort_keys=True) + "\n")
            self.game_returns[i] = 0.0
            self.game_lengths[i] = 0
            for sums in self.game_terms.values():
                for value in sums.values():
                    value[i] = 0.0
        self.games_log.flush()

    def _games_done(self) -> bool:
        """The game budget ``total_games`` is reached."""
        budget = self.config.total_games
        return budget is not None and len(self.finished_games) >= budget

    def _feed(
        self,
        learner: Learner,
        next_obs: dict[str, np.ndarray],
        rewards: dict[str, np.ndarray],
        terminated: dict[str, np.ndarray],
        truncated: dict[str, np.ndarray],
        infos: dict[str, Any],
        n: int,
    ) -> None:
        agents, trainer = learner.agents, learner.trainer
        alive = stack_rows({a: infos[a]["alive"] for a in agents}, agents)
        played = stack_rows({a: self.in_play[a] for a in agents}, agents)
        reward = stack_rows(rewards, agents).astype(np.float64)
        term = stack_rows(terminated, agents)
        trunc = stack_rows(truncated, agents)
        mine = stack_infos(infos, agents, n)
        trainer.tracker.step(reward, term | trunc, mine)
        if not alive.all():
            trainer.tracker.lengths[~alive] -= 1  # a dead agent's steps are no episode's
        trainer.global_step += reward.shape[0]
        trainer.record(
            stack_rows(next_obs, agents), reward, term | ~alive, trunc & alive, mine, played
        )
        if trainer.ready():
            metrics = trainer.learn()
            for name, value in metrics.items():
                if not math.isfinite(value) and name != "losses/explained_variance":
                    raise DivergenceError(
                        f"role {learner.name!r}: {name} is {value} at step {self.global_step}; "
                        "lower its learning rate or check its rewards"
                    )
                learner.losses.setdefault(name, []).append(value)

    # --- logging and evaluation ------------------------------------------------------------

    def _recent(self) -> dict[str, float]:
        """The game metrics of the last 100 finished games and each role's recent episodes."""
        recent = self.finished_games[-100:]
        out = game_metrics([w for w, _ in recent], [o for _, o in recent], self.teams, "charts/")
        for learner in self.learners:
            for name, value in learner.trainer.tracker.recent_metrics().items():
                if name in ("charts/episodic_return", "charts/success_rate"):
                    out[f"{learner.name}/{name}"] = value
        return out

    def _recent_win_rates(self) -> str:
        recent = self.finished_games[-100:]
        if not recent:
            return "-"
        rates = game_metrics([w for w, _ in recent], [o for _, o in recent], self.teams, "")
        return " ".join(f"{t} {rates[f'win_rate/{t}']:.0%}" for t in self.teams)

    def _schedule_metrics(self) -> dict[str, float]:
        """``charts/schedule/<path>``: the current segment of each path of a stage's
        parameter_schedule (none without one)."""
        schedule = self.env.game.schedule
        if schedule is None:
            return {}
        return {f"charts/schedule/{p}": float(schedule.segment(p)) for p in schedule.paths}

    def _log(self, start: float) -> None:
        elapsed = time.perf_counter() - start
        metrics = {**self._recent(), **self._schedule_metrics()}
        metrics["perf/sps"] = self.global_step / max(elapsed, 1e-9)
        metrics["perf/wall_time_s"] = elapsed
        metrics["perf/cpu_percent"] = float(psutil.cpu_percent(None))
        self.logger.log(self.global_step, metrics)
        for learner in self.learners:
            trainer = learner.trainer
            own = {k: float(np.mean(v)) for k, v in learner.losses.items()}
            learner.losses.clear()
            own.update(trainer.tracker.pop_metrics())
            own["perf/sps"] = trainer.global_step / max(elapsed, 1e-9)
            trainer.logger.log(trainer.global_step, own)

    def _evaluate(self, step: int, *, at_start: bool = False) -> bool:
        """Evaluation games; logged and passed to ``on_eval`` (its answer ignored at start)."""
        metrics = {k: v for k, v in self._recent().items()} if not at_start else {}
        if self.config.eval_episodes > 0:
            eval_seed = self.seed + EVAL_SEED_OFFSET
            if self.eval_env is None:
                made = self.make_env(self.config.eval_episodes, eval_seed)
                assert isinstance(made, GameVectorEnv)
                self.eval_env = made
            played = play_evaluation(self.eval_env, self.members, seed=eval_seed)
            first = self.learners[0] if self.learners else self.members[0]
            primary = self.env.teams[first.agents[0]]
            metrics.update(evaluation_metrics(played, self.members, self.teams, primary))
            self.logger.log(step, {k: v for k, v in metrics.items() if k.startswith("eval/")})
        if at_start:
            if self.on_eval is not None and metrics:
                self.on_eval(0, metrics)
            return True
        self.last_eval = {k: v for k, v in metrics.items() if k.startswith("eval/")}
        return self.on_eval is None or self.on_eval(step, metrics) is not False

    # --- checkpoints --------------------------------------------------------------------

    def payload(self) -> dict[str, Any]:
        return {
            "algorithm": self.config.kind,
            "config": self.config.model_dump(mode="json"),
            "agents": {m.name: list(m.agents) for m in self.members},
            "roles": {m.name: m.trainer.payload() for m in self.learners},
            "global_step": self.global_step,
        }

    def save(self, path: Path) -> Path:
        return save_checkpoint(path, self.payload())

    def close(self) -> None:
        self.games_log.close()
        self.env.close()
        if self.eval_env is not None:
            self.eval_env.close()
        self.logger.close_files()
        for learner in self.learners:
            learner.trainer.logger.close_files()


@contextlib.contextmanager
def _progress(enabled: bool, total: int) -> Any:
    """A rich progress bar (game steps, win rates), or a no-op."""
    if not enabled:
        yield lambda step, rates: None
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    columns = (
        TextColumn("{task.completed:>9,.0f}/{task.total:,.0f} game steps"),
        BarColumn(),
        TextColumn("wins {task.fields[rates]}"),
        TimeRemainingColumn(),
    )
    with Progress(*columns) as bar:
        task = bar.add_task("train", total=total, rates="-")
        yield lambda step, rates: bar.update(task, completed=min(step, total), rates=rates)
