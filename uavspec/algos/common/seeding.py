"""Determinism: every random number a trainer draws comes from generators seeded here."""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import torch

# Offsets that split one run seed into independent streams.
_NET_INIT, _ACTIONS, _MINIBATCH, _REPLAY = 1, 2, 3, 4
EVAL_SEED_OFFSET = 1_000_003
"""The evaluation env is seeded ``seed + EVAL_SEED_OFFSET`` (and reset with it every time)."""


@dataclass
class Generators:
    """Seeded generators for one run: network init, action sampling, minibatches, replay."""

    init: torch.Generator
    actions: torch.Generator
    minibatch: torch.Generator
    replay: np.random.Generator


def make_generators(seed: int, device: torch.device) -> Generators:
    """Independent streams derived from ``seed`` (init is on the CPU, actions on ``device``)."""

    def gen(offset: int, where: torch.device) -> torch.Generator:
        return torch.Generator(device=where).manual_seed(seed * 10 + offset)

    return Generators(
        init=gen(_NET_INIT, torch.device("cpu")),
        actions=gen(_ACTIONS, device),
        minibatch=gen(_MINIBATCH, device),
        replay=np.random.default_rng([seed, _REPLAY]),
    )


def set_determinism(threads: int) -> None:
    """Deterministic kernels and a fixed thread count (results depend on both).

    On CUDA, deterministic cuBLAS needs ``CUBLAS_WORKSPACE_CONFIG`` set before its first use;
    it is set to ``:4096:8`` unless already given.
    """
    os.environ.setdefault("CUBLAS_WORKSPACE_CONFIG", ":4096:8")
    torch.use_deterministic_algorithms(True)
    torch.set_num_threads(threads)


def resolve_device(device: str) -> torch.device:
    """``auto`` means cuda when available, else cpu."""
    if device == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(device)
