"""The entity actor-critic: masks, invariances, log-probabilities, seeding, LSTM state and
behaviour cloning, on hand-made and random FleetBatches (no simulator)."""

from __future__ import annotations

import math

import numpy as np
import pydantic
import pytest
import torch

from uavspec.algos.common.entity_config import EntityNetConfig
from uavspec.algos.common.entity_nets import (
    EntityActorCritic,
    FleetBatch,
    behaviour_cloning_loss,
    fleet_batch,
    fleet_head_usage,
    reset_state,
)
from uavspec.fleet.types import ATTACK, MACRO_ACTIONS, FleetObservation

F_, S_, U_, E_ = 6, 3, 3, 4  # U != E catches a transposed pointer
NONE, ATK, MOVE, TURN = 0, 1, 2, 3  # none: no head; attack: unit and target; others: unit
USES_UNIT = (False, True, True, True)
USES_TARGET = (False, True, False, False)
T_ = len(USES_UNIT)
SMALL = EntityNetConfig(
    embed_dim=16,
    attention_heads=2,
    encoder_layers=2,
    feedforward=32,
    head_hidden=(32,),
    value_hidden=(32,),
)


def _net(config: EntityNetConfig = SMALL, seed: int = 0) -> EntityActorCritic:
    return EntityActorCritic(
        F_,
        S_,
        T_,
        U_,
        E_,
        config,
        uses_unit=USES_UNIT,
        uses_target=USES_TARGET,
        generator=torch.Generator().manual_seed(seed),
    )


def _batch(seed: int, b: int = 32, p: float = 0.5) -> FleetBatch:
    """Random features and masks, each mask entry True with probability ``p`` (``none``
    always allowed), as the contract says: masked entities' features are zero, only seen units
    act or are attacked. Types may have no unit, units no target (the net must cope)."""
    g = torch.Generator().manual_seed(seed)
    entity_mask = torch.rand(b, U_ + E_, generator=g) < p
    entities = torch.randn(b, U_ + E_, F_, generator=g) * entity_mask[..., None]
    type_mask = torch.rand(b, T_, generator=g) < p
    type_mask[:, NONE] = True
    own, enemy = entity_mask[:, :U_], entity_mask[:, U_:]
    unit_mask = (torch.rand(b, T_, U_, generator=g) < p) & own[:, None]
    target_mask = (torch.rand(b, U_, E_, generator=g) < p) & own[..., None] & enemy[:, None]
    return FleetBatch(
        entities=entities,
        entity_mask=entity_mask,
        scalars=torch.randn(b, S_, generator=g),
        type_mask=type_mask,
        unit_mask=unit_mask,
        target_mask=target_mask,
    )


def _allowed(batch: FleetBatch, actions: torch.Tensor) -> list[bool]:
    """Whether each command is allowed, written out (unused entries must be 0)."""
    types, units, targets = (m.numpy() for m in batch[3:])
    out = []
    for i, (t, u, e) in enumerate(actions.tolist()):
        ok = bool(types[i, t])
        ok &= bool(units[i, t, u]) if USES_UNIT[t] else u == 0
        ok &= bool(targets[i, u, e]) if USES_TARGET[t] else e == 0
        out.append(ok)
    return out


def _gen(seed: int) -> torch.Generator:
    return torch.Generator().manual_seed(seed)


@pytest.mark.parametrize("p", [0.2, 0.5, 0.8])
def test_sampled_and_greedy_commands_are_allowed_under_random_masks(p: float) -> None:
    net = _net()
    for seed in range(15):
        batch = _batch(seed, b=64, p=p)
        for deterministic in (False, True):
            actions, *_ = net.act(batch, generator=_gen(seed), deterministic=deterministic)
            assert actions.dtype == torch.int64 and actions.shape == (64, 3)
            assert all(_allowed(batch, actions))
            assert net.valid(batch, actions).all()
    # a dead end, attack's only unit without a target, is never chosen
    batch = _batch(99, b=64, p=1.0)
    batch.type_mask[:] = torch.tensor([True, True, False, False])
    batch.unit_mask[:, ATK] = torch.tensor([True, False, False])
    batch.target_mask[:, 0] = False
    actions, *_ = net.act(batch, generator=_gen(0))
    assert (actions == 0).all()


