"""Tiny fleet studies for the self-play trainer's tests (10 decisions a game, a small net)."""

from __future__ import annotations

from typing import Any

from uavspec.selfplay.spec import FleetStudy


def tiny_study(**sections: Any) -> FleetStudy:
    """A study whose rounds take a fraction of a second; ``sections`` replace whole keys."""
    data: dict[str, Any] = {
        "name": "tiny",
        "seed": 3,
        "game": {"decision_interval": 60, "time_limit": 600},
        "pretrain": {"games": 6, "epochs": 2, "test_games": 4, "minibatch": 64},
        "ppo": {
            "rounds": 3,
            "games": 6,
            "update_epochs": 2,
            "num_minibatches": 2,
            "dual_clip": 3.0,
            "net": {"embed_dim": 16, "attention_heads": 2, "encoder_layers": 1, "feedforward": 16},
        },
        "self_play": {"pool": {"pb": 1, "db": 1}, "evaluation_games": 2},
        "evaluation": {"panel": 4, "games": 8, "rule_games": 2, "curve_every": 2, "curve_games": 4},
    }
    data.update(sections)
    return FleetStudy.model_validate(data)
