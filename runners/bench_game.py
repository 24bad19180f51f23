"""Agent-step throughput of a 1-vs-1 game, side by side with VMAS and PettingZoo's MPE2.

Measures, in one run, :class:`uavspec.envs.game.BatchedGame` on ``specs/pursuit_1v1.yaml``
(point masses) and ``specs/bench/pursuit_1v1_quadrotor.yaml`` (velocity-controlled
quadrotors) at each N, VMAS ``simple_tag`` with 1 adversary, 1 good agent and no landmarks
(torch on the CPU, one thread) at the same N, and MPE2's ``simple_tag_v3`` (1 adversary, 1 good,
0 obstacles; one env, stepped in a loop); then where uavspec's step time goes at N = 1024.
Every simulator is stepped with random actions and its finished games reset; in each round the
simulators of one N run back to back, so that other load on a shared machine falls on them
alike; a rate is the median over rounds, a ratio the median of the rounds' ratios. Writes a Markdown report and the raw numbers as JSON beside it.

Usage (the ``bench`` extra holds VMAS and MPE2)::

    python runners/bench_game.py --out reports/bench/game.md [--seconds 1.0] [--rounds 15]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from collections import defaultdict
from collections.abc import Callable
from contextlib import ExitStack
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from runners.bench_env import (  # noqa: E402
    Timers,
    _commit,
    _cpu_model,
    _patched,
    _version,
    machine_busy,
)
from uavspec.envs import game as game_module  # noqa: E402
from uavspec.envs.game import BatchedGame  # noqa: E402
from uavspec.envs.randomise import DomainRandomiser  # noqa: E402
from uavspec.rewards._compose import RewardFunction  # noqa: E402
from uavspec.sensors._pipeline import ObservationPipeline  # noqa: E402
from uavspec.sim import _jit  # noqa: E402
from uavspec.sim import world as world_module  # noqa: E402
from uavspec.spec.loader import load_spec  # noqa: E402

POINT, QUAD, VMAS, MPE = (
    "uavspec, point masses",
    "uavspec, quadrotors (velocity control)",
    "VMAS simple_tag (torch CPU, 1 thread)",
    "MPE2 simple_tag_v3 (1 env in a loop)",
)
SPECS = {
    POINT: ROOT / "specs/pursuit_1v1.yaml",
    QUAD: ROOT / "specs/bench/pursuit_1v1_quadrotor.yaml",
}
PROFILE_N = 1024
TARGETS = {POINT: 1_000_000, QUAD: 400_000}  # agent-steps/s at N = 1024, one thread
TARGET_VMAS_RATIO = 5.0
AGENTS = 2
ACTION_POOL = 16  # pre-drawn random action batches, cycled
MAX_STEPS = 200  # every simulator's episode length (decisions): uavspec's termination.max_steps


def uavspec_runner(spec_path: Path, n: int) -> Callable[[], int]:
    return uavspec_game(spec_path, n)[0]


def uavspec_game(spec_path: Path, n: int) -> tuple[Callable[[], int], BatchedGame]:
    """A step function over a fresh game of ``n`` envs (seed 0), and the game."""
    game = BatchedGame(load_spec(spec_path, several_agents=True), n, seed=0)
    game.reset()
    rng = np.random.default_rng(0)
    size = {a: game.spaces[a].action_size for a in game.agents}
    pool = [
        {a: rng.uniform(-1, 1, (n, size[a])).astype(np.float32) for a in game.agents}
        for _ in range(ACTION_POOL)
    ]
    calls = [0]

    def step() -> int:
        game.step(pool[calls[0] % ACTION_POOL])
        calls[0] += 1
        done = game.done
        if not done.any():
            return 0
        game.reset(done)
        return int(np.count_nonzero(done))

    return step, game


def vmas_runner(n: int) -> Callable[[], int]:
    import torch
    import vmas

    torch.set_num_threads(1)
    env = vmas.make_env(
        scenario="simple_tag", num_envs=n, device="cpu", continuous_actions=True, seed=0,
        max_steps=MAX_STEPS, num_adversaries=1, num_good_agents=1, num_landmarks=0,
    )  # fmt: skip
    env.reset()
    gen = torch.Generator().manual_seed(0)
    pool = [
        [torch.rand((n, 2), generator=gen) * 2 - 1 for _ in env.agents] for _ in range(ACTION_POOL)
    ]
    calls = [0]

    def step() -> int:
        _, _, dones, _ = env.step(pool[calls[0] % ACTION_POOL])
        calls[0] += 1
        if not bool(dones.any()):
            return 0
        ended = int(dones.sum())
        if bool(dones.all()):
            env.reset()
        else:
            for i in torch.nonzero(dones).flatten().tolist():
                env.reset_at(i)
        return ended

    return step


def mpe_runner() -> Callable[[], int]:
    from mpe2 import simple_tag_v3

    env = simple_tag_v3.parallel_env(
        num_good=1, num_adversaries=1, num_obstacles=0, max_cycles=MAX_STEPS,
        continuous_actions=True,
    )  # fmt: skip
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    pool = [
        {a: rng.uniform(0, 1, env.action_space(a).shape).astype(np.float32) for a in env.agents}
        for _ in range(ACTION_POOL)
    ]
    calls = [0]

    def step() -> int:
        env.step(pool[calls[0] % ACTION_POOL])
        calls[0] += 1
        if env.agents:
            return 0
        env.reset()
        return 1

    return step


def timed(step: Callable[[], int], n: int, seconds: float) -> dict[str, float]:
    """Call ``step`` for about ``seconds`` s (at least 3 calls): agent-steps/s and episodes."""
    calls = episodes = 0
    start = time.perf_counter()
    while True:
        episodes += step()
        calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds and calls >= 3:
            return {"rate": calls * n * AGENTS / elapsed, "calls": calls, "seconds": elapsed,
                    "episodes": episodes}  # fmt: skip


def measure(sizes: list[int], seconds: float, rounds: int) -> dict[str, dict[int, Any]]:
    """Every simulator at every N in ``rounds`` rounds; within a round the simulators of one N
    run back to back (MPE2 with each N), so that a ratio compares neighbouring seconds. A
    cell's rate is the median over rounds; ``ratio_vmas`` the median of the per-round ratios."""
    makers: dict[str, Callable[[int], Callable[[], int]]] = {
        POINT: lambda n: uavspec_runner(SPECS[POINT], n),
        QUAD: lambda n: uavspec_runner(SPECS[QUAD], n),
        VMAS: vmas_runner,
    }
    runners = {(case, n): make(n) for n in sizes for case, make in makers.items()}
    mpe = mpe_runner()
    for step in [*runners.values(), mpe]:  # warm-up: compiled kernels, first episodes
        for _ in range(5):
            step()
    runs: dict[str, dict[int, list[dict[str, float]]]] = defaultdict(lambda: defaultdict(list))
    for r in range(rounds):
        for n in sizes:
            for case in (*makers, MPE):
                step, agents_n = (mpe, 1) if case == MPE else (runners[(case, n)], n)
                got = timed(step, agents_n, seconds)
                runs[case][1 if case == MPE else n].append(got)
                print(f"round {r}: {case:40s} N={n:5d} {got['rate']:12,.0f} agent-steps/s",
                      flush=True)  # fmt: skip
    out: dict[str, dict[int, Any]] = {}
    for case, per_n in runs.items():
        out[case] = {}
        for n, got in per_n.items():
            rates = [g["rate"] for g in got]
            cell: dict[str, Any] = {"rate": float(np.median(rates)), "best": max(rates),
                                    "rounds": rates, "episodes": sum(g["episodes"] for g in got)}  # fmt: skip
            if case in (POINT, QUAD):
                vmas = [g["rate"] for g in runs[VMAS][n]]
                cell["ratio_vmas"] = float(
                    np.median([a / b for a, b in zip(rates, vmas, strict=True)])
                )
            out[case][n] = cell
    return out


