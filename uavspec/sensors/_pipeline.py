"""From sensors to one observation vector: noise, dropout and frame stacking, batched.

Layout: sensors in order; within a sensor its stacked readings newest first; within a reading
its components. Full names are ``sensor.component`` and, for a stacked sensor, ``@t-k`` for the
reading ``k`` steps old (``@t-0`` the newest).

Each reading is corrupted once, when it is taken: ``x + N(0, noise_std^2)`` per element, then
each element is replaced by the sensor's null value with probability ``dropout``. The history
stores corrupted readings. Every random draw comes from the pipeline's own generator and is
taken for all N envs, so a run is reproducible from the seed alone. ``noise_std`` and
``dropout`` are per env (``(S, N)`` arrays, one row per sensor): a number in the config fills its
row, a distribution leaves it to :meth:`ObservationPipeline.set_levels` (the simulator draws
them at each reset). Whether a sensor draws noise at all is fixed by its config (a distribution
or a number > 0), so the generator advances the same way whatever levels are drawn. A noisy
reading is clipped to the sensor's :meth:`~Sensor.bounds` widened by ``NOISE_SIGMAS`` times the
largest noise std its config allows (a Gaussian draw beyond 5 std has probability 6e-7), so the
observation space declares bounds that every observation keeps; they are infinite only for a
noise std drawn from an unclipped normal. A reset of some envs reads
only those envs (sensors read every env on its own), with the same draws as a full read.
"""

from __future__ import annotations

import numpy as np

from uavspec.sensors.base import Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS
from uavspec.sim._ufunc import clip
from uavspec.sim.types import Frame, SceneInfo, _built, take_body, take_rows
from uavspec.spec.distributions import is_random, largest

NOISE_SIGMAS = 5.0
"""How many noise standard deviations a noisy reading may leave its sensor's bounds by."""


def reading_bounds(sensor: Sensor) -> tuple[np.ndarray, np.ndarray]:
    """(width,) float32 bounds of one corrupted reading: the sensor's, widened by its noise."""
    low, high = sensor.bounds()
    widen = np.float32(NOISE_SIGMAS * largest(sensor.config.noise_std))
    return (low - widen).astype(np.float32), (high + widen).astype(np.float32)


def build_sensors(configs: list[SensorConfig], scene: SceneInfo) -> list[Sensor]:
    """One sensor per config (by ``kind``); names (``name`` or ``kind``) must be unique."""
    sensors = [SENSORS.get(str(getattr(c, "kind", "")))(c, scene) for c in configs]
    names = [s.name for s in sensors]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(
            f"sensor names must be unique, but got duplicates {dup}; give each a distinct `name`"
        )
    return sensors


def observation_size(sensors: list[Sensor]) -> int:
    """Elements of the observation ``sensors`` assemble: each reading's width times its stack."""
    return sum(s.width * s.config.stack for s in sensors)


def observation_layout(sensors: list[Sensor]) -> list[tuple[str, slice]]:
    """``(full name, slice)`` of every component of the observation ``sensors`` assemble, in
    order (see the module docstring for the names); known from the configs alone."""
    out: list[tuple[str, slice]] = []
    start = 0
    for s in sensors:
        for k in range(s.config.stack):
            suffix = f"@t-{k}" if s.config.stack > 1 else ""
            for comp, width in s.components():
                out.append((f"{s.name}.{comp}{suffix}", slice(start, start + width)))
                start += width
    return out


def observation_bounds(sensors: list[Sensor]) -> tuple[np.ndarray, np.ndarray]:
    """(size,) float32 lowest and highest value of each element of the observation
    ``sensors`` assemble (each stacked reading's :func:`reading_bounds`)."""
    bounds = [reading_bounds(s) for s in sensors]
    if not bounds:
        return np.zeros(0, np.float32), np.zeros(0, np.float32)
    lows = [np.tile(low, s.config.stack) for s, (low, _) in zip(sensors, bounds, strict=True)]
    highs = [np.tile(high, s.config.stack) for s, (_, high) in zip(sensors, bounds, strict=True)]
    return np.concatenate(lows), np.concatenate(highs)


