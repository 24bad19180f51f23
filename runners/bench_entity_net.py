"""Wall time of the entity actor-critic (``uavspec.algos.common.entity_nets``) on random
FleetBatches: ``act`` (sampling), ``evaluate`` without gradients and ``evaluate`` + backward,
the best and the median of ``--repeats`` calls after one warm-up, on ``--threads`` CPU threads.

Usage::

    python runners/bench_entity_net.py [--batch 1024] [--units 11] [--features 40] [--lstm 128]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from uavspec.algos.common.entity_config import EntityNetConfig
from uavspec.algos.common.entity_nets import (
    EntityActorCritic,
    FleetBatch,
    fleet_head_usage,
)


def _random_batch(b: int, u: int, f: int, s: int, t: int, g: torch.Generator) -> FleetBatch:
    n = 2 * u
    return FleetBatch(
        entities=torch.randn(b, n, f, generator=g),
        entity_mask=torch.rand(b, n, generator=g) > 0.2,
        scalars=torch.randn(b, s, generator=g),
        type_mask=torch.ones(b, t, dtype=torch.bool),
        unit_mask=torch.rand(b, t, u, generator=g) > 0.3,
        target_mask=torch.rand(b, u, u, generator=g) > 0.3,
    )


def _times_ms(call: Callable[[], object], repeats: int) -> tuple[float, float]:
    call()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return 1e3 * min(times), 1e3 * statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=1024)
    parser.add_argument("--units", type=int, default=11, help="U = E (units a side)")
    parser.add_argument("--features", type=int, default=40)
    parser.add_argument("--scalars", type=int, default=8)
    parser.add_argument("--lstm", type=int, default=None)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--repeats", type=int, default=10)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    uses_unit, uses_target = fleet_head_usage()
    config = EntityNetConfig(lstm=args.lstm)
    u, t = args.units, len(uses_unit)
    net = EntityActorCritic(
        args.features,
        args.scalars,
        t,
        u,
        u,
        config,
        uses_unit=uses_unit,
        uses_target=uses_target,
        generator=torch.Generator().manual_seed(0),
    )
    batch = _random_batch(args.batch, u, args.features, args.scalars, t, torch.Generator())
    sampler = torch.Generator().manual_seed(1)
    actions = net.act(batch, generator=sampler)[0]

    def backward() -> None:
        log_prob, entropy, value, _ = net.evaluate(batch, actions)
        (log_prob.mean() + entropy.mean() + value.mean()).backward()

    def evaluate() -> None:
        with torch.no_grad():
            net.evaluate(batch, actions)

    params = sum(p.numel() for p in net.parameters())
    print(f"B={args.batch} U=E={u} F={args.features} lstm={args.lstm} params={params}")
    print(f"threads={args.threads}, best / median of {args.repeats} [ms]:")
    calls: dict[str, Callable[[], object]] = {
        "act": lambda: net.act(batch, generator=sampler),
        "evaluate (no grad)": evaluate,
        "evaluate + backward": backward,
    }
    for name, call in calls.items():
        best, median = _times_ms(call, args.repeats)
        print(f"  {name:20s} {best:8.1f} {median:8.1f}")


if __name__ == "__main__":
    main()