# --- time breakdown ----------------------------------------------------------------------


PARTS = {  # part -> (module or class, attribute); each time is exclusive of the parts inside it
    "transition": (game_module, "transition"),
    "frames": (game_module, "frames_of"),
    "terminal": (game_module, "terminal"),
    "events": (world_module, "detect_events"),
    "outcomes": (world_module, "first_outcome"),
    "rewards": (RewardFunction, "__call__"),
    "observations": (ObservationPipeline, "observe"),
    "reset: state (initial)": (game_module, "initial"),
    "reset: observations": (ObservationPipeline, "reset"),
    "reset: levels": (BatchedGame, "_apply_levels"),
    "reset: randomiser": (DomainRandomiser, "reset"),
}
INSIDE = {"transition": ["dynamics"], "terminal": ["events", "outcomes"]}


def breakdown(spec_path: Path, n: int, seconds: float) -> dict[str, float]:
    """Seconds per game step (N games, resets included) by part; ``game overhead`` is the rest
    (the Python of :class:`BatchedGame`, its dicts and array copies)."""
    step, game = uavspec_game(spec_path, n)
    timers = Timers()
    with ExitStack() as stack:
        for part, (owner, attr) in PARTS.items():
            stack.enter_context(_patched(owner, attr, timers.wrap(part, getattr(owner, attr))))
        for group in game.world.groups:
            group.dynamics.step_path = timers.wrap("dynamics", group.dynamics.step_path)  # type: ignore[method-assign]
        for _ in range(5):
            step()
        timers.total.clear()
        calls, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds or calls < 3:
            step()
            calls += 1
        elapsed = time.perf_counter() - start
    parts = dict(timers.total)
    for outer, inner in INSIDE.items():
        parts[outer] = parts.get(outer, 0.0) - sum(parts.get(k, 0.0) for k in inner)
    out = {k: v / calls for k, v in parts.items()}
    out["game overhead"] = elapsed / calls - sum(out.values())
    out["step"] = elapsed / calls
    return out


