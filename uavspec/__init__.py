"""uavspec: a YAML spec compiled into a reproducible reinforcement-learning study of UAVs."""

__version__ = "0.1.0"
