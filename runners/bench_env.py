"""Env-step throughput of the batched simulator, side by side with a peer UAV simulator.

Measures, in one run, ``uavspec.make_vec_env(spec, N, seed=0)`` stepped with random actions
(resets included, by the vector env's autoreset) for the quadrotor with rays, the quadrotor
without rays and the point mass at each N, and PyFlyt's ``QuadX-Waypoints`` (one env, pip
``pyflyt``) before and after them; then a time breakdown of one step at N = 1024, the numpy
reference backend for comparison and the JIT compile time. Writes a Markdown report.

Usage::

    python runners/bench_env.py --out reports/bench/env.md [--seconds 2] [--sizes 1 64 1024 8192]
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import uavspec  # noqa: E402
from uavspec.rewards._compose import RewardFunction  # noqa: E402
from uavspec.sensors import rays as rays_sensor  # noqa: E402
from uavspec.sim import _jit, world  # noqa: E402

CASES = {
    "quadrotor + rays": ROOT / "specs/bench/quadrotor_rays.yaml",
    "quadrotor, no rays (quickstart)": ROOT / "specs/quickstart.yaml",
    "point mass": ROOT / "specs/bench/point_mass.yaml",
}
RAYS, QUICK, POINT = CASES
PEER = "PyFlyt QuadX-Waypoints-v4 (1 env)"
REFERENCE = "quadrotor + rays, numpy reference"
PROFILE_N = 1024
TARGET_RAYS = 600_000  # env-steps/s, quadrotor + rays at N = 1024 (the goal: 1,000,000)
TARGET_RAYS_GOAL = 1_000_000
TARGET_RATIO = 500  # x the peer's single-env rate
TARGET_POINT = 3_000_000  # env-steps/s, point mass at N = 1024
TARGET_SINGLE = 20_000  # env-steps/s at N = 1 (how most people first try an env)
MEMORY_SIZES = (1024, 8192)  # N of the peak-memory probes
ACTION_POOL = 16  # pre-drawn random action batches, cycled
RAY_READ = "rays: whole reading (directions, cast, encoding)"
RAY_CAST = "rays: of which the cast (numpy path only)"
OVERHEAD = "env overhead (python, arrays, autoreset, infos)"


@dataclass
class Rate:
    steps: int  # env steps (N per call)
    calls: int
    seconds: float
    episodes: int

    @property
    def per_second(self) -> float:
        return self.steps / self.seconds


def _actions(n: int, size: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.0, 1.0, (ACTION_POOL, n, size)).astype(np.float32)


def run_uavspec(spec: Path, n: int, seconds: float, warmup: int = 5) -> Rate:
    """Step ``n`` envs with random actions for about ``seconds`` s, after a warm-up of at least
    ``warmup`` calls and ``seconds / 2`` s (the first episodes all start together)."""
    env = uavspec.make_vec_env(spec, n, seed=0)
    env.reset(seed=0)
    actions = _actions(n, env.sim.action_size)
    start = time.perf_counter()
    i = 0
    while i < warmup or time.perf_counter() - start < seconds / 2:
        env.step(actions[i % ACTION_POOL])
        i += 1
    calls = episodes = 0
    start = time.perf_counter()
    while True:
        _, _, terminated, truncated, _ = env.step(actions[calls % ACTION_POOL])
        episodes += int(np.count_nonzero(terminated | truncated))
        calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds and calls >= 3:
            return Rate(calls * n, calls, elapsed, episodes)


def run_peer(seconds: float) -> tuple[Rate, dict[str, Any]]:
    """PyFlyt QuadX-Waypoints, one env, random actions, reset at the end of each episode."""
    import gymnasium
    import PyFlyt.gym_envs  # noqa: F401  (registers the envs)

    env = gymnasium.make("PyFlyt/QuadX-Waypoints-v4")
    env.action_space.seed(0)
    env.reset(seed=0)
    for _ in range(5):
        env.step(env.action_space.sample())
    env.reset(seed=1)
    calls = episodes = 0
    start = time.perf_counter()
    while True:
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        calls += 1
        if terminated or truncated:
            episodes += 1
            env.reset()
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            break
    base = env.unwrapped
    facts = {
        "agent_hz": getattr(base, "agent_hz", 30),
        "physics steps per env step": getattr(base, "env_step_ratio", "?"),
        "observation": str(env.observation_space),
    }
    env.close()
    return Rate(calls, calls, elapsed, episodes), facts


# --- time breakdown ----------------------------------------------------------------------


class Timers:
    """Accumulated wall time per category (perf_counter around wrapped calls)."""

    def __init__(self) -> None:
        self.total: dict[str, float] = defaultdict(float)

    def wrap(self, name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        def timed(*args: Any, **kwargs: Any) -> Any:
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.total[name] += time.perf_counter() - t

        return timed


@contextmanager
def _patched(obj: Any, name: str, value: Any) -> Iterator[None]:
    old = getattr(obj, name)
    setattr(obj, name, value)
    try:
        yield
    finally:
        setattr(obj, name, old)


def breakdown(spec: Path, n: int, seconds: float) -> tuple[dict[str, float], Rate, Any]:
    """Seconds per env step (N envs) by part: dynamics, wind, rays, other sensors, events,
    rewards, reset sampling (layout, the rest) and env overhead (the remainder)."""
    env = uavspec.make_vec_env(spec, n, seed=0)
    env.reset(seed=0)
    sim, timers = env.sim, Timers()
    sim.dynamics.step_path = timers.wrap(  # type: ignore[method-assign]
        "dynamics", sim.dynamics.step_path
    )
    for sensor in sim.pipeline.sensors:
        part = "rays" if getattr(sensor.config, "kind", "") == "rays" else "other sensors"
        sensor.read = timers.wrap(part, sensor.read)  # type: ignore[method-assign]
    sim._reset_rows = timers.wrap("reset: spawns, state", sim._reset_rows)  # type: ignore[method-assign]
    actions = _actions(n, sim.action_size)
    with (
        _patched(rays_sensor, "cast_rays", timers.wrap(RAY_CAST, rays_sensor.cast_rays)),
        _patched(world, "detect_events", timers.wrap("events", world.detect_events)),
        _patched(RewardFunction, "__call__", timers.wrap("rewards", RewardFunction.__call__)),
        _patched(world, "sample_obstacles", timers.wrap("reset: layout", world.sample_obstacles)),
        _patched(world, "wind_step", timers.wrap("wind", world.wind_step)),
    ):
        for i in range(3):
            env.step(actions[i])
        timers.total.clear()
        calls, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds or calls < 3:
            env.step(actions[calls % ACTION_POOL])
            calls += 1
        elapsed = time.perf_counter() - start
    parts = dict(timers.total)
    parts["reset: spawns, state"] = parts.get("reset: spawns, state", 0.0) - parts.get(
        "reset: layout", 0.0
    )
    # the numba ray sensor reads in one kernel (no cast_rays call); the numpy path calls it
    cast = parts.pop(RAY_CAST, None)
    if "rays" in parts:
        parts[RAY_READ] = parts.pop("rays")
    parts[OVERHEAD] = elapsed - sum(parts.values())
    if cast is not None:  # a part of RAY_READ, not added to the sum
        parts[RAY_CAST] = cast
    per_step = {k: v / calls for k, v in parts.items()}
    return per_step, Rate(calls * n, calls, elapsed, 0), sim


def numpy_reference(spec: Path, n: int, seconds: float) -> tuple[dict[str, float], Rate, Any]:
    """:func:`breakdown` with the numpy reference backend."""
    with _jit.use_backend("numpy"):
        return breakdown(spec, n, seconds)


_COMPILE_SNIPPET = """
import json, sys, time
t0 = time.perf_counter()
import numpy as np, uavspec
t1 = time.perf_counter()
env = uavspec.make_vec_env(sys.argv[1], 8, seed=0)
env.reset(seed=0)
env.step(np.zeros((8, env.sim.action_size), dtype=np.float32))
t2 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "first_step": t2 - t1}))
"""


def compile_time(spec: Path, cold: bool) -> dict[str, float]:
    """Import time and first reset + step time in a fresh process; ``cold`` uses an empty
    numba cache (a full compile), otherwise the on-disk cache of this checkout."""
    env = dict(os.environ)
    with tempfile.TemporaryDirectory() as cache:
        if cold:
            env["NUMBA_CACHE_DIR"] = cache  # replaces the in-tree cache
        out = subprocess.run(
            [sys.executable, "-c", _COMPILE_SNIPPET, str(spec)],
            env=env,
            capture_output=True,
            text=True,
            check=True,
            cwd=ROOT,
        )
    result: dict[str, float] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


_MEMORY_SNIPPET = """
import json, sys
def peak():  # VmHWM, the process's own high-water mark (ru_maxrss keeps the parent's over exec)
    with open("/proc/self/status") as status:
        return next(int(l.split()[1]) for l in status if l.startswith("VmHWM:"))