# --- report ------------------------------------------------------------------------------


def machine_facts() -> dict[str, str]:
    import numba
    import psutil

    return {
        "CPU": _cpu_model(),
        "cores": f"{psutil.cpu_count(logical=False)} physical, {os.cpu_count()} logical",
        "OS": platform.platform(),
        "Python": platform.python_version(),
        "numpy": np.__version__,
        "numba": f"{numba.__version__} ({_jit.threads()} kernel thread)",
        "torch": f"{_version('torch')} ({_torch_threads()} thread)",
        "vmas": _version("vmas"),
        "mpe2": _version("mpe2"),
        "pettingzoo": _version("pettingzoo"),
        "uavspec backend": _jit.backend(),
    }


def _torch_threads() -> int:
    import torch

    return int(torch.get_num_threads())


def _fmt(x: float) -> str:
    return f"{x:,.0f}"


def _ratio(x: float) -> str:
    return f"{x:,.2f}x" if x < 10 else f"{x:,.0f}x"


def report(res: dict[str, Any]) -> str:
    sizes, rates = res["sizes"], res["rates"]
    mpe = rates[MPE][1]["rate"]
    lines = [
        "# Agent-step throughput of a 1-vs-1 game: uavspec vs VMAS and MPE2",
        "",
        f"Generated by `runners/bench_game.py` at commit `{res['commit']}` on {res['date']} in "
        f"{res['wall']:.0f} s (`--seconds {res['seconds']}` per round, `--rounds "
        f"{res['rounds']}`). One process, one thread everywhere (numba kernels, torch, "
        "OpenMP), wall-clock time, random actions, and the finished games of each simulator "
        f"reset as they end (episodes of at most {MAX_STEPS} decisions in each). In each round "
        "the simulators of one N run back to back, so that other load on the machine falls "
        "on them alike; a rate is the median over rounds, a ratio the median of the rounds' "
        "ratios (system CPU use while the benchmark idled: "
        f"{res['busy'][0]:.0f} % before, {res['busy'][1]:.0f} % after); compare ratios within "
        "this run, not across runs. Raw numbers, every round: `game.json` beside this file.",
        "",
        "## Machine",
        "",
    ]
    lines += [f"- {k}: {v}" for k, v in res["facts"].items()]
    lines += [
        "",
        "## Agent-steps per second",
        "",
        "An agent-step is one agent's decision in one game: N games x 2 agents per call. "
        "uavspec and VMAS step N games in one array call; MPE2 steps one game at a time, so "
        f"its rate is the same for every N (one env in a loop: {_fmt(mpe)} agent-steps/s; N "
        "envs stepped one after another give that rate, N times slower per call).",
        "",
        "| simulator | " + " | ".join(f"N = {n}" for n in sizes) + " |",
        "|---|" + "---:|" * len(sizes),
    ]
    for case in (POINT, QUAD):
        cells = [
            f"{_fmt(rates[case][n]['rate'])} ({rates[case][n]['ratio_vmas']:,.1f}x)" for n in sizes
        ]
        lines.append(f"| {case} | " + " | ".join(cells) + " |")
    lines.append(f"| {VMAS} | " + " | ".join(_fmt(rates[VMAS][n]["rate"]) for n in sizes) + " |")
    lines.append(f"| {MPE} | " + " | ".join(_fmt(mpe) for _ in sizes) + " |")
    lines += [
        "",
        "Cells: agent-steps/s, the median over rounds; in brackets the median over rounds of "
        "uavspec's rate over VMAS's at the same N in the same round. Over "
        "MPE2's single-env rate: "
        + "; ".join(
            f"{case.split(', ')[1]} {_ratio(rates[case][n]['rate'] / mpe)} at N = {n}"
            for case in (POINT, QUAD)
            for n in sizes
        )
        + ".",
        "",
        "## Targets",
        "",
        "| target | measured | met |",
        "|---|---:|:---:|",
    ]
    for case, target in TARGETS.items():
        got = rates[case][PROFILE_N]["rate"]
        lines.append(f"| {case} at N = {PROFILE_N} >= {_fmt(target)} agent-steps/s | "
                     f"{_fmt(got)} | {'yes' if got >= target else 'no'} |")  # fmt: skip
    for case in (POINT, QUAD):
        ratio = rates[case][PROFILE_N]["ratio_vmas"]
        lines.append(f"| {case} at N = {PROFILE_N} >= {TARGET_VMAS_RATIO:.0f}x VMAS | "
                     f"{ratio:,.1f}x | {'yes' if ratio >= TARGET_VMAS_RATIO else 'no'} |")  # fmt: skip
    lines += _breakdown_section(res)
    lines += FAIRNESS
    lines += _reading(res)
    return "\n".join(lines) + "\n"


