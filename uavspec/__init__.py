"""uavspec: a YAML spec compiled into a reproducible reinforcement-learning study of UAVs.

>>> import uavspec
>>> spec = uavspec.load_spec("specs/quickstart.yaml")
>>> env = uavspec.make_env(spec)                 # gymnasium.Env
>>> venv = uavspec.make_vec_env(spec, 1024)      # natively batched gymnasium VectorEnv

Attributes are imported on first use, so ``import uavspec`` (and the CLI) stays light.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_EXPORTS = {
    "load_spec": "uavspec.spec.loader",
    "Spec": "uavspec.spec.models",
    "make_env": "uavspec.envs.factory",
    "make_vec_env": "uavspec.envs.factory",
    "ENV_ID": "uavspec.envs.registration",
}

if TYPE_CHECKING:
    from uavspec.envs.factory import make_env, make_vec_env
    from uavspec.envs.registration import ENV_ID
    from uavspec.spec.loader import load_spec
    from uavspec.spec.models import Spec

__all__ = ["ENV_ID", "Spec", "__version__", "load_spec", "make_env", "make_vec_env"]


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'uavspec' has no attribute {name!r}")


def _register_with_gymnasium() -> None:
    """Make ``gymnasium.make("uavspec/Spec-v0", spec=...)`` work after ``import uavspec``."""
    from uavspec.envs.registration import register

    register()


_register_with_gymnasium()