import numpy as np, uavspec
def run(n, steps):
    env = uavspec.make_vec_env(sys.argv[1], n, seed=0)
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1, 1, (n, env.sim.action_size))
    for _ in range(steps):
        env.step(actions.astype(np.float32))
    env.close()
run(1, 20)  # every module imported, every kernel loaded
one = peak()
run(int(sys.argv[2]), int(sys.argv[3]))
print(json.dumps({"imported": one, "peak": peak()}))
"""


def peak_memory(spec: Path, n: int, steps: int = 400) -> dict[str, float]:
    """Peak resident memory [MiB] of a fresh process after it stepped one env of ``spec``
    (every module and kernel loaded: ``imported``), and after it built ``n`` envs and stepped
    them ``steps`` times (resets included: ``peak``); Linux only
    (``/proc/self/status``), nan elsewhere."""
    if not Path("/proc/self/status").is_file():
        return {"imported": float("nan"), "peak": float("nan")}
    out = subprocess.run(
        [sys.executable, "-c", _MEMORY_SNIPPET, str(spec), str(n), str(steps)],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
    )
    kib = json.loads(out.stdout.strip().splitlines()[-1])  # VmHWM is in KiB
    return {k: v / 1024 for k, v in kib.items()}


# --- machine facts -----------------------------------------------------------------------


def _commit() -> str:
    """The checkout's commit (short), with ``+dirty`` when tracked files differ from it."""
    run = {"capture_output": True, "text": True, "cwd": ROOT}
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], **run)  # type: ignore[call-overload]
    if head.returncode != 0:
        return "unknown"
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], **run)  # type: ignore[call-overload]
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def _version(name: str) -> str:
    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_busy() -> float:
    """System-wide CPU use [%] over 0.5 s while this process idles (other load)."""
    import psutil

    return float(psutil.cpu_percent(interval=0.5))