def test_masked_entities_features_change_no_output() -> None:
    net, batch = _net(), _batch(1)
    actions, *_ = net.act(batch, generator=_gen(5))
    noisy = batch.entities + 1e3 * torch.randn(batch.entities.shape, generator=_gen(2))
    noisy[0, ~batch.entity_mask[0]] = float("nan")
    other = batch._replace(
        entities=torch.where(batch.entity_mask[..., None], batch.entities, noisy)
    )
    for a, b in zip(net(batch, actions), net(other, actions), strict=True):
        if isinstance(a, torch.Tensor):
            assert torch.equal(a, b)
    assert torch.equal(net.act(other, generator=_gen(5))[0], actions)


def test_a_masked_enemy_is_the_same_as_no_enemy() -> None:
    """Padding invariance: no weight depends on the number of entities, so the net for E - 1
    enemies with the same weights must give what the E-enemy net gives with the last masked."""
    net = _net()
    smaller = EntityActorCritic(
        F_,
        S_,
        T_,
        U_,
        E_ - 1,
        SMALL,
        uses_unit=USES_UNIT,
        uses_target=USES_TARGET,
        generator=_gen(9),
    )
    smaller.load_state_dict(net.state_dict())
    batch = _batch(14, b=64, p=0.8)
    batch.entity_mask[:, -1] = False
    batch.entities[:, -1] = 0.0
    batch.target_mask[:, :, -1] = False
    cut = batch._replace(
        entities=batch.entities[:, :-1],
        entity_mask=batch.entity_mask[:, :-1],
        target_mask=batch.target_mask[:, :, :-1],
    )
    actions, *_ = net.act(batch, generator=_gen(0))
    a, b = net(batch, actions), smaller(cut, actions)
    for name in ("type_logp", "unit_logp", "value"):
        torch.testing.assert_close(getattr(b, name), getattr(a, name))
    rows = batch.target_mask[torch.arange(64), actions[:, 1]].any(-1)  # not all masked
    assert rows.sum() > 32
    torch.testing.assert_close(b.target_logp[rows], a.target_logp[rows, :-1])
    greedy = net.act(batch, generator=None, deterministic=True)[0]
    assert torch.equal(smaller.act(cut, generator=None, deterministic=True)[0], greedy)


def test_permuting_enemies_permutes_target_logits_only() -> None:
    net, batch = _net(), _batch(2, p=0.7)
    actions, *_ = net.act(batch, generator=_gen(0))
    perm = torch.tensor([2, 0, 3, 1])
    entities = batch.entities.clone()
    entities[:, U_:] = batch.entities[:, U_ + perm]
    entity_mask = batch.entity_mask.clone()
    entity_mask[:, U_:] = batch.entity_mask[:, U_ + perm]
    permuted = batch._replace(
        entities=entities, entity_mask=entity_mask, target_mask=batch.target_mask[:, :, perm]
    )
    a, b = net(batch, actions), net(permuted, actions)
    torch.testing.assert_close(b.target_logp, a.target_logp[:, perm])
    for name in ("type_logp", "unit_logp", "value"):
        torch.testing.assert_close(getattr(b, name), getattr(a, name))


