"""A trained policy, detached from its trainer: obs (N, D) -> actions (N, A) in env bounds (a
tuple action's flat form: the goal index, then its Box channels)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from uavspec.algos.common.checkpoint import check_keys, error_line, load_checkpoint
from uavspec.algos.common.nets import Actor, MixedActor, build_actor
from uavspec.algos.common.normalize import ObsNormalizer
from uavspec.errors import UavspecError


def to_env_action(action: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Rescale from [-1, 1] to the Box ``[low, high]``: ``low + (a + 1)(high - low)/2``."""
    return low + (np.clip(action, -1.0, 1.0) + 1.0) * 0.5 * (high - low)


class Policy:
    """The actor of a checkpoint with its observation normaliser and action bounds.

    Attributes: ``observation_size``, ``action_size`` (1 + C for a tuple action, whose
    ``action_low`` / ``action_high`` bound its C Box channels), ``metadata`` (algorithm, config,
    observation_layout, global_step).
    """

    needs_view = False
    """It acts on its observations alone (no :class:`~uavspec.policies.base.GameView`)."""

    def __init__(
        self,
        actor: Actor,
        *,
        normalizer: ObsNormalizer | None,
        action_low: np.ndarray,
        action_high: np.ndarray,
        observation_size: int,
        metadata: dict[str, Any],
        device: torch.device,
        seed: int = 0,
    ) -> None:
        self.actor = actor.to(device).eval()
        self.normalizer = normalizer
        self.action_low = action_low
        self.action_high = action_high
        self.observation_size = observation_size
        self.discrete = isinstance(actor, MixedActor)  # a tuple action: a goal index first
        self.action_size = int(action_low.shape[0]) + (1 if self.discrete else 0)
        self.metadata = metadata
        self.device = device
        self.generator = torch.Generator(device=device).manual_seed(seed)
        self.payload: dict[str, Any] | None = None  # the checkpoint dict it was built from

    @classmethod
    def load(cls, path: Path, *, device: str = "cpu", seed: int = 0) -> Policy:
        payload = load_checkpoint(path)
        if "roles" in payload:
            raise UavspecError(
                f"checkpoint {str(path)!r} holds the roles of a game "
                f"({', '.join(payload['roles'])}): load them with "
                "uavspec.algos.independent.checkpoint.load_roles"
            )
        return cls.from_payload(payload, path, device=device, seed=seed)

    @classmethod
    def from_payload(
        cls, payload: dict[str, Any], path: Path, *, device: str = "cpu", seed: int = 0
    ) -> Policy:
        """The policy of a checkpoint's dict (``path`` names it in errors)."""
        check_keys(payload, path)
        try:
            actor = build_actor(payload["actor_spec"], torch.Generator().manual_seed(0))
            actor.load_state_dict(payload["modules"]["actor"])
            normalizer = None
            if payload["obs_normalizer"] is not None:
                normalizer = ObsNormalizer(payload["observation_size"], clip=1.0)
                normalizer.load_state_dict(payload["obs_normalizer"])
        except (KeyError, TypeError, ValueError, RuntimeError) as error:
            raise UavspecError(
                f"checkpoint {str(path)!r} does not hold a policy uavspec can rebuild:"
                f" {error_line(error)}"
            ) from None
        metadata = {
            "algorithm": payload["algorithm"],
            "config": payload["config"],
            "observation_layout": payload["observation_layout"],
            "global_step": payload["global_step"],
        }
        policy = cls(
            actor,
            normalizer=normalizer,
            action_low=np.asarray(payload["action_low"], dtype=np.float64),
            action_high=np.asarray(payload["action_high"], dtype=np.float64),
            observation_size=payload["observation_size"],
            metadata=metadata,
            device=torch.device(device),
            seed=seed,
        )
        policy.payload = payload
        return policy

    def save(self, path: Path) -> Path:
        """Write the policy as a one-agent checkpoint (``Policy.load`` reads it back)."""
        from uavspec.algos.common.checkpoint import save_checkpoint

        if self.payload is None:
            raise UavspecError("this policy was not built from a checkpoint: nothing to save")
        payload = {k: v for k, v in self.payload.items() if k != "format"}
        return save_checkpoint(Path(path), payload)

    @torch.no_grad()
    def act(self, obs: np.ndarray, deterministic: bool = True, view: Any = None) -> np.ndarray:
        """Actions (N, A) in the env's bounds for observations (N, D) (``view`` unused: the
        :class:`~uavspec.policies.base.Policy` protocol's game view, for scripts)."""
        obs = np.asarray(obs)
        if obs.ndim != 2 or obs.shape[1] != self.observation_size:
            raise ValueError(
                f"obs must have shape (N, {self.observation_size}), but got {obs.shape}"
            )
        x = self.normalizer(obs, update=False) if self.normalizer else obs.astype(np.float32)
        action = self.actor.act(torch.from_numpy(x).to(self.device), deterministic, self.generator)
        raw = action.cpu().numpy()
        if self.discrete:  # the goal index, then the Box channels in the env's bounds
            box = to_env_action(raw[:, 1:], self.action_low, self.action_high)
            return np.concatenate([raw[:, :1], box], axis=1).astype(np.float32)
        out: np.ndarray = to_env_action(raw, self.action_low, self.action_high)
        return out.astype(np.float32)