def machine_facts() -> dict[str, str]:
    import numba
    import psutil

    return {
        "CPU": _cpu_model(),
        "cores": f"{psutil.cpu_count(logical=False)} physical, {os.cpu_count()} logical",
        "memory": f"{psutil.virtual_memory().total / 2**30:.1f} GiB",
        "OS": platform.platform(),
        "Python": platform.python_version(),
        "numpy": np.__version__,
        "numba": f"{numba.__version__} (threading layer {numba.threading_layer()}, "
        f"{_jit.threads()} kernel thread by default, parallel from N >= {_jit.PARALLEL_MIN_ENVS})",
        "llvmlite": _version("llvmlite"),
        "gymnasium": _version("gymnasium"),
        "uavspec backend": _jit.backend(),
        "PyFlyt": _version("PyFlyt"),
        "pybullet": _version("pybullet"),
    }


# --- report ------------------------------------------------------------------------------


def _fmt(x: float) -> str:
    return f"{x:,.0f}"


def _inner_steps(sim: Any) -> int:
    physics = sim.spec.scenario.physics
    inner_dt = getattr(sim.dynamics.config, "inner_dt", None)
    per_call = 1 if inner_dt is None else max(1, int(np.ceil(physics.dt / inner_dt - 1e-9)))
    return int(physics.action_repeat * per_call)


def _rays_per_env(sim: Any) -> int:
    return sum(len(s.local) for s in sim.pipeline.sensors if s.config.kind == "rays")


