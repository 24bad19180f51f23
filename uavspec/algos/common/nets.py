"""Networks: MLPs with seeded orthogonal init, the three actor types and the critics.

Every actor maps observations (B, D) to actions in [-1, 1]^A (the policy's own space) with
``act(obs, deterministic, generator)``; the env's bounds are applied outside (``Policy``). A
tuple action's :class:`MixedActor` gives a goal index, then its channels in [-1, 1].
"""

from __future__ import annotations

import contextlib
import itertools
import math
from collections.abc import Iterator
from typing import Any

import torch
import torch.nn.functional as F
from torch import nn

from uavspec.algos.common.distributions import squashed_gaussian_sample

ACTIVATIONS: dict[str, type[nn.Module]] = {
    "relu": nn.ReLU,
    "tanh": nn.Tanh,
    "elu": nn.ELU,
    "silu": nn.SiLU,
}

LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0
"""Bounds of the SAC actor's log std (CleanRL)."""


def mlp(
    in_size: int,
    hidden: tuple[int, ...] | list[int],
    out_size: int,
    activation: str,
    *,
    generator: torch.Generator,
    out_gain: float = 1.0,
) -> nn.Sequential:
    """``in -> hidden... -> out`` with orthogonal weights (gain √2 hidden, ``out_gain`` last),
    zero biases, all drawn from ``generator`` (the global RNG is never read)."""
    sizes = [in_size, *hidden, out_size]
    layers: list[nn.Module] = []
    for i, (n_in, n_out) in enumerate(itertools.pairwise(sizes)):
        linear = nn.Linear(n_in, n_out)
        last = i == len(sizes) - 2
        nn.init.orthogonal_(linear.weight, out_gain if last else math.sqrt(2), generator=generator)
        nn.init.zeros_(linear.bias)
        layers.append(linear)
        if not last:
            layers.append(ACTIVATIONS[activation]())
    return nn.Sequential(*layers)


def run_layers(net: nn.Sequential, x: torch.Tensor) -> torch.Tensor:
    """``net(x)``, each layer's ``forward`` called directly: the same ops without
    ``Module.__call__``'s hook dispatch per layer (a few microseconds each, most of a small
    MLP's forward at rollout batch sizes). The nets of :func:`mlp` carry no hooks."""
    for layer in net:
        x = layer.forward(x)
    return x


class Actor(nn.Module):
    """An actor: ``act(obs (B, D), deterministic, generator) -> actions (B, A) in [-1, 1]``."""

    def act(
        self, obs: torch.Tensor, deterministic: bool, generator: torch.Generator | None = None
    ) -> torch.Tensor:
        raise NotImplementedError