class ObservationPipeline:
    """Reads ``sensors`` for ``num_envs`` envs and assembles the (N, size) float32 observation."""

    def __init__(self, sensors: list[Sensor], num_envs: int, rng: np.random.Generator) -> None:
        self.sensors = sensors
        self.num_envs = num_envs
        self.rng = rng
        # every sensor's history (N, stack, width) is a view of its columns of one (N, size)
        # buffer laid out as the observation, so assembling it is one copy
        size = observation_size(sensors)
        self._buffer = np.zeros((num_envs, size), dtype=np.float32)
        self._history = []
        start = 0
        for s in sensors:
            stop = start + s.config.stack * s.width
            block = self._buffer[:, start:stop].reshape(num_envs, s.config.stack, s.width)
            self._history.append(block)
            start = stop
        self.layout = observation_layout(sensors)
        self.size = observation_size(sensors)
        configs = [s.config for s in sensors]
        shape = (len(sensors), num_envs)
        self.noise_std = np.array([[_fixed(c.noise_std)] * num_envs for c in configs]).reshape(
            shape
        )
        self.dropout = np.array([[_fixed(c.dropout)] * num_envs for c in configs]).reshape(shape)
        noisy = [is_random(c.noise_std) or _fixed(c.noise_std) > 0 for c in configs]
        lossy = [is_random(c.dropout) or _fixed(c.dropout) > 0 for c in configs]
        self._plan = [  # what every reading looks up: sensor, width, draws noise, drops out
            (s, s.width, n, d) for s, n, d in zip(sensors, noisy, lossy, strict=True)
        ]
        self._bounds = {s.name: reading_bounds(s) for s in sensors}
        self._observe_plan = [  # what every observe reads: the newest reading's columns
            (s, (num_envs, s.width), not (n or d), h[:, 0], h if s.config.stack > 1 else None)
            for s, h, n, d in zip(sensors, self._history, noisy, lossy, strict=True)
        ]
        self.low, self.high = observation_bounds(sensors)

    def set_levels(self, mask: np.ndarray, noise_std: np.ndarray, dropout: np.ndarray) -> None:
        """Set the noise std and dropout probability (S, M) of the M envs where ``mask`` (N,)
        is true, one row per sensor in order (the values a reset drew)."""
        self.noise_std[:, mask] = noise_std
        self.dropout[:, mask] = dropout

    def _read(
        self, k: int, frame: Frame, rows: np.ndarray | None = None, sub: Frame | None = None
    ) -> np.ndarray:
        """(N, width) corrupted reading of sensor ``k``; (M, width) of the envs ``rows`` (M,),
        whose frame ``sub`` is (``take_frame(frame, rows)`` when not given).

        For a subset only those envs are read, but the noise and dropout draws are still taken
        for all N envs (and the rows kept), so the generator advances exactly as a full read.
        """
        if rows is not None and sub is None:
            sub = take_frame(frame, rows)
        sensor, width, noisy, lossy = self._plan[k]
        m = self.num_envs if rows is None else rows.shape[0]
        if m == 0 and not (noisy or lossy):
            return np.zeros((0, width), dtype=np.float32)  # nothing to read, nothing to draw
        x = np.asarray(sensor.read(frame if sub is None else sub), dtype=np.float32)
        if x.shape != (m, width):
            raise ValueError(
                f"sensor {sensor.name!r} must read shape {(m, width)}, but got {x.shape}"
            )
        full = (self.num_envs, width)
        if noisy:  # std * N(0, 1): the same numbers as rng.normal(0, std) for one std
            noise = self.noise_std[k][:, None] * self.rng.standard_normal(full)
            x = x + (noise if rows is None else take_rows(noise, rows)).astype(np.float32)
            x = clip(x, *self._bounds[sensor.name])  # np.clip's numbers
        if lossy:
            lost = self.rng.random(full) < self.dropout[k][:, None]
            x = np.where(lost if rows is None else take_rows(lost, rows), sensor.null_value(), x)
        return x if x.dtype == np.float32 else x.astype(np.float32)

    def _assemble(self) -> np.ndarray:
        return self._buffer.copy()  # the histories side by side, in the observation's layout

    def reset(self, frame: Frame, mask: np.ndarray, rows_only: bool = False) -> np.ndarray:
        """Fill the whole history of the envs where ``mask`` (N,) is true with their current
        reading; return the (N, size) observation (other envs keep their history), or with
        ``rows_only`` the (M, size) observation of those envs alone (``[mask]`` of it)."""
        mask = np.asarray(mask, dtype=bool)
        rows = None if mask.all() else mask.nonzero()[0]
        sub = None if rows is None or not rows.size else take_frame(frame, rows)
        for k, hist in enumerate(self._history):
            x = self._read(k, frame, rows, sub)
            if rows is None:
                hist[:] = x[:, None, :]
            elif rows.size:
                hist[rows] = x[:, None, :]
        return self._buffer[mask] if rows_only else self._assemble()

    def observe(self, frame: Frame) -> np.ndarray:
        """Take a reading of every env, push it into the history; (N, size) float32."""
        for k, (sensor, shape, clean, newest, hist) in enumerate(self._observe_plan):
            if clean:  # no draws: the reading goes into its history as it is
                x = np.asarray(sensor.read(frame))
                if x.shape != shape:
                    raise ValueError(
                        f"sensor {sensor.name!r} must read shape {shape}, but got {x.shape}"
                    )
            else:
                x = self._read(k, frame)
            if hist is not None:  # a stack: the older readings move back first
                hist[:, 1:] = hist[:, :-1].copy()
            newest[...] = x  # float32 as np.asarray(x, dtype=np.float32) rounds it
        return self._buffer.copy()  # the histories side by side, in the observation's layout


