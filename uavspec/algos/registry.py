"""Algorithm registries. Configs are torch-free (the spec loader checks hyperparameters with
them); trainers are imported lazily by kind, so ``uavspec validate`` never imports torch."""

from __future__ import annotations

from uavspec.registry import Registry
from uavspec.spec.base import StrictModel

ALGORITHM_CONFIGS: Registry[type[StrictModel]] = Registry("algorithm kind")