def report(results: dict[str, Any]) -> str:
    sizes: list[int] = results["sizes"]
    peer = results["peer"]
    peer_rate = float(np.mean([r.per_second for r in peer]))
    lines = ["# Env-step throughput: uavspec batched simulator vs PyFlyt", ""]
    lines += [
        f"Generated by `runners/bench_env.py` at commit `{results.get('commit', 'unknown')}` "
        f"on {results['date']} in {results['wall']:.0f} s "
        f"(`--seconds {results['seconds']}` per measurement). Random actions in [-1, 1], "
        "resets included (the vector env's autoreset), one process, wall-clock time. "
        f"Other load on the machine (system CPU use while the benchmark idled): "
        f"{results['busy'][0]:.0f} % before, {results['busy'][1]:.0f} % after; the machine is "
        "shared, so compare ratios within this run, not across runs.",
        "",
        "## Machine",
        "",
    ]
    lines += [f"- {k}: {v}" for k, v in results["facts"].items()]
    lines += ["", "## Env-steps per second", ""]
    lines += [
        f"PyFlyt QuadX-Waypoints-v4, one env (agent_hz {results['peer_facts']['agent_hz']} Hz, "
        f"{results['peer_facts']['physics steps per env step']} physics steps per env step): "
        + ", ".join(f"{r.per_second:,.0f}" for r in peer)
        + f" env-steps/s (before, after the uavspec runs); mean {peer_rate:,.0f} is the "
        "reference of the ratios. uavspec decides at 10 Hz (0.1 s simulated per env step).",
        "",
        "| case | observations | " + " | ".join(f"N = {n}" for n in sizes) + " |",
        "|---|---:|" + "---:|" * len(sizes),
    ]
    for case in CASES:
        row = results["rates"][case]
        cells = [
            f"{_fmt(row[n].per_second)} ({row[n].per_second / peer_rate:,.0f}x)" for n in sizes
        ]
        lines.append(f"| {case} | {results['obs_size'][case]} | " + " | ".join(cells) + " |")
    ref = results["numpy_ref"]
    lines.append(
        f"| {RAYS}, numpy reference backend | {results['obs_size'][RAYS]} | "
        + " | ".join(
            f"{_fmt(ref.per_second)} ({ref.per_second / peer_rate:,.0f}x)"
            if n == PROFILE_N
            else "-"
            for n in sizes
        )
        + " |"
    )
    two = results["threads2"]
    lines.append(
        f"| {RAYS}, kernels on 2 threads | {results['obs_size'][RAYS]} | "
        + " | ".join(
            f"{_fmt(two.per_second)} ({two.per_second / peer_rate:,.0f}x)"
            if n == PROFILE_N
            else "-"
            for n in sizes
        )
        + " |"
    )
    lines += [
        "",
        "Cells: env-steps/s (ratio to PyFlyt's single-env rate in this run). The kernels run on "
        "one thread by default; the 2-thread row sets `UAVSPEC_SIM_THREADS=2` "
        "(`uavspec.sim._jit.set_threads`).",
        "",
    ]
    lines += ["## Targets", ""]
    rays_rate = results["rates"][RAYS][PROFILE_N].per_second
    point_rate = results["rates"][POINT][PROFILE_N].per_second
    point_best = max(r.per_second for r in results["rates"][POINT].values())
    checks = [
        (f"quadrotor + rays at N = {PROFILE_N} >= {_fmt(TARGET_RAYS)} env-steps/s", rays_rate,
         rays_rate >= TARGET_RAYS),
        (f"quadrotor + rays at N = {PROFILE_N} >= {_fmt(TARGET_RAYS_GOAL)} env-steps/s (goal)",
         rays_rate, rays_rate >= TARGET_RAYS_GOAL),
        (f"quadrotor + rays at N = {PROFILE_N} >= {TARGET_RATIO}x PyFlyt",
         rays_rate / peer_rate, rays_rate / peer_rate >= TARGET_RATIO),
        (f"point mass at N = {PROFILE_N} >= {_fmt(TARGET_POINT)} env-steps/s", point_rate,
         point_rate >= TARGET_POINT),
    ]  # fmt: skip
    if 1 in sizes:
        for case in CASES:
            single = results["rates"][case][1].per_second
            checks.append((f"{case} at N = 1 >= {_fmt(TARGET_SINGLE)} env-steps/s", single,
                           single >= TARGET_SINGLE))  # fmt: skip
    lines += ["| target | measured | met |", "|---|---:|:---:|"]
    for text, value, ok in checks:
        lines.append(f"| {text} | {value:,.0f} | {'yes' if ok else 'no'} |")
    lines.append(f"\nPoint mass, best N: {_fmt(point_best)} env-steps/s.")
    lines += _breakdown_section(results)
    lines += _memory_section(results)
    lines += _compile_section(results)
    lines += _analysis(results, peer_rate)
    return "\n".join(lines) + "\n"