def _fixed(value: object) -> float:
    """A config's number; 0 for a distribution (its levels are set per env at reset)."""
    return 0.0 if is_random(value) else float(value)  # type: ignore[arg-type]


def take_frame(frame: Frame, rows: np.ndarray) -> Frame:
    """The frame of the envs ``rows`` (M,) only (sensors read envs independently)."""
    others = frame.others
    body = take_body(frame.body, rows)

    def take(x: np.ndarray | None) -> np.ndarray | None:
        return None if x is None else take_rows(x, rows)

    return _built(  # Frame(**these), without its __init__'s cost (a reset of a few envs)
        Frame,
        {
            "body": body,
            "target": take_rows(frame.target, rows),
            "obstacles": frame.obstacles.take(rows),
            "action": take_rows(frame.action, rows),
            "step": take_rows(np.asarray(frame.step), rows),
            "others": None
            if others is None
            else {k: body if v is frame.body else take_body(v, rows) for k, v in others.items()},
            "end_code": take(frame.end_code),
            "points": take(frame.points),
            "visited": take(frame.visited),
            "new_points": take(frame.new_points),
            "own_new_points": take(frame.own_new_points),
        },
    )


def describe_layout(layout: list[tuple[str, slice]]) -> str:
    """A table of the observation layout, one line per component: ``start:stop width name``."""
    lines = [f"{'slice':>11}  {'width':>5}  name"]
    for name, sl in layout:
        lines.append(f"{f'{sl.start}:{sl.stop}':>11}  {sl.stop - sl.start:>5}  {name}")
    total = layout[-1][1].stop if layout else 0
    lines.append(f"{'':>11}  {total:>5}  total")
    return "\n".join(lines)


__all__ = [
    "NOISE_SIGMAS",
    "ObservationPipeline",
    "build_sensors",
    "describe_layout",
    "observation_bounds",
    "observation_layout",
    "observation_size",
    "reading_bounds",
    "take_frame",
]