class GaussianActor(Actor):
    """``a ~ N(μ(s), diag σ²)``; σ is a state-independent parameter (learned or set).

    PPO learns ``log_std``; REINFORCE sets it from its schedule (``learn_std=False``).
    """

    log_std: torch.Tensor

    def __init__(
        self,
        obs_size: int,
        act_size: int,
        hidden: tuple[int, ...],
        activation: str,
        *,
        generator: torch.Generator,
        log_std_init: float = 0.0,
        learn_std: bool = True,
    ) -> None:
        super().__init__()
        self.mean = mlp(obs_size, hidden, act_size, activation, generator=generator, out_gain=0.01)
        log_std = torch.full((act_size,), float(log_std_init))
        if learn_std:
            self.log_std = nn.Parameter(log_std)
        else:
            self.register_buffer("log_std", log_std)

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(mean, log_std), both (B, A)."""
        mean = run_layers(self.mean, obs)
        return mean, self.log_std.expand_as(mean)

    def act(
        self, obs: torch.Tensor, deterministic: bool, generator: torch.Generator | None = None
    ) -> torch.Tensor:
        mean, log_std = self(obs)
        if not deterministic:
            noise = torch.randn(mean.shape, generator=generator, device=mean.device)
            mean = mean + log_std.exp() * noise
        return mean.clamp(-1.0, 1.0)


class SquashedGaussianActor(Actor):
    """``a = tanh(u)``, ``u ~ N(μ(s), diag σ(s)²)``: SAC's actor, a trunk with two heads."""

    def __init__(
        self,
        obs_size: int,
        act_size: int,
        hidden: tuple[int, ...],
        activation: str,
        *,
        generator: torch.Generator,
    ) -> None:
        super().__init__()
        self.trunk = nn.Sequential(
            mlp(obs_size, hidden[:-1], hidden[-1], activation, generator=generator, out_gain=1.4),
            ACTIVATIONS[activation](),
        )
        self.mean = mlp(hidden[-1], (), act_size, activation, generator=generator, out_gain=0.01)
        self.log_std = mlp(hidden[-1], (), act_size, activation, generator=generator, out_gain=0.01)

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(mean, log_std) of the pre-tanh Gaussian, log std squashed into its bounds."""
        h = self.trunk(obs)
        log_std = torch.tanh(self.log_std(h))
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (log_std + 1)
        return self.mean(h), log_std

    def sample(
        self, obs: torch.Tensor, generator: torch.Generator | None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """(action (B, A) in (-1, 1), log π(a|s) (B,)) with the tanh correction."""
        mean, log_std = self(obs)
        return squashed_gaussian_sample(mean, log_std, generator)

    def act(
        self, obs: torch.Tensor, deterministic: bool, generator: torch.Generator | None = None
    ) -> torch.Tensor:
        if deterministic:
            return torch.tanh(self(obs)[0])
        return self.sample(obs, generator)[0]


class DeterministicActor(Actor):
    """``a = tanh(μ(s))``: DDPG's actor (exploration noise is added by the trainer)."""

    def __init__(
        self,
        obs_size: int,
        act_size: int,
        hidden: tuple[int, ...],
        activation: str,
        *,
        generator: torch.Generator,
    ) -> None:
        super().__init__()
        self.mu = mlp(obs_size, hidden, act_size, activation, generator=generator, out_gain=0.01)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.tanh(self.mu(obs))

    def act(
        self, obs: torch.Tensor, deterministic: bool, generator: torch.Generator | None = None
    ) -> torch.Tensor:
        """The same action either way (the policy itself is deterministic)."""
        return self(obs)