def test_permuting_own_units_permutes_unit_logits() -> None:
    net, batch = _net(), _batch(3, p=0.7)
    actions, *_ = net.act(batch, generator=_gen(0))
    perm = torch.tensor([1, 2, 0])  # new slot i holds old unit perm[i]
    inverse = torch.argsort(perm)
    entities, entity_mask = batch.entities.clone(), batch.entity_mask.clone()
    entities[:, :U_], entity_mask[:, :U_] = batch.entities[:, perm], batch.entity_mask[:, perm]
    permuted = batch._replace(
        entities=entities,
        entity_mask=entity_mask,
        unit_mask=batch.unit_mask[:, :, perm],
        target_mask=batch.target_mask[:, perm],
    )
    moved = actions.clone()
    moved[:, 1] = torch.where(net.uses_unit[actions[:, 0]], inverse[actions[:, 1]], 0)
    a, b = net(batch, actions), net(permuted, moved)
    torch.testing.assert_close(b.unit_logp, a.unit_logp[:, perm])
    used = a.uses_unit  # rows of none read unit slot 0: a different unit after the permutation
    torch.testing.assert_close(b.target_logp[used], a.target_logp[used])
    torch.testing.assert_close(net.evaluate(permuted, moved)[0], net.evaluate(batch, actions)[0])


def test_no_nan_when_every_enemy_or_every_entity_is_masked() -> None:
    net = _net(SMALL.model_copy(update={"lstm": 8}))
    for masked in (slice(U_, None), slice(None)):
        batch = _batch(4, p=0.9)
        batch.entity_mask[:, masked] = False
        batch.entities[:, masked] = 0.0
        batch.target_mask[:] = False  # attack has no target: a dead end everywhere
        if masked == slice(None):
            batch.unit_mask[:] = False
        actions, log_prob, value, state = net.act(batch, generator=_gen(0))
        assert (actions[:, 0] != ATK).all() and all(_allowed(batch, actions))
        assert state is not None
        forced = actions.clone()
        forced[:, 0] = ATK  # evaluate a command whose heads have no allowed choice at all
        net.zero_grad()
        lp, entropy, v, _ = net.evaluate(batch, forced)
        (lp.clamp(min=-1e6).mean() + entropy.mean() + v.mean()).backward()
        for t in (log_prob, value, state[0], entropy, v):
            assert torch.isfinite(t).all()
        assert all(torch.isfinite(p.grad).all() for p in net.parameters() if p.grad is not None)


@pytest.mark.parametrize("lstm", [None, 8])
def test_act_log_prob_equals_evaluate(lstm: int | None) -> None:
    net, batch = _net(SMALL.model_copy(update={"lstm": lstm})), _batch(5, b=128)
    state = net.initial_state(128)
    if state is not None:
        state = (torch.randn(128, 8, generator=_gen(1)), torch.randn(128, 8, generator=_gen(2)))
    actions, log_prob, value, new_state = net.act(batch, state, generator=_gen(3))
    lp, entropy, v, ev_state = net.evaluate(batch, actions, state)
    torch.testing.assert_close(lp, log_prob)
    torch.testing.assert_close(v, value)
    assert (entropy >= 0).all() and (lp <= 0).all()
    if lstm is not None:
        assert new_state is not None and ev_state is not None
        torch.testing.assert_close(ev_state[0], new_state[0])
    # the joint log-probability is the sum of the used heads' log-probabilities
    out = net(batch, actions)
    rows = torch.arange(128)
    kind, unit, target = actions.unbind(-1)
    manual = out.type_logp[rows, kind]
    uses_u, uses_t = torch.tensor(USES_UNIT)[kind], torch.tensor(USES_TARGET)[kind]
    manual = manual + torch.where(uses_u, out.unit_logp[rows, unit], 0.0)
    manual = manual + torch.where(uses_t, out.target_logp[rows, target], 0.0)
    torch.testing.assert_close(net.evaluate(batch, actions)[0], manual)


def _only(kind: int, units: int, targets: int, b: int = 4) -> FleetBatch:
    """Only type ``kind`` allowed (and none, unless kind is none), ``units`` own units that
    may carry it out, ``targets`` enemies each may attack."""
    batch = _batch(6, b=b, p=1.0)
    batch.type_mask[:] = False
    batch.type_mask[:, kind] = True
    batch.unit_mask[:] = False
    batch.unit_mask[:, kind, :units] = True
    batch.target_mask[:] = False
    batch.target_mask[:, :, :targets] = True
    return batch