def _breakdown_section(results: dict[str, Any]) -> list[str]:
    out = ["", f"## Where the time goes (N = {PROFILE_N}, per env step)", ""]
    out += [
        "Wall time inside each part, measured with `time.perf_counter` around the calls "
        "(the env overhead is the rest of the step: the Python of `BatchedSim.step` and the "
        "vector env, array copies, autoreset bookkeeping and the `infos` dicts).",
        "",
    ]
    cases = list(results["profile"])
    out += ["| part | " + " | ".join(cases) + " |", "|---|" + "---:|" * len(cases)]
    names: list[str] = []
    for case in cases:
        names += [k for k in results["profile"][case][0] if k not in names]
    for name in names:
        cells = []
        for case in cases:
            parts, rate, _ = results["profile"][case]
            per_step = 1.0 / (rate.calls / rate.seconds)
            if name not in parts:  # e.g. the separate ray cast, timed on the numpy path only
                cells.append("-")
                continue
            v = parts[name]
            cells.append(f"{v * 1e3:.2f} ms ({100 * v / per_step:.0f} %)")
        out.append(f"| {name} | " + " | ".join(cells) + " |")
    totals = []
    for case in cases:
        _, rate, _ = results["profile"][case]
        totals.append(f"{rate.seconds / rate.calls * 1e3:.2f} ms")
    out.append("| **step** | " + " | ".join(totals) + " |")
    return out


def _memory_section(results: dict[str, Any]) -> list[str]:
    memory = results["memory"]
    out = ["", "## Peak memory", ""]
    out += [
        "Peak resident set size (`VmHWM`) of a fresh process: after it stepped one env (every "
        "module imported and every kernel loaded), then after it built N envs and stepped "
        "them 400 times with random actions (resets included); in brackets the difference, "
        "what the N envs and their buffers add.",
        "",
        "| case | " + " | ".join(f"N = {n}" for n in MEMORY_SIZES) + " |",
        "|---|" + "---:|" * len(MEMORY_SIZES),
    ]
    for case in CASES:
        cells = []
        for n in MEMORY_SIZES:
            m = memory[case][n]
            cells.append(f"{m['peak']:,.0f} MiB (+{m['peak'] - m['imported']:,.0f})")
        out.append(f"| {case} | " + " | ".join(cells) + " |")
    return out


def _compile_section(results: dict[str, Any]) -> list[str]:
    cold, warm = results["compile"]
    return [
        "",
        "## JIT compile time",
        "",
        f"Fresh process, quadrotor + rays spec, N = 8: import {cold['import']:.1f} s; first "
        f"reset + step {cold['first_step']:.1f} s with an empty numba cache (everything "
        f"compiled), {warm['first_step']:.1f} s with the on-disk cache (`cache=True`, written "
        "next to the modules on the first run).",
    ]


