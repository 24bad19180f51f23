"""A fleet study or game in words (``uavspec validate``)."""

from __future__ import annotations

from uavspec.fleet.config import FleetGame
from uavspec.selfplay.spec import FleetStudy


def describe_game(game: FleetGame) -> list[str]:
    f = game.side.fighters
    return [
        f"game: {2 * game.half_width / 1000:.0f} km square; each side {game.side.carriers} carrier(s), "
        f"{game.side.destroyers} destroyer(s), {f.count} fighters ({f.air_to_air} air-to-air, "
        f"{f.air_defence} air-defence, {f.air_to_surface} air-to-surface)",
        f"  a command per side every {game.decision_interval:g} s for {game.time_limit:g} s "
        f"({game.decision_steps} decisions); SAM zones {game.weapons.surface_to_air.range / 1000:g} km, "
        f"AA missiles {game.weapons.air_to_air.range / 1000:g} km, anti-ship {game.weapons.anti_ship.range / 1000:g} km",
        f"  score: fighter {game.score.fighter:g}, destroyer {game.score.destroyer:g}, carrier "
        f"{game.score.carrier:g} (losses x {game.score.loss_factor:g}); a win by sinking the "
        "carriers or by score at the time limit",
    ]


def describe_study(study: FleetStudy) -> str:
    ppo, sp, ev = study.ppo, study.self_play, study.evaluation
    seeds = study.seeds or [study.seed]
    lines = [f"fleet self-play study {study.name!r}, seeds {seeds}", *describe_game(study.game)]
    if study.pretrain is not None:
        p = study.pretrain
        lines.append(
            f"pretrain: clone {p.teacher} from {p.games} games against {', '.join(p.opponents)}, "
            f"{p.epochs} epochs"
        )
    else:
        lines.append("pretrain: none (from scratch)")
    clip = "clip" if ppo.dual_clip is None else f"clip2 (tau = {ppo.dual_clip:g})"
    lstm = f", LSTM {ppo.net.lstm}" if ppo.net.lstm else ""
    lines.append(
        f"ppo: {clip}, {ppo.rounds} rounds of {ppo.games} games, {ppo.update_epochs} epochs x "
        f"{ppo.num_minibatches} minibatches; net {ppo.net.kind} ({ppo.net.embed_dim} wide, "
        f"{ppo.net.encoder_layers} attention layer(s){lstm})"
    )
    lines.append(
        f"self_play: opponents {sp.opponents} (pb {sp.pool.pb}, db {sp.pool.db}), archive starts "
        f"with {', '.join(sp.initial)}, archived when {sp.archive_when} (beat: win rate >= "
        f"{sp.beat_win_rate:g})"
        + (
            f", scripted share {sp.scripted_share:g} of {', '.join(sp.scripts)}"
            if sp.scripted_share
            else ""
        )
    )
    lines.append(
        f"evaluation: {ev.games} games against a {ev.panel}-variant panel (seed {ev.panel_seed}), "
        f"{ev.rule_games} against each of {', '.join(ev.rules)}"
    )
    return "\n".join(lines)
