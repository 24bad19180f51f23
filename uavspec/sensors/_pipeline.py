"""From sensors to one observation vector: noise, dropout and frame stacking, batched.

Layout: sensors in order; within a sensor its stacked readings newest first; within a reading
its components. Full names are ``sensor.component`` and, for a stacked sensor, ``@t-k`` for the
reading ``k`` steps old (``@t-0`` the newest).

Each reading is corrupted once, when it is taken: ``x + N(0, noise_std^2)`` per element, then
each element is replaced by the sensor's null value with probability ``dropout``. The history
stores corrupted readings. Every random draw comes from the pipeline's own generator and is
taken for all N envs, so a run is reproducible from the seed alone.
"""

from __future__ import annotations

import numpy as np

from uavspec.sensors.base import Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS
from uavspec.sim.types import Frame, SceneInfo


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


class ObservationPipeline:
    """Reads ``sensors`` for ``num_envs`` envs and assembles the (N, size) float32 observation."""

    def __init__(self, sensors: list[Sensor], num_envs: int, rng: np.random.Generator) -> None:
        self.sensors = sensors
        self.num_envs = num_envs
        self.rng = rng
        self._history = [
            np.zeros((num_envs, s.config.stack, s.width), dtype=np.float32) for s in sensors
        ]
        self.layout = self._layout()
        self.size = sum(s.width * s.config.stack for s in sensors)

    def _layout(self) -> list[tuple[str, slice]]:
        out: list[tuple[str, slice]] = []
        start = 0
        for s in self.sensors:
            for k in range(s.config.stack):
                suffix = f"@t-{k}" if s.config.stack > 1 else ""
                for comp, width in s.components():
                    out.append((f"{s.name}.{comp}{suffix}", slice(start, start + width)))
                    start += width
        return out

    def _reading(self, sensor: Sensor, frame: Frame) -> np.ndarray:
        """(N, width) corrupted reading of one sensor."""
        x = np.asarray(sensor.read(frame), dtype=np.float32)
        if x.shape != (self.num_envs, sensor.width):
            raise ValueError(
                f"sensor {sensor.name!r} must read shape {(self.num_envs, sensor.width)}, "
                f"but got {x.shape}"
            )
        cfg = sensor.config
        if cfg.noise_std > 0:
            x = x + self.rng.normal(0.0, cfg.noise_std, x.shape).astype(np.float32)
        if cfg.dropout > 0:
            x = np.where(self.rng.random(x.shape) < cfg.dropout, sensor.null_value(), x)
        return x.astype(np.float32, copy=False)

    def _assemble(self) -> np.ndarray:
        return np.concatenate([h.reshape(self.num_envs, -1) for h in self._history], axis=1)

    def reset(self, frame: Frame, mask: np.ndarray) -> np.ndarray:
        """Fill the whole history of the envs where ``mask`` (N,) is true with their current
        reading; return the (N, size) observation (other envs keep their history)."""
        mask = np.asarray(mask, dtype=bool)
        for sensor, hist in zip(self.sensors, self._history, strict=True):
            x = self._reading(sensor, frame)
            hist[mask] = x[mask, None, :]
        return self._assemble()

    def observe(self, frame: Frame) -> np.ndarray:
        """Take a reading of every env, push it into the history; (N, size) float32."""
        for sensor, hist in zip(self.sensors, self._history, strict=True):
            x = self._reading(sensor, frame)
            hist[:, 1:] = hist[:, :-1].copy()
            hist[:, 0] = x
        return self._assemble()


def describe_layout(layout: list[tuple[str, slice]]) -> str:
    """A table of the observation layout, one line per component: ``start:stop width name``."""
    lines = [f"{'slice':>11}  {'width':>5}  name"]
    for name, sl in layout:
        lines.append(f"{f'{sl.start}:{sl.stop}':>11}  {sl.stop - sl.start:>5}  {name}")
    total = layout[-1][1].stop if layout else 0
    lines.append(f"{'':>11}  {total:>5}  total")
    return "\n".join(lines)


__all__ = ["ObservationPipeline", "build_sensors", "describe_layout"]