@pytest.mark.parametrize("kind", [NONE, ATK, MOVE])
def test_single_allowed_command_has_log_prob_and_entropy_zero(kind: int) -> None:
    net = _net()
    batch = _only(kind, units=1, targets=1)
    if kind != NONE:  # none stays allowed by the contract: remove it for a single choice
        batch.type_mask[:, NONE] = False
    actions, log_prob, *_ = net.act(batch, generator=_gen(0))
    expected = [kind, 0, 0]
    assert actions.tolist() == [expected] * 4
    lp, entropy, *_ = net.evaluate(batch, actions)
    assert torch.equal(lp, torch.zeros(4)) and torch.equal(log_prob, torch.zeros(4))
    assert torch.equal(entropy, torch.zeros(4))


def test_unused_heads_add_nothing() -> None:
    net = _net()
    batch = _only(MOVE, units=3, targets=4)
    batch.type_mask[:, NONE] = False
    actions = torch.tensor([[MOVE, 1, 0], [MOVE, 2, 0], [MOVE, 0, 0], [MOVE, 1, 0]])
    out = net(batch, actions)
    lp, entropy, *_ = net.evaluate(batch, actions)
    rows = torch.arange(4)
    torch.testing.assert_close(lp, out.unit_logp[rows, actions[:, 1]])  # type is certain
    unit_entropy = -(out.unit_logp.exp() * out.unit_logp).sum(-1)
    torch.testing.assert_close(entropy, unit_entropy)
    assert (entropy > 0).all() and (entropy <= math.log(3) + 1e-6).all()
    garbage = actions.clone()
    garbage[:, 2] = torch.tensor([3, -1, 7, 2])  # the unused target entry is not read
    torch.testing.assert_close(net.evaluate(batch, garbage)[0], lp)
    none = torch.tensor([[NONE, 2, 3]] * 4)  # none: the type head alone
    batch.type_mask[:, NONE] = True
    out = net(batch, none)
    torch.testing.assert_close(net.evaluate(batch, none)[0], out.type_logp[:, NONE])
    assert not net.valid(batch, none).any()  # unused entries must be 0 to be a valid command


def test_sampling_is_deterministic_per_generator_seed() -> None:
    net, batch = _net(), _batch(7, b=256, p=0.8)
    a1, lp1, *_ = net.act(batch, generator=_gen(11))
    a2, lp2, *_ = net.act(batch, generator=_gen(11))
    a3, *_ = net.act(batch, generator=_gen(12))
    assert torch.equal(a1, a2) and torch.equal(lp1, lp2)
    assert not torch.equal(a1, a3)
    with pytest.raises(ValueError, match="generator"):
        net.act(batch, generator=None)


def test_deterministic_takes_each_heads_argmax_in_sequence() -> None:
    net, batch = _net(seed=3), _batch(8, b=128, p=0.8)
    actions, *_ = net.act(batch, generator=None, deterministic=True)
    out = net(batch, actions)  # the heads given this prefix
    kind, unit, target = actions.unbind(-1)
    assert torch.equal(kind, out.type_logp.argmax(-1))
    assert torch.equal(unit[out.uses_unit], out.unit_logp.argmax(-1)[out.uses_unit])
    assert torch.equal(target[out.uses_target], out.target_logp.argmax(-1)[out.uses_target])
    assert out.uses_target.any() and (out.uses_unit & ~out.uses_target).any()


def test_same_seed_builds_identical_nets_without_the_global_rng() -> None:
    torch.manual_seed(1)
    a = _net(seed=4).state_dict()
    torch.manual_seed(2)
    b = _net(seed=4).state_dict()
    c = _net(seed=5).state_dict()
    assert a.keys() == b.keys()
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert not all(torch.equal(a[k], c[k]) for k in a)


