"""The public constructors: a spec (or a path to one) in, a gymnasium env out."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from gymnasium.vector import AutoresetMode

from uavspec.envs.single import UavEnv
from uavspec.envs.stages import spec_for_stage
from uavspec.envs.vector import UavVectorEnv
from uavspec.spec.models import Spec
from uavspec.spec.study import ScheduleSegment


def _resolve(spec: Spec | str | Path, stage: str | int | None) -> Spec:
    if not isinstance(spec, Spec):
        from uavspec.spec.loader import load_spec

        spec = load_spec(spec)
    return spec_for_stage(spec, stage)


def make_env(
    spec: Spec | str | Path,
    *,
    stage: str | int | None = None,
    seed: int | None = None,
    render_mode: str | None = None,
) -> UavEnv:
    """A single ``gymnasium.Env`` of ``spec`` (a Spec or a YAML path), optionally at a
    curriculum ``stage`` (name or index); ``seed`` defaults to the spec's seed."""
    return UavEnv(_resolve(spec, stage), seed=seed, render_mode=render_mode)


def make_vec_env(
    spec: Spec | str | Path,
    num_envs: int,
    *,
    stage: str | int | None = None,
    seed: int | None = None,
    autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
    render_mode: str | None = None,
    schedule: Sequence[ScheduleSegment] = (),
) -> UavVectorEnv:
    """A natively batched ``gymnasium.vector.VectorEnv`` of ``num_envs`` envs of ``spec``;
    ``schedule``: a stage's ``parameter_schedule`` (:mod:`uavspec.envs.schedule`)."""
    return UavVectorEnv(
        _resolve(spec, stage),
        num_envs,
        seed=seed,
        autoreset_mode=autoreset_mode,
        render_mode=render_mode,
        schedule=schedule,
    )
