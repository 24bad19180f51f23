"""RL algorithms: one package per algorithm, ``<kind>/config.py`` (pydantic, torch-free) and
``<kind>/trainer.py`` (torch). Configs register in :data:`ALGORITHM_CONFIGS` on import."""

from uavspec.algos.registry import ALGORITHM_CONFIGS

__all__ = ["ALGORITHM_CONFIGS"]