def test_lstm_state_carries_over_time_and_resets() -> None:
    net, batch = _net(SMALL.model_copy(update={"lstm": 8})), _batch(9, b=16)
    zeros = net.initial_state(16)
    assert zeros is not None and torch.equal(zeros[0], torch.zeros(16, 8))
    out0 = net(batch, torch.zeros(16, 3, dtype=torch.int64), None)
    out_zero = net(batch, torch.zeros(16, 3, dtype=torch.int64), zeros)
    assert torch.equal(out0.type_logp, out_zero.type_logp)  # None state = zeros
    assert out0.state is not None
    out1 = net(batch, torch.zeros(16, 3, dtype=torch.int64), out0.state)  # the same batch later
    assert not torch.allclose(out1.type_logp, out0.type_logp)
    assert not torch.allclose(out1.value, out0.value)
    starts = torch.arange(16) < 5
    reset = reset_state(out0.state, starts)
    assert reset is not None
    assert torch.equal(reset[0][:5], torch.zeros(5, 8))
    assert torch.equal(reset[1][5:], out0.state[1][5:])
    assert reset_state(None, starts) is None


def test_net_without_lstm_has_no_state() -> None:
    net, batch = _net(), _batch(10, b=8)
    assert net.initial_state(8) is None
    assert net.act(batch, None, generator=_gen(0))[3] is None
    with pytest.raises(ValueError, match="state must be None"):
        net.act(batch, (torch.zeros(8, 4), torch.zeros(8, 4)), generator=_gen(0))


def _teacher(batch: FleetBatch, seed: int) -> torch.Tensor:
    """A random allowed command per game (attack half the time it is allowed): the labels
    to memorise."""
    rng = np.random.default_rng(seed)
    rows = []
    for i in range(batch.entities.shape[0]):
        kinds = [
            t
            for t in range(T_)
            if batch.type_mask[i, t]
            and (not USES_UNIT[t] or batch.unit_mask[i, t].any())
            and (not USES_TARGET[t] or (batch.unit_mask[i, t] & batch.target_mask[i].any(-1)).any())
        ]
        t = ATK if ATK in kinds and rng.random() < 0.5 else int(rng.choice(kinds))
        u = e = 0
        if USES_UNIT[t]:
            units = batch.unit_mask[i, t] & (
                batch.target_mask[i].any(-1) if USES_TARGET[t] else True
            )
            u = int(rng.choice(np.flatnonzero(units.numpy())))
        if USES_TARGET[t]:
            e = int(rng.choice(np.flatnonzero(batch.target_mask[i, u].numpy())))
        rows.append([t, u, e])
    return torch.tensor(rows)


def test_behaviour_cloning_fits_a_small_teacher_dataset() -> None:
    torch.manual_seed(0)
    net, batch = _net(), _batch(11, b=64, p=0.8)
    actions = _teacher(batch, seed=0)
    assert all(_allowed(batch, actions)) and (actions[:, 0] == ATK).sum() >= 10
    optimiser = torch.optim.Adam(net.parameters(), lr=1e-2)
    first, metrics = behaviour_cloning_loss(net, batch, actions)
    lp, *_ = net.evaluate(batch, actions)
    torch.testing.assert_close(first, -lp.mean())  # the loss is the mean NLL
    for _ in range(150):
        loss, metrics = behaviour_cloning_loss(net, batch, actions)
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
    assert metrics["loss"] < 0.1 * float(first.detach())
    for head in ("type", "unit", "target", "joint"):
        assert metrics[f"accuracy/{head}"] >= 0.95, metrics


def test_behaviour_cloning_metrics_and_refusal() -> None:
    net = _net()
    batch = _only(NONE, units=0, targets=0)
    none = torch.zeros(4, 3, dtype=torch.int64)
    loss, metrics = behaviour_cloning_loss(net, batch, none)
    assert float(loss.detach()) == 0.0 and metrics["accuracy/joint"] == 1.0
    assert math.isnan(metrics["accuracy/unit"]) and math.isnan(metrics["nll/target"])
    with pytest.raises(ValueError, match="1 disallowed of 4"):
        behaviour_cloning_loss(net, batch, torch.tensor([[0, 0, 0]] * 3 + [[MOVE, 0, 0]]))


