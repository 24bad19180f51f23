"""Build, save and load the fleet game's team policy (an :class:`EntityActorCritic`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from uavspec.algos.common.checkpoint import load_checkpoint, save_checkpoint
from uavspec.algos.common.entity_config import EntityNetConfig
from uavspec.algos.common.entity_nets import EntityActorCritic, fleet_head_usage
from uavspec.errors import CompatibilityError
from uavspec.fleet.config import FleetGame
from uavspec.fleet.types import FleetObservation

ALGORITHM = "fleet_ppo"


def game_sizes(game: FleetGame) -> dict[str, int]:
    """The network's input sizes for ``game`` (from one observation of one game)."""
    from uavspec.fleet.env import BatchedFleet

    return sizes_of(BatchedFleet(game, 1, 0).reset()["red"])


def sizes_of(obs: FleetObservation) -> dict[str, int]:
    """The network's input sizes from one observation of the game."""
    units = obs.unit_mask.shape[-1]
    return {
        "entity_features": int(obs.entities.shape[-1]),
        "scalar_features": int(obs.scalars.shape[-1]),
        "num_types": int(obs.type_mask.shape[-1]),
        "units": int(units),
        "enemies": int(obs.target_mask.shape[-1]),
    }


def build_policy(
    sizes: dict[str, int], config: EntityNetConfig, generator: torch.Generator
) -> EntityActorCritic:
    return EntityActorCritic(
        sizes["entity_features"],
        sizes["scalar_features"],
        sizes["num_types"],
        sizes["units"],
        sizes["enemies"],
        config,
        uses_unit=fleet_head_usage()[0],
        uses_target=fleet_head_usage()[1],
        generator=generator,
    )


def save_policy(
    path: Path, net: EntityActorCritic, sizes: dict[str, int], config: EntityNetConfig, **meta: Any
) -> Path:
    """Write the policy (atomic); ``meta`` (round, step, ...) travels with it."""
    return save_checkpoint(
        path,
        {
            "algorithm": ALGORITHM,
            "sizes": dict(sizes),
            "net_config": config.model_dump(mode="json"),
            "modules": {"net": net.state_dict()},
            "meta": meta,
        },
    )


def load_policy(path: Path) -> tuple[EntityActorCritic, dict[str, Any]]:
    """A saved policy (in eval mode) and its payload."""
    payload = load_checkpoint(Path(path))
    if payload.get("algorithm") != ALGORITHM:
        raise CompatibilityError(
            f"checkpoint {str(path)!r} holds a {payload.get('algorithm')!r} policy, not a fleet "
            "game's team policy"
        )
    config = EntityNetConfig.model_validate(payload["net_config"])
    net = build_policy(payload["sizes"], config, torch.Generator().manual_seed(0))
    net.load_state_dict(payload["modules"]["net"])
    net.eval()
    return net, payload


def derived_seed(*parts: int) -> int:
    """A 63-bit seed from integers (a round's generators: ``(seed, round, stream)``)."""
    return int(np.random.SeedSequence(list(parts)).generate_state(2, np.uint64)[0] >> np.uint64(1))
