"""RL algorithms: one package per algorithm, ``<kind>/config.py`` (pydantic, torch-free) and
``<kind>/trainer.py`` (torch). Configs register in :data:`ALGORITHM_CONFIGS` on import;
trainers are imported by :func:`train` when they are needed, so importing this package never
imports torch.
"""

from uavspec.algos.api import TrainResult, algorithm_config, load_policy, train
from uavspec.algos.ddpg.config import DDPGConfig
from uavspec.algos.independent.config import IndependentConfig
from uavspec.algos.maddpg.config import MADDPGConfig
from uavspec.algos.ppo.config import PPOConfig
from uavspec.algos.registry import ALGORITHM_CONFIGS
from uavspec.algos.reinforce.config import ReinforceConfig
from uavspec.algos.sac.config import SACConfig

__all__ = [
    "ALGORITHM_CONFIGS",
    "DDPGConfig",
    "IndependentConfig",
    "MADDPGConfig",
    "PPOConfig",
    "ReinforceConfig",
    "SACConfig",
    "TrainResult",
    "algorithm_config",
    "load_policy",
    "train",
]
