"""gymnasium registration: ``gymnasium.make("uavspec/Spec-v0", spec="specs/x.yaml")``."""

from __future__ import annotations

import gymnasium

ENV_ID = "uavspec/Spec-v0"


def register() -> None:
    """Register the ``uavspec/Spec-v0`` id once (idempotent)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="uavspec.envs.factory:make_env")
