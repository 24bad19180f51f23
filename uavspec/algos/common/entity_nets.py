"""The team policy over entities: one command ``(type, unit, target)`` per side and step.

:class:`EntityActorCritic` encodes the entities of a :class:`FleetBatch` with a masked
transformer (:class:`~uavspec.algos.common.entity_encoder.EntityEncoder`), pools own and enemy
embeddings with the scalars into a context (optionally through an LSTM cell, step to step),
then chooses autoregressively (Song et al. 2023, Sec. 1.2): the macro-action *type* from the
context, the *unit* with a pointer over the own units' embeddings (query: context and the
type's embedding), the *target* with a pointer over the enemies' embeddings (query: context,
type embedding and the chosen unit's embedding). Every head is masked by the observation's
action masks. A head that the chosen type does not use adds 0 to the log-probability and the
entropy, and its action entry is 0. ``V(context)`` is the value.

:func:`behaviour_cloning_loss` fits the policy to a teacher's commands (the paper's
initialisation from rule-based play).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import torch
from torch import nn

from uavspec.algos.common.entity_config import EntityNetConfig
from uavspec.algos.common.entity_encoder import EntityEncoder, masked_log_softmax, masked_mean
from uavspec.algos.common.nets import ACTIVATIONS, mlp
from uavspec.fleet.types import ATTACK, MACRO_ACTIONS, FleetObservation

LSTMState = tuple[torch.Tensor, torch.Tensor]
"""``(h, c)``, each (B, H)."""


class FleetBatch(NamedTuple):
    """A :class:`~uavspec.fleet.types.FleetObservation` as torch tensors (B games).

    ``entities`` (B, N, F) float32 with N = U + E: own units ``[:, :U]``, enemies ``[:, U:]``;
    ``entity_mask`` (B, N) bool; ``scalars`` (B, S) float32; ``type_mask`` (B, T) bool;
    ``unit_mask`` (B, T, U) bool; ``target_mask`` (B, U, E) bool (True = allowed).
    """

    entities: torch.Tensor
    entity_mask: torch.Tensor
    scalars: torch.Tensor
    type_mask: torch.Tensor
    unit_mask: torch.Tensor
    target_mask: torch.Tensor

    def take(self, index: torch.Tensor | slice) -> FleetBatch:
        """The games ``index`` of every field (a minibatch)."""
        return FleetBatch(*(t[index] for t in self))


def fleet_batch(obs: FleetObservation, device: torch.device | str) -> FleetBatch:
    """``obs`` as a :class:`FleetBatch` on ``device`` (floats float32, masks bool)."""

    def floats(x: np.ndarray) -> torch.Tensor:
        return torch.as_tensor(np.asarray(x, dtype=np.float32), device=device)

    def bools(x: np.ndarray) -> torch.Tensor:
        return torch.as_tensor(np.asarray(x, dtype=np.bool_), device=device)

    return FleetBatch(
        entities=floats(obs.entities),
        entity_mask=bools(obs.entity_mask),
        scalars=floats(obs.scalars),
        type_mask=bools(obs.type_mask),
        unit_mask=bools(obs.unit_mask),
        target_mask=bools(obs.target_mask),
    )


def fleet_head_usage() -> tuple[tuple[bool, ...], tuple[bool, ...]]:
    """``(uses_unit, uses_target)`` per :data:`~uavspec.fleet.types.MACRO_ACTIONS` type:
    ``none`` uses neither head, ``attack`` both, every other type the unit only."""
    uses_unit = tuple(name != "none" for name in MACRO_ACTIONS)
    uses_target = tuple(code == ATTACK for code in range(len(MACRO_ACTIONS)))
    return uses_unit, uses_target


def reset_state(state: LSTMState | None, starts: torch.Tensor) -> LSTMState | None:
    """``state`` with the rows where ``starts`` (B,) bool is True (a new game) set to zero."""
    if state is None:
        return None
    keep = (~starts).to(state[0].dtype).unsqueeze(-1)
    return state[0] * keep, state[1] * keep


class HeadOutputs(NamedTuple):
    """Every head's log-probabilities given the taken earlier choices (teacher forcing).

    ``type_logp`` (B, T), ``unit_logp`` (B, U), ``target_logp`` (B, E): masked
    log-softmaxes (masked choices ~ -1.7e38, finite); ``uses_unit``, ``uses_target`` (B,)
    bool: whether the taken type uses the head; ``value`` (B,); ``state`` the new LSTM state.
    """

    type_logp: torch.Tensor
    unit_logp: torch.Tensor
    target_logp: torch.Tensor
    uses_unit: torch.Tensor
    uses_target: torch.Tensor
    value: torch.Tensor
    state: LSTMState | None


def _pick(logp: torch.Tensor, index: torch.Tensor) -> torch.Tensor:
    return logp.gather(-1, index.unsqueeze(-1)).squeeze(-1)


def _entropy(logp: torch.Tensor) -> torch.Tensor:
    return -(logp.exp() * logp).sum(dim=-1)


class EntityActorCritic(nn.Module):
    """The team actor-critic over entities (see the module docstring).

    ``uses_unit[t]`` / ``uses_target[t]``: whether type ``t`` uses the unit / target head
    (:func:`fleet_head_usage` for the fleet game); a type that uses the target uses the unit.
    Every weight is drawn from ``generator`` (orthogonal, like :func:`~.nets.mlp`), so two nets
    built from generators with the same seed are identical.
    """

    uses_unit: torch.Tensor
    uses_target: torch.Tensor

    def __init__(
        self,
        entity_features: int,
        scalar_features: int,
        num_types: int,
        units: int,
        enemies: int,
        config: EntityNetConfig,
        *,
        uses_unit: Sequence[bool],
        uses_target: Sequence[bool],
        generator: torch.Generator,
    ) -> None:
        super().__init__()
        sizes = dict(
            entity_features=entity_features,
            scalar_features=scalar_features,
            num_types=num_types,
            units=units,
            enemies=enemies,
        )
        for name, size in sizes.items():
            if size < 1:
                raise ValueError(f"{name} must be >= 1, but got {name}={size}")
        for name, uses in (("uses_unit", uses_unit), ("uses_target", uses_target)):
            if len(uses) != num_types:
                raise ValueError(
                    f"{name} must have one entry per type ({num_types}), but got {len(uses)}"
                )
        if any(t and not u for u, t in zip(uses_unit, uses_target, strict=True)):
            raise ValueError(
                f"a type that uses the target must use the unit, but got "
                f"uses_unit={tuple(uses_unit)}, uses_target={tuple(uses_target)}"
            )
        self.config = config
        self.sizes = sizes
        self.register_buffer("uses_unit", torch.tensor(list(uses_unit)), persistent=False)
        self.register_buffer("uses_target", torch.tensor(list(uses_target)), persistent=False)
        d, act, g = config.embed_dim, config.activation, generator
        self.encoder = EntityEncoder(
            entity_features,
            units,
            d,
            config.attention_heads,
            config.encoder_layers,
            config.feedforward,
            act,
            generator=g,
        )
        self.scalars = nn.Sequential(
            mlp(scalar_features, (), d, act, generator=g, out_gain=math.sqrt(2)), ACTIVATIONS[act]()
        )
        self.context = nn.Sequential(
            mlp(3 * d, (), d, act, generator=g, out_gain=math.sqrt(2)), ACTIVATIONS[act]()
        )
        self.lstm: nn.LSTMCell | None = None
        c = d
        if config.lstm is not None:
            self.lstm = nn.LSTMCell(d, config.lstm)
            for name, param in self.lstm.named_parameters():
                if name.startswith("weight"):
                    nn.init.orthogonal_(param, 1.0, generator=g)
                else:
                    nn.init.zeros_(param)
            c = config.lstm
        hidden = config.head_hidden
        self.type_head = mlp(c, hidden, num_types, act, generator=g, out_gain=0.01)
        self.type_embed = nn.Parameter(torch.empty(num_types, d))
        nn.init.normal_(self.type_embed, std=1.0, generator=g)
        self.unit_query = mlp(c + d, hidden, d, act, generator=g, out_gain=0.01)
        self.unit_key = mlp(d, (), d, act, generator=g, out_gain=1.0)
        self.target_query = mlp(c + 2 * d, hidden, d, act, generator=g, out_gain=0.01)
        self.target_key = mlp(d, (), d, act, generator=g, out_gain=1.0)
        self.value = mlp(c, config.value_hidden, 1, act, generator=g, out_gain=1.0)

    def initial_state(self, batch_size: int) -> LSTMState | None:
        """Zeros ``(h, c)`` (B, H) each with an LSTM; None without."""
        if self.lstm is None:
            return None
        zeros = torch.zeros(batch_size, self.lstm.hidden_size, device=self.type_embed.device)
        return zeros, zeros.clone()

    def _check(self, batch: FleetBatch) -> None:
        b = batch.entities.shape[0]
        s = self.sizes
        u, e, t = s["units"], s["enemies"], s["num_types"]
        expected = {
            "entities": (b, u + e, s["entity_features"]),
            "entity_mask": (b, u + e),
            "scalars": (b, s["scalar_features"]),
            "type_mask": (b, t),
            "unit_mask": (b, t, u),
            "target_mask": (b, u, e),
        }
        for name, shape in expected.items():
            got = tuple(getattr(batch, name).shape)
            if got != shape:
                raise ValueError(f"{name} must have shape {shape}, but got {name}.shape={got}")

    def _encode(
        self, batch: FleetBatch, state: LSTMState | None
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, LSTMState | None]:
        """``(context (B, C), own (B, U, D), enemy (B, E, D), new state)``."""
        self._check(batch)
        u = self.sizes["units"]
        h = self.encoder(batch.entities, batch.entity_mask)
        own, enemy = h[:, :u], h[:, u:]
        pooled = torch.cat(
            [
                masked_mean(own, batch.entity_mask[:, :u]),
                masked_mean(enemy, batch.entity_mask[:, u:]),
                self.scalars(batch.scalars),
            ],
            dim=-1,
        )
        context = self.context(pooled)
        if self.lstm is None:
            if state is not None:
                raise ValueError("state must be None for a net without an LSTM (config.lstm)")
            return context, own, enemy, None
        if state is None:
            state = self.initial_state(context.shape[0])
        h_new, c_new = self.lstm(context, state)
        return h_new, own, enemy, (h_new, c_new)

    def completable_masks(self, batch: FleetBatch) -> tuple[torch.Tensor, torch.Tensor]:
        """``(type_mask (B, T), unit_mask (B, T, U))`` without dead ends: a target-using type
        keeps only the units with an allowed target, a unit-using type is allowed only with
        an allowed unit. Every complete command allowed by the batch's masks stays allowed,
        so sampling never reaches a head with no choice (``none`` needs no unit)."""
        has_target = batch.target_mask.any(dim=-1)  # (B, U)
        unit_mask = batch.unit_mask & (~self.uses_target[:, None] | has_target[:, None, :])
        type_mask = batch.type_mask & (~self.uses_unit | unit_mask.any(dim=-1))
        return type_mask, unit_mask

    def _type_logp(self, context: torch.Tensor, type_mask: torch.Tensor) -> torch.Tensor:
        return masked_log_softmax(self.type_head(context), type_mask)

    def _unit_logp(
        self, context: torch.Tensor, own: torch.Tensor, unit_mask: torch.Tensor, kind: torch.Tensor
    ) -> torch.Tensor:
        rows = torch.arange(kind.shape[0], device=kind.device)
        query = self.unit_query(torch.cat([context, self.type_embed[kind]], dim=-1))
        logits = torch.einsum("bud,bd->bu", self.unit_key(own), query) / math.sqrt(query.shape[-1])
        return masked_log_softmax(logits, unit_mask[rows, kind])

    def _target_logp(
        self,
        context: torch.Tensor,
        own: torch.Tensor,
        enemy: torch.Tensor,
        batch: FleetBatch,
        kind: torch.Tensor,
        unit: torch.Tensor,
    ) -> torch.Tensor:
        rows = torch.arange(kind.shape[0], device=kind.device)
        query = self.target_query(torch.cat([context, self.type_embed[kind], own[rows, unit]], -1))
        logits = torch.einsum("bed,bd->be", self.target_key(enemy), query)
        return masked_log_softmax(
            logits / math.sqrt(query.shape[-1]), batch.target_mask[rows, unit]
        )

    def forward(
        self, batch: FleetBatch, actions: torch.Tensor, state: LSTMState | None = None
    ) -> HeadOutputs:
        """Every head's log-probabilities given ``actions`` (B, 3) int64 as the earlier
        choices; unused entries of ``actions`` are read as 0."""
        context, own, enemy, new_state = self._encode(batch, state)
        type_mask, unit_mask = self.completable_masks(batch)
        kind = actions[:, 0]
        uses_unit, uses_target = self.uses_unit[kind], self.uses_target[kind]
        unit = torch.where(uses_unit, actions[:, 1], 0)
        return HeadOutputs(
            type_logp=self._type_logp(context, type_mask),
            unit_logp=self._unit_logp(context, own, unit_mask, kind),
            target_logp=self._target_logp(context, own, enemy, batch, kind, unit),
            uses_unit=uses_unit,
            uses_target=uses_target,
            value=self.value(context).squeeze(-1),
            state=new_state,
        )

    @torch.no_grad()
    def act(
        self,
        batch: FleetBatch,
        state: LSTMState | None = None,
        *,
        generator: torch.Generator | None,
        deterministic: bool = False,
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, LSTMState | None]:
        """``(actions (B, 3) int64, log_prob (B,), value (B,), new state)``, without gradients.

        Each head is sampled from ``generator`` (on the batch's device) in turn, given the
        earlier choices, or with ``deterministic`` its argmax in turn (``generator`` unused).
        """
        if generator is None and not deterministic:
            raise ValueError("generator must be a torch.Generator when sampling")

        def choose(logp: torch.Tensor) -> torch.Tensor:
            if deterministic:
                return logp.argmax(dim=-1)
            return torch.multinomial(logp.exp(), 1, generator=generator).squeeze(-1)

        context, own, enemy, new_state = self._encode(batch, state)
        type_mask, unit_mask = self.completable_masks(batch)
        type_logp = self._type_logp(context, type_mask)
        kind = choose(type_logp)
        uses_unit, uses_target = self.uses_unit[kind], self.uses_target[kind]
        unit_logp = self._unit_logp(context, own, unit_mask, kind)
        unit = torch.where(uses_unit, choose(unit_logp), 0)
        target_logp = self._target_logp(context, own, enemy, batch, kind, unit)
        target = torch.where(uses_target, choose(target_logp), 0)
        log_prob = (
            _pick(type_logp, kind)
            + torch.where(uses_unit, _pick(unit_logp, unit), 0.0)
            + torch.where(uses_target, _pick(target_logp, target), 0.0)
        )
        actions = torch.stack([kind, unit, target], dim=-1)
        return actions, log_prob, self.value(context).squeeze(-1), new_state

    def evaluate(
        self, batch: FleetBatch, actions: torch.Tensor, state: LSTMState | None = None
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, LSTMState | None]:
        """``(log_prob (B,), entropy (B,), value (B,), new state)`` of ``actions`` (B, 3).

        ``log_prob`` is the joint ``log π(type) + log π(unit | type) + log π(target | type,
        unit)`` over the heads the type uses. ``entropy`` is the sum of each used head's
        entropy at the taken prefix, ``H(type) + H(unit | type) + H(target | type, unit)``:
        for actions drawn from the policy an unbiased one-sample estimate of the joint
        entropy (the exact one would average the later heads over every earlier choice).
        """
        out = self(batch, actions, state)
        unit = torch.where(out.uses_unit, actions[:, 1], 0)
        target = torch.where(out.uses_target, actions[:, 2], 0)
        log_prob = (
            _pick(out.type_logp, actions[:, 0])
            + torch.where(out.uses_unit, _pick(out.unit_logp, unit), 0.0)
            + torch.where(out.uses_target, _pick(out.target_logp, target), 0.0)
        )
        entropy = (
            _entropy(out.type_logp)
            + torch.where(out.uses_unit, _entropy(out.unit_logp), 0.0)
            + torch.where(out.uses_target, _entropy(out.target_logp), 0.0)
        )
        return log_prob, entropy, out.value, out.state

    def valid(self, batch: FleetBatch, actions: torch.Tensor) -> torch.Tensor:
        """(B,) bool: ``actions`` (B, 3) are allowed by the batch's masks, with every unused
        entry 0."""
        t, u, e = self.sizes["num_types"], self.sizes["units"], self.sizes["enemies"]
        kind, unit, target = actions.unbind(-1)
        in_range = (kind >= 0) & (kind < t) & (unit >= 0) & (unit < u) & (target >= 0)
        in_range &= target < e
        rows = torch.arange(actions.shape[0], device=actions.device)
        kind, unit, target = kind.clamp(0, t - 1), unit.clamp(0, u - 1), target.clamp(0, e - 1)
        uses_unit, uses_target = self.uses_unit[kind], self.uses_target[kind]
        ok = in_range & batch.type_mask[rows, kind]
        ok &= torch.where(uses_unit, batch.unit_mask[rows, kind, unit], unit == 0)
        ok &= torch.where(uses_target, batch.target_mask[rows, unit, target], target == 0)
        return ok


class HeadTerm(NamedTuple):
    """One head's part of the behaviour-cloning loss: ``loss`` (B,) per sample, ``used`` (B,)
    bool where the head counts, ``correct`` (B,) bool the argmax equals the teacher's choice
    (a continuous head, scored by squared error, would give its error and no ``correct``)."""

    loss: torch.Tensor
    used: torch.Tensor
    correct: torch.Tensor | None


def discrete_head_terms(out: HeadOutputs, actions: torch.Tensor) -> dict[str, HeadTerm]:
    """The cross-entropy (negative log-likelihood) of the teacher's ``actions`` (B, 3) for the
    ``type``, ``unit`` and ``target`` heads."""
    kind = actions[:, 0]
    unit = torch.where(out.uses_unit, actions[:, 1], 0)
    target = torch.where(out.uses_target, actions[:, 2], 0)
    heads = {
        "type": (out.type_logp, kind, torch.ones_like(out.uses_unit)),
        "unit": (out.unit_logp, unit, out.uses_unit),
        "target": (out.target_logp, target, out.uses_target),
    }
    return {
        name: HeadTerm(-_pick(logp, index), used, logp.argmax(dim=-1) == index)
        for name, (logp, index, used) in heads.items()
    }


def behaviour_cloning_loss(
    net: EntityActorCritic,
    batch: FleetBatch,
    actions: torch.Tensor,
    state: LSTMState | None = None,
) -> tuple[torch.Tensor, dict[str, float]]:
    """``(loss, metrics)``: the mean over the batch of the teacher's negative log-likelihood,
    ``-log π(actions)``, i.e. the cross-entropy summed over the heads each type uses (the
    KL divergence to the teacher's one-hot choices, up to a constant; Song et al. 2023, Sec. 2).

    ``metrics``: ``loss``, ``nll/<head>`` (the mean over samples using the head) and
    ``accuracy/<head>`` (the argmax at the teacher's prefix is the teacher's choice, over the
    samples using the head; NaN when none does) for ``type``, ``unit``, ``target``, and
    ``accuracy/joint`` (every used head right). Raises ``ValueError`` when a teacher action
    is not allowed by the masks (its likelihood would be ~0).
    """
    if not bool(net.valid(batch, actions).all()):
        bad = int((~net.valid(batch, actions)).sum())
        raise ValueError(
            f"actions must be allowed by the batch's masks, but got {bad} disallowed of "
            f"{actions.shape[0]}"
        )
    terms = discrete_head_terms(net(batch, actions, state), actions)
    per_sample = torch.stack([torch.where(t.used, t.loss, 0.0) for t in terms.values()])
    loss = per_sample.sum(dim=0).mean()
    metrics = {"loss": float(loss.detach())}
    joint = torch.ones_like(actions[:, 0], dtype=torch.bool)
    for name, term in terms.items():
        used = term.used
        count = int(used.sum())
        nan = float("nan")
        metrics[f"nll/{name}"] = float(term.loss.detach()[used].mean()) if count else nan
        if term.correct is not None:
            metrics[f"accuracy/{name}"] = float(term.correct[used].float().mean()) if count else nan
            joint &= term.correct | ~used
    metrics["accuracy/joint"] = float(joint.float().mean())
    return loss, metrics
