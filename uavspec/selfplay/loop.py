"""The self-play loop: rounds of games against drawn opponents, a PPO update, the archive.

Each round (Song et al. 2023, Sec. 1.4):

1. the pool (PB-n + DB-n, or a baseline's) is read from the archive and each of the round's
   games is given an opponent (:func:`~uavspec.selfplay.pools.draw_opponents`);
2. the learner plays red in every game, to the end; PPO (clip or clip2) updates it on them and
   measures the round's sampling diversity k;
3. every ``archive_every`` rounds the learner is archived when the rule says so (it beat every
   pool member in this round's games, or its k exceeds the pool's best); an archived model's
   performance is its win rate against the named rule algorithms (``evaluation.rules``).

A round is a pure function of the seed, the round index and what the previous rounds left (the
policy, the optimiser and the archive): its generators derive from ``(seed, round)``, so a run
stopped after any round resumes to the same numbers. Files in the run folder: ``state.pt`` (the
learner, its optimiser, the next round), ``archive.json``, ``pool_history.json``,
``archive/<name>.pt``, ``rounds.jsonl`` (one line of metrics per round), ``curve.jsonl`` (the
learning curve against the named rules, ``evaluation.curve_every``) and ``perf.jsonl`` (each
round's wall time: with ``tb/``, TensorBoard's events of every metric, what differs between
identical runs).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from uavspec.algos.common.checkpoint import load_checkpoint, save_checkpoint
from uavspec.algos.common.entity_nets import EntityActorCritic
from uavspec.algos.common.seeding import set_determinism
from uavspec.fleet.env import BatchedFleet
from uavspec.selfplay.archive import Archive, ArchiveEntry, PoolHistory
from uavspec.selfplay.archiving import archive_decision, archive_due
from uavspec.selfplay.config import PRETRAINED, SCRATCH, SELF
from uavspec.selfplay.opponents import (
    Opponent,
    PolicyOpponent,
    ScriptOpponent,
    script_opponents,
)
from uavspec.selfplay.play import GameResults, play_games
from uavspec.selfplay.policy_io import (
    build_policy,
    derived_seed,
    game_sizes,
    load_policy,
    save_policy,
)
from uavspec.selfplay.pools import draw_opponents, pool_entries, pool_for
from uavspec.selfplay.rollout import LearnerActor, collect
from uavspec.selfplay.scripts import script_named
from uavspec.selfplay.spec import FleetStudy
from uavspec.selfplay.update import ppo_update


def win_rates(names: list[str], results: GameResults, side: int = 0) -> dict[str, float]:
    """Opponent -> the learner's win rate against it (a draw counts half)."""
    outcome = results.outcome_for(side)
    points = np.where(outcome > 0, 1.0, np.where(outcome == 0, 0.5, 0.0))
    array = np.asarray(names, dtype=object)
    return {name: float(points[array == name].mean()) for name in dict.fromkeys(names)}


@dataclass
class Opponents:
    """Builds the opponents of a round from the names drawn for its games."""

    study: FleetStudy
    archive: Archive
    folder: Path
    cache: dict[str, EntityActorCritic]

    def of(
        self, names: list[str], learner: EntityActorCritic, generator: torch.Generator, side: int
    ) -> list[Opponent]:
        array = np.asarray(names, dtype=object)
        built: list[Opponent] = []
        for name in dict.fromkeys(names):
            rows = np.flatnonzero(array == name)
            if name == SELF:
                built.append(PolicyOpponent(learner, rows, generator=generator))
            elif name in self.archive and self.archive[name].kind == "learned":
                if name not in self.cache:
                    self.cache[name] = load_policy(self.folder / self.archive[name].path)[0]
                built.append(PolicyOpponent(self.cache[name], rows, generator=generator))
            else:
                built.append(
                    ScriptOpponent(script_named(name, self.study), self.study.game, side, rows)
                )
        return built


def curve_point(
    study: FleetStudy, net: EntityActorCritic, round_: int, step: int
) -> dict[str, Any]:
    """The policy against the named rules (``evaluation.curve_games`` games, the same games at
    every point): its win rate (draws half) and mean score."""
    from uavspec.selfplay.evaluate import play_test_games

    games = play_test_games(
        study,
        net,
        study.evaluation.rules,
        study.evaluation.curve_games,
        derived_seed(study.seed, 43),
    ).means()
    return {"round": round_, "step": step, "win": games["win"], "score": games["score"]}


