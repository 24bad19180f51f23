"""Checkpoints: one ``torch.save`` dict, written atomically, loaded with ``weights_only``.

Layout: ``format``, ``algorithm``, ``config`` (JSON-able), ``observation_size``,
``action_size``, ``action_low``/``action_high`` (lists), ``observation_layout`` (names or
None), ``actor_spec`` (how to rebuild the actor), ``modules`` (name -> state_dict),
``obs_normalizer`` (state or None), ``global_step``.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

import torch

from uavspec.errors import CompatibilityError, UavspecError

FORMAT_VERSION = 1
CHECKPOINT_FILE = "checkpoint.pt"


def save_checkpoint(path: Path, payload: dict[str, Any]) -> Path:
    """Write ``payload`` to ``path`` via a temp file in the same folder and ``os.replace``, so a
    reader never sees a half-written file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            torch.save({"format": FORMAT_VERSION, **payload}, f)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


KEYS = (
    "algorithm",
    "config",
    "observation_size",
    "action_size",
    "action_low",
    "action_high",
    "observation_layout",
    "actor_spec",
    "modules",
    "obs_normalizer",
    "global_step",
)
"""The keys every checkpoint a trainer writes holds besides ``format``."""


def load_checkpoint(path: Path) -> dict[str, Any]:
    """The checkpoint dict; :class:`UavspecError` if missing, unreadable (truncated, damaged,
    another program's file) or of another format."""
    if not path.is_file():
        raise UavspecError(f"checkpoint {str(path)!r} does not exist")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # any bytes may reach the unpickler: it raises many kinds
        raise UavspecError(
            f"checkpoint {str(path)!r} cannot be read (truncated, damaged or not a uavspec"
            f" checkpoint): {error_line(error)}"
        ) from None
    if not isinstance(payload, dict):
        raise UavspecError(
            f"checkpoint {str(path)!r} is not a uavspec checkpoint: it holds a"
            f" {type(payload).__name__}, not a dict"
        )
    if payload.get("format") != FORMAT_VERSION:
        raise UavspecError(
            f"checkpoint format must be {FORMAT_VERSION}, but got format={payload.get('format')}"
        )
    return payload


def check_keys(payload: dict[str, Any], path: Path) -> None:
    """:class:`UavspecError` unless ``payload`` holds every key a trainer writes (:data:`KEYS`)."""
    missing = [key for key in KEYS if key not in payload]
    if missing:
        raise UavspecError(f"checkpoint {str(path)!r} lacks {', '.join(missing)}")


def error_line(error: BaseException) -> str:
    """``"TypeName: first line of the message"`` (a short cause for a user-facing error)."""
    text = str(error).strip().splitlines()
    return f"{type(error).__name__}: {text[0]}" if text else type(error).__name__


def check_compatible(
    payload: dict[str, Any], *, algorithm: str, observation_size: int, action_size: int
) -> None:
    """:class:`CompatibilityError` unless the checkpoint fits this algorithm and env."""
    problems = []
    if payload["algorithm"] != algorithm:
        problems.append(f"algorithm {payload['algorithm']!r} (this run: {algorithm!r})")
    if payload["observation_size"] != observation_size:
        problems.append(
            f"observation size {payload['observation_size']} (this env: {observation_size})"
        )
    if payload["action_size"] != action_size:
        problems.append(f"action size {payload['action_size']} (this env: {action_size})")
    if problems:
        raise CompatibilityError(
            "checkpoint does not fit: it has "
            + ", ".join(problems)
            + "; curriculum stages must keep the observation and the full action space "
            "(lock channels instead of removing them)"
        )


def load_module_state(module: torch.nn.Module, state: dict[str, Any], name: str) -> None:
    """``load_state_dict`` that reports a network shape mismatch as CompatibilityError."""
    try:
        module.load_state_dict(state)
    except RuntimeError as error:
        raise CompatibilityError(
            f"checkpoint network {name!r} does not fit this config's network: {error}"
        ) from None