def _analysis(results: dict[str, Any], peer_rate: float) -> list[str]:
    parts, rate, sim = results["profile"][RAYS]
    step = rate.seconds / rate.calls
    n = PROFILE_N
    inner = _inner_steps(sim)
    rays = _rays_per_env(sim)
    dyn, ray = parts.get("dynamics", 0.0), parts.get(RAY_READ, 0.0)
    layout = parts.get("reset: layout", 0.0)
    rest = step - dyn - ray
    ref_parts, ref_rate, _ = results["profile"][REFERENCE]
    ref_dyn, ref_ray = ref_parts.get("dynamics", 0.0), ref_parts.get(RAY_READ, 0.0)
    ref_layout = ref_parts.get("reset: layout", 0.0)
    obstacles = int(sim.obstacles.cylinder_mask.sum(axis=1).mean())
    q_parts = results["profile"][QUICK][0]
    overhead = parts.get(OVERHEAD, 0.0)
    small = results["rates"][RAYS][min(results["sizes"])]
    per_call_small = small.seconds / small.calls
    out = ["", "## What it means and what would close the distance", ""]
    out += [
        f"- One quadrotor + rays step at N = {n} takes {step * 1e3:.2f} ms: the dynamics "
        f"{100 * dyn / step:.0f} % ({dyn / (n * inner) * 1e9:.0f} ns per env and inner step, "
        f"{inner} inner steps of cascaded PID, rotor lag and rigid body per env step), the "
        f"{rays} rays {100 * ray / step:.0f} % ({ray / (n * rays) * 1e9:.0f} ns per ray for "
        f"the whole reading, one kernel call: directions, the cast against ~{obstacles} trees, "
        f"ground and target, and the one-hot encoding), the tree layouts drawn at resets "
        f"{100 * layout / step:.0f} %, everything else {100 * (rest - layout) / step:.0f} % "
        f"({(rest - layout) * 1e3:.2f} ms, of which env overhead {overhead * 1e3:.2f} ms).",
        f"- The numpy reference backend runs the same step in "
        f"{ref_rate.seconds / ref_rate.calls * 1e3:.2f} ms ({_fmt(ref_rate.per_second)} "
        f"env-steps/s): its dynamics take {ref_dyn * 1e3:.2f} ms (the kernel "
        f"{ref_dyn / max(dyn, 1e-12):.1f}x less), its ray readings {ref_ray * 1e3:.2f} ms (the "
        f"kernel {ref_ray / max(ray, 1e-12):.1f}x less), its tree layouts "
        f"{ref_layout * 1e3:.2f} ms (the compiled sampler {ref_layout / max(layout, 1e-12):.1f}x "
        "less, the same trees from the same draws). The reference pays a numpy call per "
        "operation and inner step (hundreds of passes over (N, 3) arrays) where the kernels "
        "keep each env in registers; the rest of the step is the same code in both.",
        f"- Without rays (quickstart) the dynamics take {q_parts.get('dynamics', 0.0) * 1e3:.2f} "
        "ms of the step; velocity control runs the whole cascade (velocity, tilt, rate loops).",
        f"- At N = {min(results['sizes'])} a call costs {per_call_small * 1e6:.0f} us, almost all "
        "fixed Python cost (dozens of small numpy calls in the step, the sensors, the reward "
        "terms and the vector env): throughput there is set by the interpreter, not the physics.",
        f"- PyFlyt steps {peer_rate:,.0f} times a second: one pybullet world, 30 Hz decisions "
        "with several physics steps each, full contact physics, Python per step. The batched "
        f"simulator's lead ({results['rates'][RAYS][n].per_second / peer_rate:,.0f}x at N = {n}) "
        "comes "
        "from batching and compiled kernels, and from a simpler world (analytic shapes, no "
        "contact dynamics).",
        "",
        "What would close the distance to the practical limit (millions of env-steps/s here):",
        "",
        "1. Dynamics: the kernel steps blocks of envs in SIMD lanes (structure of arrays, "
        "4-8 float64 per register); per env and inner step it still does seven square roots "
        "and a few divisions (exact IEEE operations, which the vector units do at a fraction "
        "of the rate of the rest), an atan2 from the C library in a scalar loop (the same "
        "bits as before) and some 300 other operations. float32 would double the lanes but "
        "change the numbers. All `action_repeat` physics steps of a decision already "
        "run in one kernel call (`Dynamics.step_path`, the wind of each physics step "
        "passed along), and the quaternion update takes its half-angle series in θ² (no "
        "square root). Trading the atan2 of the tilt error or the rotor square roots for "
        "cheaper forms would change the documented model (and its numpy reference) beyond "
        "rounding.",
        "2. Rays: every live tree (after a distance cull) is tested against every ray's "
        "horizontal line, but the rays of one azimuth (the elevation layers, heading frame) "
        "share one test and trunks behind a ray are skipped. A per-env uniform grid or a sort "
        "of trees by bearing would test only the few trees near each ray; the cost would then "
        "scale with hits, not with trees x azimuths.",
        "3. Python overhead: the rest of the step is many small numpy calls over (N, k) arrays "
        "(sensors, events, the reward terms, autoreset and `infos`). Fusing sensors, events "
        "and rewards of a compiled spec into one kernel, and building `infos` lazily, would "
        "remove most of it; it also dominates at small N.",
        "4. Resets: the compiled layout sampler still draws every candidate the numpy "
        "reference draws (64 per tree slot and env, 4 numbers each: ~5,000 doubles per reset "
        "env, so layouts stay bit-identical to the reference's); what is left of the layout "
        "time is mostly that generator call. Drawing candidates lazily, or fewer of them, "
        "would change the layouts a seed gives.",
        f"5. Cores: with 2 threads the same step ran at {_fmt(results['threads2'].per_second)} "
        "env-steps/s in this run. The kernels can split envs over threads (`prange`), but "
        "only the kernels, and on a shared 2-core machine an OpenMP team that waits on a busy "
        "core costs milliseconds per call, so one thread is the default; on an idle or larger "
        "machine the kernel share of the step divides by the cores.",
    ]
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--out", type=Path, default=ROOT / "reports/bench/env.md", help="Markdown report to write."
    )
    parser.add_argument("--seconds", type=float, default=2.0, help="Wall time per measurement [s].")
    parser.add_argument(
        "--sizes",
        type=int,
        nargs="+",
        default=[1, 64, 1024, 8192],
        help="Numbers of envs N to measure.",
    )
    parser.add_argument(
        "--skip-compile",
        action="store_true",
        help="Do not measure the cold JIT compile time (saves ~20 s).",
    )
    args = parser.parse_args(argv)  # fmt: skip
    if PROFILE_N not in args.sizes:
        args.sizes = sorted({*args.sizes, PROFILE_N})
    t0 = time.perf_counter()
    results: dict[str, Any] = {"sizes": args.sizes, "seconds": args.seconds}
    results["date"] = time.strftime("%Y-%m-%d %H:%M %Z")
    results["commit"] = _commit()
    results["busy"] = [machine_busy()]
    print("compile time ...", flush=True)
    skipped = {"import": float("nan"), "first_step": float("nan")}
    cold = skipped if args.skip_compile else compile_time(CASES[RAYS], cold=True)
    results["compile"] = (cold, compile_time(CASES[RAYS], cold=False))
    print("peer ...", flush=True)
    peer_before, results["peer_facts"] = run_peer(args.seconds)
    results["rates"], results["obs_size"] = {}, {}
    for case, spec in CASES.items():
        results["rates"][case] = {}
        for n in args.sizes:
            rate = run_uavspec(spec, n, args.seconds)
            results["rates"][case][n] = rate
            print(f"{case:34s} N={n:5d} {rate.per_second:12,.0f} env-steps/s", flush=True)
        results["obs_size"][case] = uavspec.make_vec_env(spec, 1, seed=0).sim.observation_size
    _jit.set_threads(2)
    results["threads2"] = run_uavspec(CASES[RAYS], PROFILE_N, args.seconds)
    _jit.set_threads(1)
    print(f"{RAYS}, 2 threads, N={PROFILE_N}: {results['threads2'].per_second:,.0f}", flush=True)
    results["profile"] = {
        case: breakdown(CASES[case], PROFILE_N, args.seconds) for case in (RAYS, QUICK, POINT)
    }
    results["profile"][REFERENCE] = numpy_reference(CASES[RAYS], PROFILE_N, args.seconds)
    print("peak memory ...", flush=True)
    results["memory"] = {c: {n: peak_memory(s, n) for n in MEMORY_SIZES} for c, s in CASES.items()}
    results["numpy_ref"] = results["profile"][REFERENCE][1]
    print("peer again ...", flush=True)
    peer_after, _ = run_peer(args.seconds)
    results["peer"] = [peer_before, peer_after]
    results["facts"] = machine_facts()
    results["busy"].append(machine_busy())
    results["wall"] = time.perf_counter() - t0
    text = report(results)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