def gauge(study: FleetStudy, net: EntityActorCritic, seed: int, games_each: int) -> float:
    """An archived policy's performance: its win rate (draws half) against each of the named
    rule algorithms (``evaluation.rules``), ``games_each`` games each, averaged."""
    names = [name for name in study.evaluation.rules for _ in range(games_each)]
    env = BatchedFleet(study.game, len(names), derived_seed(seed, 17))
    generator = torch.Generator().manual_seed(derived_seed(seed, 19))
    red = [PolicyOpponent(net, np.arange(len(names)), generator=generator)]
    blue = script_opponents(study, names, side=1)
    results = play_games(env, red, blue)
    rates = win_rates(names, results)
    return float(np.mean(list(rates.values())))


class SelfPlayRun:
    """One self-play run of ``study`` in ``folder`` (resumed when a state is there)."""

    def __init__(
        self,
        study: FleetStudy,
        folder: Path,
        *,
        initial: EntityActorCritic | None = None,
        progress: Callable[[int, dict[str, float]], None] | None = None,
    ) -> None:
        self.study = study
        self.folder = Path(folder)
        self.progress = progress
        set_determinism(study.ppo.torch_threads)
        self.sizes = game_sizes(study.game)
        self.net = build_policy(
            self.sizes, study.ppo.net, torch.Generator().manual_seed(derived_seed(study.seed, 1))
        )
        if initial is not None:
            self.net.load_state_dict(initial.state_dict())
        self.optimiser = torch.optim.Adam(
            self.net.parameters(), lr=study.ppo.learning_rate, eps=1e-5
        )
        self.archive = Archive()
        self.history = PoolHistory()
        self.next_round = 1
        self.step = 0
        self._resume_or_start()
        self.opponents = Opponents(study, self.archive, self.folder, {})
        self._writer: Any = None

    # -- files -------------------------------------------------------------------------------
    @property
    def state_path(self) -> Path:
        return self.folder / "state.pt"

    def _save_state(self) -> None:
        save_checkpoint(
            self.state_path,
            {
                "algorithm": "fleet_self_play",
                "modules": {"net": self.net.state_dict(), "optimiser": self.optimiser.state_dict()},
                "next_round": self.next_round,
                "global_step": self.step,
            },
        )
        self.archive.save(self.folder / "archive.json")
        self.history.save(self.folder / "pool_history.json")

    def _resume_or_start(self) -> None:
        if self.state_path.is_file():
            payload = load_checkpoint(self.state_path)
            self.net.load_state_dict(payload["modules"]["net"])
            self.optimiser.load_state_dict(payload["modules"]["optimiser"])
            self.next_round = int(payload["next_round"])
            self.step = int(payload["global_step"])
            self.archive = Archive.load(self.folder / "archive.json")
            self.history = PoolHistory.load(self.folder / "pool_history.json")
            self._trim_rounds_file()
            return
        self.folder.mkdir(parents=True, exist_ok=True)
        (self.folder / "rounds.jsonl").write_text("", encoding="utf-8")
        (self.folder / "curve.jsonl").write_text("", encoding="utf-8")
        if self.study.evaluation.curve_every:
            self._curve(0)
        for name in self.study.self_play.initial:
            self._add_initial(name)
        self._save_state()

    def _trim_rounds_file(self) -> None:
        """Drop lines of rounds after the saved state (written by a run that then died)."""
        for name in ("rounds.jsonl", "curve.jsonl", "perf.jsonl"):
            path = self.folder / name
            lines = path.read_text(encoding="utf-8").splitlines() if path.is_file() else []
            kept = [line for line in lines if json.loads(line)["round"] < self.next_round]
            path.write_text("".join(f"{line}\n" for line in kept), encoding="utf-8")

    def _curve(self, round_: int) -> None:
        point = curve_point(self.study, self.net, round_, self.step)
        with (self.folder / "curve.jsonl").open("a", encoding="utf-8") as out:
            out.write(json.dumps(point) + "\n")
        if round_:
            self._log(
                {"curve/win_rate_vs_rules": point["win"], "curve/score_vs_rules": point["score"]}
            )

    def _log(self, metrics: dict[str, Any]) -> None:
        """Scalars to TensorBoard (``tb/``) at the current decision step."""
        if self._writer is None:
            from torch.utils.tensorboard import SummaryWriter

            self._writer = SummaryWriter(str(self.folder / "tb"), purge_step=self.step or None)
        for name, value in metrics.items():
            if isinstance(value, int | float) and not isinstance(value, bool):
                self._writer.add_scalar(name, value, self.step)
        self._writer.flush()

    def _archive_learner(self, name: str, round_: int, k: float) -> ArchiveEntry:
        path = Path("archive") / f"{name}.pt"
        save_policy(
            self.folder / path,
            self.net,
            self.sizes,
            self.study.ppo.net,
            round=round_,
            step=self.step,
        )
        games = self.study.self_play.evaluation_games
        performance = gauge(self.study, self.net, derived_seed(self.study.seed, round_, 23), games)
        entry = ArchiveEntry(name, round_, self.step, performance, k, str(path))
        self.archive.add(entry)
        return entry

    def _add_initial(self, name: str) -> None:
        if name in (PRETRAINED, SCRATCH):
            self._archive_learner(name, 0, 0.0)
        else:
            self.archive.add(ArchiveEntry.script(name))

    # -- the loop ----------------------------------------------------------------------------
    def run(self) -> Archive:
        """Play the rounds left (from the saved state on), write the final policy."""
        while self.next_round <= self.study.ppo.rounds:
            self.play_round(self.next_round)
        ppo = self.study.ppo
        save_policy(
            self.folder / "final.pt",
            self.net,
            self.sizes,
            ppo.net,
            round=ppo.rounds,
            step=self.step,
        )
        return self.archive

    def play_round(self, round_: int) -> dict[str, Any]:
        """Round ``round_`` (from 1): draw, play, update, maybe archive, save; its metrics."""
        study, sp, ppo = self.study, self.study.self_play, self.study.ppo
        started = time.perf_counter()
        if ppo.anneal_lr:
            for group in self.optimiser.param_groups:
                group["lr"] = ppo.learning_rate * (1.0 - (round_ - 1) / ppo.rounds)
        rng = np.random.default_rng(derived_seed(study.seed, round_, 2))
        pool = pool_for(sp, self.archive)
        names = draw_opponents(sp, self.archive, ppo.games, rng)
        act_generator = torch.Generator().manual_seed(derived_seed(study.seed, round_, 3))
        env = BatchedFleet(study.game, ppo.games, derived_seed(study.seed, round_, 4))
        learner = LearnerActor(self.net, ppo.games, generator=act_generator)
        blue = self.opponents.of(names, self.net, act_generator, 1)
        self.net.eval()
        samples, results = collect(env, learner, blue, gamma=ppo.gamma, gae_lambda=ppo.gae_lambda)
        self.net.train()
        metrics = ppo_update(
            self.net,
            self.optimiser,
            samples,
            ppo,
            generator=torch.Generator().manual_seed(derived_seed(study.seed, round_, 5)),
            diversity_side=sp.diversity_ratio_side,
            diversity_epoch=sp.diversity_epoch,
        )
        self.net.eval()
        self.step += len(samples)
        k = metrics["losses/unordinary_fraction"]
        rates = win_rates(names, results)
        archived: bool | None = None
        reason = ""
        if archive_due(sp, round_):
            # the pool members the learner met this round: all of them for the pools (the games
            # are spread over every member); those drawn, for uniform and window draws
            met = [e for e in pool_entries(sp, self.archive) if e.name in rates]
            archived, reason = archive_decision(sp, rates, k, met)
            if archived:
                self._archive_learner(f"round_{round_:04d}", round_, k)
        self.history.record(round_, pool, names, archived, reason)
        outcome = results.outcome_for(0)
        line: dict[str, Any] = {
            "round": round_,
            "step": self.step,
            "samples": len(samples),
            "win_rate": float((outcome > 0).mean()),
            "draw_rate": float((outcome == 0).mean()),
            "return": float(samples.returns.mean()),
            "score_difference": float((results.score[:, 0] - results.score[:, 1]).mean()),
            **metrics,
            "win_rate_by_opponent": rates,
            "pool": list(pool),
            "archived": archived,
            "archive_reason": reason,
        }
        with (self.folder / "rounds.jsonl").open("a", encoding="utf-8") as out:
            out.write(json.dumps(line) + "\n")
        with (self.folder / "perf.jsonl").open("a", encoding="utf-8") as out:
            out.write(
                json.dumps({"round": round_, "seconds": time.perf_counter() - started}) + "\n"
            )
        self._log(
            {
                **{k: v for k, v in line.items() if k.startswith("losses/")},
                "charts/win_rate": line["win_rate"],
                "charts/draw_rate": line["draw_rate"],
                "charts/return": line["return"],
                "charts/score_difference": line["score_difference"],
                "self_play/archive_size": len(self.archive),
                "self_play/archived": float(bool(archived)),
                **{f"self_play/win_rate/{k}": v for k, v in rates.items()},
            }
        )
        every = study.evaluation.curve_every
        if every and round_ % every == 0:
            self._curve(round_)
        self.next_round = round_ + 1
        self._save_state()
        if self.progress is not None:
            self.progress(round_, line)
        return line
