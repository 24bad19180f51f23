"""The scene renderer draws a non-blank, deterministic image that follows the agent."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from uavspec.envs.render import render_scene, save_animation
from uavspec.sim.rotation import quat_from_yaw
from uavspec.sim.types import BodyState, Frame, ObstacleArrays, SceneInfo, oriented_boxes


def make_scene(shape: str = "box") -> SceneInfo:
    return SceneInfo(
        world_shape=shape,
        world_x=(-50.0, 50.0),
        world_y=(-30.0, 30.0),
        world_center=(0.0, 0.0),
        world_radius=40.0,
        ground=0.0,
        ceiling=40.0,
        target_radius=1.5,
        trigger_margin=1.0,
        collision_radius=0.25,
        action_names=("vx", "vy", "vz", "yaw_rate"),
        control_period=0.1,
        max_steps=100,
    )


def make_frame(agent: tuple[float, float, float], yaw: float = 0.0) -> Frame:
    """Two envs: env 0 has one of each obstacle kind (and a padded slot), env 1 none."""
    obstacles = ObstacleArrays(
        cylinders=np.array([[[10, 10, 1, 8], [0, 0, 0, 0]], [[0, 0, 0, 0], [0, 0, 0, 0]]], float),
        cylinder_mask=np.array([[True, False], [False, False]]),
        boxes=np.array([[[-20, 15, 5, 2, 3, 5]], [[0, 0, 0, 0, 0, 0]]], float),
        box_mask=np.array([[True], [False]]),
        spheres=np.array([[[20, -15, 10, 2]], [[0, 0, 0, 0]]], float),
        sphere_mask=np.array([[True], [False]]),
    )
    position = np.array([agent, (0.0, 0.0, 5.0)])
    return Frame(
        body=BodyState(
            position, np.zeros((2, 3)), quat_from_yaw(np.array([yaw, 0.0])), np.zeros((2, 3))
        ),
        target=np.array([[30.0, 20.0, 10.0], [-30.0, -20.0, 10.0]]),
        obstacles=obstacles,
        action=np.zeros((2, 4)),
        step=np.array([3, 4]),
    )


def test_image_shape_dtype_and_not_blank() -> None:
    image = render_scene(make_scene(), make_frame((0, 0, 5)), size=(320, 200))
    assert image.shape == (200, 320, 3)
    assert image.dtype == np.uint8
    colours = np.unique(image.reshape(-1, 3), axis=0)
    assert len(colours) > 20
    assert (image < 250).any(axis=2).mean() > 0.02  # a few percent of the pixels are drawn


def test_image_is_deterministic_and_follows_the_agent() -> None:
    scene = make_scene()
    a = render_scene(scene, make_frame((0, 0, 5)))
    b = render_scene(scene, make_frame((0, 0, 5)))
    moved = render_scene(scene, make_frame((12, -8, 20)))
    turned = render_scene(scene, make_frame((0, 0, 5), yaw=1.5))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, moved)
    assert not np.array_equal(a, turned)


def test_trail_env_index_and_cylinder_world() -> None:
    scene = make_scene("cylinder")
    frame = make_frame((5, 5, 5))
    plain = render_scene(scene, frame)
    trail = np.array([[-30, -10, 2], [-15, -5, 4], [5, 5, 5]], float)
    with_trail = render_scene(scene, frame, trail=trail)
    other = render_scene(scene, frame, env_index=1)
    assert plain.shape == (320, 640, 3)
    assert not np.array_equal(plain, with_trail)
    assert not np.array_equal(plain, other)


def test_bad_arguments() -> None:
    scene, frame = make_scene(), make_frame((0, 0, 5))
    with pytest.raises(IndexError, match="env_index"):
        render_scene(scene, frame, env_index=2)
    with pytest.raises(ValueError, match="trail"):
        render_scene(scene, frame, trail=np.zeros((4, 2)))
    with pytest.raises(ValueError, match="size"):
        render_scene(scene, frame, size=(10, 10))


def test_save_animation_png_and_gif(tmp_path: Path) -> None:
    scene = make_scene()
    frames = [render_scene(scene, make_frame((x, 0, 5)), size=(200, 100)) for x in (-10, 0, 10)]
    png = save_animation(frames, tmp_path / "out" / "last.png")
    with Image.open(png) as image:
        np.testing.assert_array_equal(np.asarray(image.convert("RGB")), frames[-1])
    gif = save_animation(frames, tmp_path / "episode.gif", fps=5)
    with Image.open(gif) as image:
        assert image.n_frames == 3
        assert image.size == (200, 100)
        assert image.info["duration"] == 200
    with pytest.raises(ValueError, match=r"\.png or \.gif"):
        save_animation(frames, tmp_path / "out.mp4")
    with pytest.raises(ValueError, match="at least one"):
        save_animation([], tmp_path / "out.png")


def test_a_turned_box_is_drawn_turned() -> None:
    """The top view draws a box's footprint at its yaw; the side view its extent along x."""
    from uavspec.envs.render import _box_side, _box_top

    c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
    row = np.array([-20.0, 15.0, 5.0, 2.0, 1.0, 5.0, c, s])  # 30 degrees
    corners = _box_top(row).get_xy()[:4]
    expect = [(-20 + c * u - s * v, 15 + s * u + c * v) for u, v in [(-2, -1), (2, -1), (2, 1), (-2, 1)]]  # fmt: skip
    np.testing.assert_allclose(corners, expect, atol=1e-12)
    side = _box_side(row)
    np.testing.assert_allclose(
        [side.get_x(), side.get_width()], [-20 - (2 * c + s), 2 * (2 * c + s)]
    )
    frame = make_frame((0, 0, 5))
    turned = dataclasses.replace(frame.obstacles, boxes=oriented_boxes(frame.obstacles.boxes))
    turned.boxes[0, 0, 6:] = (c, s)
    image = render_scene(
        make_scene(), dataclasses.replace(frame, obstacles=turned), size=(320, 200)
    )
    assert not np.array_equal(image, render_scene(make_scene(), frame, size=(320, 200)))


def test_the_other_agents_of_a_game_are_drawn() -> None:
    from uavspec.envs.game import BatchedGame
    from uavspec.envs.render import render_scene
    from uavspec.spec.loader import load_spec

    spec = load_spec(Path(__file__).resolve().parents[2] / "specs" / "pursuit_1v1.yaml")
    game = BatchedGame(spec, 2, seed=0)
    game.reset()
    scene, frame = game.world.groups[0].scene, game.frames[0]
    with_others = render_scene(scene, frame, env_index=0)
    alone = render_scene(scene, dataclasses.replace(frame, others=None), env_index=0)
    assert with_others.shape == alone.shape and not np.array_equal(with_others, alone)