class MixedActor(Actor):
    """The actor of a tuple action ``Discrete(K) x Box(C)`` (MADDPG's discrete heads, as the
    original code's): one MLP gives K logits and C pre-tanh values.

    ``forward`` gives what critics read, (B, K + C): the one-hot of ``argmax(logits)``, then
    ``tanh``; :meth:`relaxed` the same with a straight-through Gumbel-softmax sample of the
    logits (a one-hot forward value, the relaxed softmax's gradient), for the actor loss and
    the target actions; :meth:`act` the env's flat action (B, 1 + C): the goal index (argmax,
    or a sample of ``softmax(logits)``), then ``tanh``.
    """

    def __init__(
        self,
        obs_size: int,
        act_size: int,
        hidden: tuple[int, ...],
        activation: str,
        *,
        generator: torch.Generator,
        discrete: int,
    ) -> None:
        super().__init__()
        if not 1 <= discrete <= act_size:
            raise ValueError(f"discrete must lie in [1, act_size={act_size}], but got {discrete}")
        self.discrete = discrete
        self.mu = mlp(obs_size, hidden, act_size, activation, generator=generator, out_gain=0.01)

    def heads(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """``(logits (B, K), pre-tanh (B, C))``."""
        out = self.mu(obs)
        return out[:, : self.discrete], out[:, self.discrete :]

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        logits, pre = self.heads(obs)
        one_hot = F.one_hot(logits.argmax(dim=-1), self.discrete).to(logits.dtype)
        return torch.cat([one_hot, torch.tanh(pre)], dim=-1)

    def relaxed(
        self, obs: torch.Tensor, temperature: float, generator: torch.Generator | None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """``(action (B, K + C), raw (B, K + C))``: the straight-through Gumbel-softmax one-hot
        and ``tanh``, differentiable; ``raw`` the logits and pre-tanh values (regularised)."""
        from uavspec.algos.maddpg.gumbel import gumbel_softmax_st

        raw = self.mu(obs)
        logits, pre = raw[:, : self.discrete], raw[:, self.discrete :]
        sample = gumbel_softmax_st(logits, temperature, generator)
        return torch.cat([sample, torch.tanh(pre)], dim=-1), raw

    def act(
        self, obs: torch.Tensor, deterministic: bool, generator: torch.Generator | None = None
    ) -> torch.Tensor:
        """(B, 1 + C): the goal index as a float, then the tanh channels."""
        logits, pre = self.heads(obs)
        if deterministic:
            index = logits.argmax(dim=-1)
        else:
            index = torch.multinomial(F.softmax(logits, dim=-1), 1, generator=generator)[:, 0]
        return torch.cat([index[:, None].to(pre.dtype), torch.tanh(pre)], dim=-1)


ACTOR_TYPES: dict[str, type[Actor]] = {
    "gaussian": GaussianActor,
    "squashed_gaussian": SquashedGaussianActor,
    "deterministic": DeterministicActor,
    "mixed": MixedActor,
}


def build_actor(spec: dict[str, Any], generator: torch.Generator) -> Actor:
    """An actor from its checkpoint description ``{"type", "obs_size", "act_size", "hidden",
    "activation", **kwargs}`` (weights are initialised, then usually loaded)."""
    args = dict(spec)
    cls = ACTOR_TYPES[args.pop("type")]
    obs_size, act_size = args.pop("obs_size"), args.pop("act_size")
    hidden, activation = tuple(args.pop("hidden")), args.pop("activation")
    return cls(obs_size, act_size, hidden, activation, generator=generator, **args)


class ValueCritic(nn.Module):
    """``V(s)``: (B, D) -> (B,)."""

    def __init__(
        self, obs_size: int, hidden: tuple[int, ...], activation: str, *, generator: torch.Generator
    ) -> None:
        super().__init__()
        self.v = mlp(obs_size, hidden, 1, activation, generator=generator, out_gain=1.0)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return run_layers(self.v, obs).squeeze(-1)


class QCritic(nn.Module):
    """``Q(s, a)``: (B, D), (B, A) -> (B,)."""

    def __init__(
        self,
        obs_size: int,
        act_size: int,
        hidden: tuple[int, ...],
        activation: str,
        *,
        generator: torch.Generator,
    ) -> None:
        super().__init__()
        self.q = mlp(obs_size + act_size, hidden, 1, activation, generator=generator, out_gain=1.0)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.q(torch.cat([obs, action], dim=-1)).squeeze(-1)


@contextlib.contextmanager
def frozen(*modules: nn.Module) -> Iterator[None]:
    """No parameter gradients for ``modules`` inside (an actor step through a critic then
    skips the critic's weight gradients; gradients still flow to the inputs)."""
    params = [p for m in modules for p in m.parameters()]
    for p in params:
        p.requires_grad_(False)
    try:
        yield
    finally:
        for p in params:
            p.requires_grad_(True)


@torch.no_grad()
def polyak_update(target: nn.Module, source: nn.Module, tau: float) -> None:
    """``θ' ← (1 - τ) θ' + τ θ`` for every parameter."""
    for t, s in zip(target.parameters(), source.parameters(), strict=True):
        t.lerp_(s, tau)


def adam(
    params: list[nn.Parameter] | list[torch.Tensor], lr: float, eps: float = 1e-8
) -> torch.optim.Adam:
    """Adam with the fused kernel (same maths, deterministic, ~1.5x faster on small nets)."""
    return torch.optim.Adam(params, lr=lr, eps=eps, fused=True)
