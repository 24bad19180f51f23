"""A fleet self-play study end to end: clone, self-play, test against the panel, results.json.

Folder layout (``RUN``): ``pretrain/`` (the cloned policy and its report), ``self_play/``
(:mod:`uavspec.selfplay.loop`'s files), ``test.json`` (the final policy's per-game results
against the panel, and against each named rule) and ``results.json`` (the summary). Each part is skipped when its files are
there, so running again resumes (a self-play run resumes after its last finished round).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from uavspec.report.results import FLEET_KIND, SCHEMA_VERSION
from uavspec.selfplay.archive import write_json_atomic
from uavspec.selfplay.evaluate import panel_names, play_test_games
from uavspec.selfplay.loop import SelfPlayRun
from uavspec.selfplay.policy_io import derived_seed, load_policy
from uavspec.selfplay.pretrain import run_pretrain
from uavspec.selfplay.spec import FleetStudy

RESULTS_FILE = "results.json"
TEST_FILE = "test.json"


def study_hash(study: FleetStudy) -> str:
    """The study's identity: sha256 of its validated content (name and seed left out)."""
    content = study.model_dump(mode="json", exclude={"name", "seed", "description"})
    return hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()[:16]


def quick(study: FleetStudy) -> FleetStudy:
    """The ``--quick`` study: rounds, games and test games cut to a smoke run."""
    data = study.model_dump()
    data["ppo"]["rounds"] = max(2, study.ppo.rounds // 10)
    data["ppo"]["games"] = max(4, study.ppo.games // 4)
    if study.pretrain is not None:
        data["pretrain"]["games"] = max(4, study.pretrain.games // 10)
        data["pretrain"]["epochs"] = max(1, study.pretrain.epochs // 10)
        data["pretrain"]["test_games"] = max(2, study.pretrain.test_games // 10)
    data["self_play"]["evaluation_games"] = max(1, study.self_play.evaluation_games // 10)
    data["evaluation"]["games"] = max(study.evaluation.panel, study.evaluation.games // 20)
    data["evaluation"]["rule_games"] = study.evaluation.rule_games // 10
    data["evaluation"]["curve_games"] = max(2, study.evaluation.curve_games // 4)
    return FleetStudy.model_validate(data)


def run_fleet_study(
    study: FleetStudy,
    folder: Path,
    *,
    progress: Callable[[str, int, int], None] | None = None,
) -> dict[str, Any]:
    """Run (or resume) ``study`` in ``folder``; the summary written to ``results.json``."""
    folder.mkdir(parents=True, exist_ok=True)
    initial = None
    pretrain_report = None
    if study.pretrain is not None:
        if progress:
            progress("pretrain", 0, 1)
        initial, pretrain_report = run_pretrain(study, folder / "pretrain")
    run = SelfPlayRun(
        study,
        folder / "self_play",
        initial=initial,
        progress=(lambda r, _line: progress("self-play rounds", r, study.ppo.rounds))
        if progress
        else None,
    )
    archive = run.run()
    test_path = folder / TEST_FILE
    if not test_path.is_file():
        if progress:
            progress("panel test", 0, 1)
        net = load_policy(folder / "self_play" / "final.pt")[0]
        games = play_test_games(
            study,
            net,
            panel_names(study),
            study.evaluation.games,
            derived_seed(study.seed, 41),
            deterministic=study.evaluation.deterministic,
        )
        versus_rules = {}
        for rule in study.evaluation.rules if study.evaluation.rule_games else ():
            played = play_test_games(
                study,
                net,
                [rule],
                study.evaluation.rule_games,
                derived_seed(study.seed, 47),
                deterministic=study.evaluation.deterministic,
            )
            versus_rules[rule] = {k: v.tolist() for k, v in played.per_game().items()}
        write_json_atomic(
            test_path,
            {
                "opponents": games.opponents,
                **{k: v.tolist() for k, v in games.per_game().items()},
                "versus_rules": versus_rules,
            },
        )
    test = json.loads(test_path.read_text(encoding="utf-8"))
    versus = test.pop("versus_rules")
    rounds = [
        json.loads(line)
        for line in (folder / "self_play" / "rounds.jsonl").read_text().splitlines()
    ]
    summary: dict[str, Any] = {
        "schema": SCHEMA_VERSION,
        "kind": FLEET_KIND,
        "spec": {"name": study.name, "hash": study_hash(study), "seed": study.seed},
        "name": study.name,
        "seed": study.seed,
        "rounds": len(rounds),
        "samples": rounds[-1]["step"] if rounds else 0,
        "archive": [entry.name for entry in archive],
        "by_round": {
            "win_rate": [line["win_rate"] for line in rounds],
            "diversity": [line["losses/unordinary_fraction"] for line in rounds],
            "policy_loss": [line["losses/policy_loss"] for line in rounds],
            "policy_loss_var": [line["losses/policy_loss_var"] for line in rounds],
            "dual_clip_fraction": [line["losses/dual_clip_fraction"] for line in rounds],
            "return": [line["return"] for line in rounds],
        },
        "pretrain": pretrain_report,
        "test": {k: sum(v) / len(v) for k, v in test.items() if k != "opponents"},
        "versus_rules": {
            rule: {k: sum(v) / len(v) for k, v in fields.items()} for rule, fields in versus.items()
        },
        "test_games": len(test["opponents"]),
    }
    write_json_atomic(folder / RESULTS_FILE, summary)
    return summary