def _breakdown_section(res: dict[str, Any]) -> list[str]:
    prof = res["profile"]
    cases = list(prof)
    out = [
        "",
        f"## Where uavspec's step time goes (N = {PROFILE_N}, per call: N games, resets included)",
        "",
        "Wall time inside each part, `time.perf_counter` around the calls, each part without "
        "the parts listed inside it (dynamics inside the transition; events and outcomes inside "
        "the terminal test). The game overhead is the rest: the Python of `BatchedGame.step` "
        "and `reset`, the per-agent dicts, reward masking of dead agents and array copies.",
        "",
        "| part | " + " | ".join(cases) + " |",
        "|---|" + "---:|" * len(cases),
    ]
    names = [k for k in prof[cases[0]] if k != "step"]
    for name in names:
        cells = [f"{prof[c].get(name, 0.0) * 1e3:.3f} ms ({prof[c].get(name, 0.0) / prof[c]['step']:.0%})"
                 for c in cases]  # fmt: skip
        lines_name = {"transition": "transition (actions, wind, the dead frozen)",
                      "terminal": "terminal (the rest: codes, alive, winners)"}.get(name, name)  # fmt: skip
        out.append(f"| {lines_name} | " + " | ".join(cells) + " |")
    out.append(
        "| **step** | " + " | ".join(f"{prof[c]['step'] * 1e3:.3f} ms" for c in cases) + " |"
    )
    return out


FAIRNESS = [
    "",
    "## What each simulator computes per step",
    "",
    "- **uavspec** (`specs/pursuit_1v1.yaml`, `specs/bench/pursuit_1v1_quadrotor.yaml`): 3D "
    "bodies in a 40 m x 40 m x 12 m box, 10 decisions per simulated second. Point masses: 2 "
    "semi-implicit Euler steps of 0.05 s per decision (velocity loop, acceleration limit, "
    "quadratic drag on the air velocity). Quadrotors: 5 physics steps of 0.02 s, each 2 inner "
    "steps of the cascaded PID (velocity, tilt, rate loops), first-order rotor lag and the "
    "rigid body with quaternion attitude: 10 inner steps per decision. Then, per agent: the "
    "one-agent events along the path flown (ground crash, out of bounds, swept per physics "
    "step), the game outcomes (capture within a radius tested at the end of every physics "
    "step, the time limit, elimination of a team), each agent's alive flag (a dead agent is "
    "frozen, earns nothing), the named reward terms of each spec (the point-mass game's: the "
    "team outcome, closing speed on the other agent, ground and out-of-bounds penalties; each "
    "term returned on its own in `infos`), observations of 13 "
    "float32 (relative position, distance and velocity of the other agent, own position and "
    "velocity) through the noise/dropout/stack pipeline, and per-agent dicts of "
    "observation, reward, terminated, truncated and infos (event, outcome, winner). No "
    "agent-agent collision physics: a capture ends the game.",
    "- **VMAS simple_tag** (1 adversary, 1 good agent, 0 landmarks): 2D discs in a [-1, 1]² "
    "box, 10 physics substeps per step, each with pairwise collision forces "
    "(penetration-based, `collision_force=500`) and the walls, drag, force-to-velocity "
    "integration with speed limits; rewards (+10 / -10 on contact), observations of own "
    "velocity and position and the other agent's position (and velocity for the adversary), "
    "done at `max_steps`; torch tensors over N games, one thread, gradients off. It pays for "
    "collision physics uavspec does not do; uavspec pays for 3D bodies, swept event tests, a "
    "game outcome table, per-term rewards and the observation pipeline VMAS does not have.",
    "- **MPE2 simple_tag_v3** (1 adversary, 1 good, 0 obstacles, continuous actions): the "
    "same 2D MPE world as VMAS's original, one game per Python object, numpy per entity, one "
    "physics step per env step with contact forces, PettingZoo `ParallelEnv` dicts. Its rate "
    "is a single env's; running N of them costs N times as much per call.",
]


