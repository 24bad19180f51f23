"""gymnasium registration of ``uavspec/Spec-v0``, single and natively batched::

    gymnasium.make("uavspec/Spec-v0", spec="specs/x.yaml")
    gymnasium.make_vec("uavspec/Spec-v0", num_envs=N, vectorization_mode="vector_entry_point",
                       spec="specs/x.yaml")

The vector entry point is :func:`~uavspec.envs.factory.make_vec_env` (N envs in one array
call, the same trajectories as ``uavspec.make_vec_env`` for the same seed); it is also what
``make_vec`` picks when no ``vectorization_mode`` is given. ``"sync"`` and ``"async"`` still
wrap N single envs.
"""

from __future__ import annotations

import gymnasium

ENV_ID = "uavspec/Spec-v0"


def register() -> None:
    """Register the ``uavspec/Spec-v0`` id once (idempotent)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point="uavspec.envs.factory:make_env",
            vector_entry_point="uavspec.envs.factory:make_vec_env",
        )