@pytest.mark.parametrize("lstm", [None, 8])
def test_gradient_reaches_every_parameter(lstm: int | None) -> None:
    net, batch = _net(SMALL.model_copy(update={"lstm": lstm})), _batch(12, b=64, p=0.8)
    actions, *_ = net.act(batch, generator=_gen(0))
    assert (actions[:, 0] == ATK).any()
    state = None if lstm is None else (torch.randn(64, 8, generator=_gen(1)), torch.zeros(64, 8))
    lp, entropy, value, _ = net.evaluate(batch, actions, state)  # a non-zero h reaches weight_hh
    (-lp.mean() - 0.01 * entropy.mean() + value.square().mean()).backward()
    for name, param in net.named_parameters():
        assert param.grad is not None and param.grad.abs().sum() > 0, name


def test_constructor_and_batch_shapes_are_checked() -> None:
    with pytest.raises(ValueError, match="must use the unit"):
        EntityActorCritic(
            F_,
            S_,
            2,
            U_,
            E_,
            SMALL,
            uses_unit=(False, False),
            uses_target=(False, True),
            generator=_gen(0),
        )
    with pytest.raises(ValueError, match="one entry per type"):
        EntityActorCritic(
            F_, S_, T_, U_, E_, SMALL, uses_unit=(True,), uses_target=(False,), generator=_gen(0)
        )
    batch = _batch(13, b=4)
    with pytest.raises(ValueError, match=r"target_mask must have shape \(4, 3, 4\)"):
        _net().act(batch._replace(target_mask=batch.target_mask[:, :, :3]), generator=_gen(0))


def test_config_is_strict_and_checks_the_heads() -> None:
    config = EntityNetConfig()
    assert (config.embed_dim, config.attention_heads, config.encoder_layers, config.lstm) == (
        64,
        4,
        2,
        None,
    )
    with pytest.raises(pydantic.ValidationError, match="multiple of attention_heads"):
        EntityNetConfig(embed_dim=30, attention_heads=4)
    with pytest.raises(pydantic.ValidationError):
        EntityNetConfig(lstm=0)
    with pytest.raises(pydantic.ValidationError):
        EntityNetConfig(embed=64)  # type: ignore[call-arg]
    with pytest.raises(pydantic.ValidationError, match="head_hidden"):
        EntityNetConfig(head_hidden=(0,))


def test_fleet_batch_and_head_usage_follow_the_fleet_vocabulary() -> None:
    uses_unit, uses_target = fleet_head_usage()
    assert len(uses_unit) == len(MACRO_ACTIONS) == len(uses_target)
    assert (uses_unit[0], uses_target[0]) == (False, False)
    assert (uses_unit[ATTACK], uses_target[ATTACK]) == (True, True)
    assert sum(uses_target) == 1 and sum(uses_unit) == len(MACRO_ACTIONS) - 1
    n, u, t = 2, 11, len(MACRO_ACTIONS)
    obs = FleetObservation(
        entities=np.ones((n, 2 * u, 40)),
        entity_mask=np.ones((n, 2 * u), dtype=np.int8),
        scalars=np.zeros((n, 5)),
        type_mask=np.ones((n, t), dtype=bool),
        unit_mask=np.ones((n, t, u), dtype=bool),
        target_mask=np.ones((n, u, u), dtype=bool),
    )
    batch = fleet_batch(obs, "cpu")
    assert batch.entities.dtype == torch.float32 and batch.entity_mask.dtype == torch.bool
    assert batch.unit_mask.shape == (n, t, u)
    net = EntityActorCritic(
        40,
        5,
        t,
        u,
        u,
        SMALL,
        uses_unit=uses_unit,
        uses_target=uses_target,
        generator=_gen(0),
    )
    actions, *_ = net.act(batch, generator=_gen(0))
    assert net.valid(batch, actions).all()
    assert batch.take(slice(0, 1)).entities.shape == (1, 2 * u, 40)