def _reading(res: dict[str, Any]) -> list[str]:
    """What the numbers say, in words with this run's numbers."""
    rates, prof, small = res["rates"], res["profile"], min(res["sizes"])
    per_call = {c: small * AGENTS / rates[c][small]["rate"] for c in (POINT, QUAD, VMAS)}
    quad, point = prof[QUAD], prof[POINT]
    inner = 10 * AGENTS * PROFILE_N  # inner steps per call: 10 per decision and agent
    return [
        "",
        "## Reading the numbers",
        "",
        f"- At N = {small} a call costs {per_call[POINT] * 1e6:,.0f} us (point masses), "
        f"{per_call[QUAD] * 1e6:,.0f} us (quadrotors) and {per_call[VMAS] * 1e6:,.0f} us "
        "(VMAS): fixed interpreter cost (the Python of the step, small array calls and dicts; "
        "VMAS: torch dispatch per entity and substep), not physics. MPE2, one game per object "
        "and plain numpy, is the cheapest per call there and the slowest per agent-step once "
        "games are batched.",
        f"- Quadrotors at N = {PROFILE_N}: the dynamics take "
        f"{quad['dynamics'] * 1e3:.2f} ms of the {quad['step'] * 1e3:.2f} ms step "
        f"({quad['dynamics'] / quad['step']:.0%}), {quad['dynamics'] / inner * 1e9:.0f} ns per "
        "agent and inner step (10 inner steps of cascaded PID, rotor lag and rigid body per "
        "decision, the envs in SIMD lanes of a numba kernel); the rest of the game costs "
        f"{(quad['step'] - quad['dynamics']) * 1e3:.2f} ms, about what the point masses' "
        f"whole step costs ({point['step'] * 1e3:.2f} ms). "
        + (
            "Faster quadrotor games need a faster kernel, not less game overhead."
            if quad["dynamics"] > quad["step"] / 2
            else "Faster quadrotor games now need less game overhead more than a faster kernel."
        ),
        "- VMAS has no quadrotor: its discs are point masses, so the 5x target compares "
        "like physics in the point-mass row; the quadrotor row's ratio prices 10 inner steps of "
        "cascaded control and rigid body per decision against VMAS's discs, and is shown for "
        "scale (its own target is the agent-step rate).",
        f"- Point masses at N = {PROFILE_N}: no part dominates; the physics kernel is "
        f"{point['dynamics'] * 1e3:.2f} ms, and the time is spread over a dozen parts of "
        "0.1-0.5 ms, each a handful of numpy calls over (N, 3) arrays per agent, and the "
        "resets (games end every step at this N: new spawns, the rows of the state replaced, "
        "the reset rows' observations read).",
    ]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--out", type=Path, default=ROOT / "reports/bench/game.md", help="Markdown report to write."
    )
    parser.add_argument(
        "--seconds", type=float, default=1.0, help="Wall time per cell and round [s]."
    )
    parser.add_argument("--rounds", type=int, default=15, help="Rounds per cell.")
    parser.add_argument(
        "--sizes", type=int, nargs="+", default=[1, 64, 1024], help="Numbers of games N."
    )
    args = parser.parse_args(argv)
    if PROFILE_N not in args.sizes:
        args.sizes = sorted({*args.sizes, PROFILE_N})
    t0 = time.perf_counter()
    res: dict[str, Any] = {"sizes": args.sizes, "seconds": args.seconds, "rounds": args.rounds}
    res["date"] = time.strftime("%Y-%m-%d %H:%M %Z")
    res["commit"] = _commit()
    res["busy"] = [machine_busy()]
    res["rates"] = measure(args.sizes, args.seconds, args.rounds)
    res["profile"] = {case: breakdown(SPECS[case], PROFILE_N, 2 * args.seconds)
                      for case in (POINT, QUAD)}  # fmt: skip
    res["facts"] = machine_facts()
    res["busy"].append(machine_busy())
    res["wall"] = time.perf_counter() - t0
    text = report(res)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    raw = {k: v for k, v in res.items()}
    raw["rates"] = {c: {str(n): v for n, v in per.items()} for c, per in res["rates"].items()}
    args.out.with_suffix(".json").write_text(json.dumps(raw, indent=2) + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
