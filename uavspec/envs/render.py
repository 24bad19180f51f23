"""Draw one env of a frame as an RGB image: a top-down (x-y) and a side (x-z) view.

Uses matplotlib's Agg canvas on a private :class:`~matplotlib.figure.Figure` (no pyplot, no
GUI); one figure per image size is kept, its static scene drawn once per env layout and the
agent blitted over it each frame, so rendering an episode is cheap.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PatchCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon, Rectangle

from uavspec.sim.rotation import quat_to_matrix
from uavspec.sim.types import Frame, SceneInfo, oriented_boxes

DPI = 100
HEADING_LENGTH = 0.06  # heading arrow length as a fraction of the area's horizontal extent
MARGIN = 0.05  # empty border around the world as a fraction of its size

_OBSTACLE = {"facecolor": "#6b8e23", "edgecolor": "#3b5e13", "alpha": 0.8}
_SPHERE = {"facecolor": "#8e6bbf", "edgecolor": "#5e3b8f", "alpha": 0.7}
_ZONE = {"facecolor": "none", "edgecolor": "#c9a227", "linestyle": "--", "linewidth": 0.6}
_NO_FLY = {"facecolor": "#d62728", "edgecolor": "#8b0000", "alpha": 0.25}
_TARGET = "#d62728"
_AGENT = "#1f77b4"
_OTHERS = "#d62728"  # the other agents of a game


class SceneRenderer:
    """A reusable two-panel figure of ``size`` = (width, height) pixels.

    The static scene (world, obstacles, target, axes) of an env is drawn once and kept as a
    background; each frame restores it and draws only the agent, its heading, its trail and
    the step in the title (matplotlib blitting), so an episode costs one full draw.
    """

    def __init__(self, size: tuple[int, int] = (640, 320)) -> None:
        width, height = size
        if width < 64 or height < 64:
            raise ValueError(f"size must be at least (64, 64) pixels, but got size={size}")
        self.size = (int(width), int(height))
        self.figure = Figure(figsize=(width / DPI, height / DPI), dpi=DPI)
        self.canvas = FigureCanvasAgg(self.figure)
        self.top, self.side = self.figure.subplots(1, 2)
        self.figure.subplots_adjust(left=0.06, right=0.99, bottom=0.08, top=0.92, wspace=0.18)
        self._key: tuple[object, ...] | None = None
        self._background: object = None
        self._dynamic: dict[str, list[Line2D]] = {}

    def render(
        self, scene: SceneInfo, frame: Frame, env_index: int = 0, trail: np.ndarray | None = None
    ) -> np.ndarray:
        """(H, W, 3) uint8 image of env ``env_index``; ``trail`` (T, 3) m is its past path."""
        n = frame.body.position.shape[0]
        if not 0 <= env_index < n:
            raise IndexError(f"env_index must be in [0, {n}), but got env_index={env_index}")
        if trail is not None and (trail.ndim != 2 or trail.shape[1] != 3):
            raise ValueError(f"trail must have shape (T, 3), but got {trail.shape}")
        key = _static_key(scene, frame, env_index)
        if key != self._key:
            self._draw_static(scene, frame, env_index)
            self._key = key
        self.canvas.restore_region(self._background)
        step = int(frame.step[env_index])
        self.top.title.set_text(f"top view (x-y) [m], step {step}")
        self.top.draw_artist(self.top.title)
        for ax, axes in ((self.top, (0, 1)), (self.side, (0, 2))):
            lines = self._dynamic[ax.get_label()]
            _update_agent(lines, frame, env_index, trail, scene.horizontal_extent, axes)
            for line in lines:
                ax.draw_artist(line)
        image = np.asarray(self.canvas.buffer_rgba())[..., :3]
        return np.ascontiguousarray(image, dtype=np.uint8)

    def _draw_static(self, scene: SceneInfo, frame: Frame, i: int) -> None:
        """Draw everything but the agent and the step, and keep it as the background."""
        for ax in (self.top, self.side):
            ax.clear()
            ax.tick_params(labelsize=6, length=2, pad=1)
        x_lim, y_lim = _horizontal_limits(scene)
        z_lim = _vertical_limits(scene)
        _draw_top(self.top, scene, frame, i, x_lim, y_lim)
        _draw_side(self.side, scene, frame, i, x_lim, z_lim)
        self.top.set_title("top view (x-y) [m], step 0", fontsize=7, pad=2)
        self.top.title.set_animated(True)
        self.side.set_title("side view (x-z) [m]", fontsize=7, pad=2)
        self.top.set_label("top")
        self.side.set_label("side")
        self._dynamic = {ax.get_label(): _agent_lines(ax) for ax in (self.top, self.side)}
        self.canvas.draw()
        self._background = self.canvas.copy_from_bbox(self.figure.bbox)


@lru_cache(maxsize=4)
def _renderer(size: tuple[int, int]) -> SceneRenderer:
    return SceneRenderer(size)


def render_scene(
    scene: SceneInfo,
    frame: Frame,
    env_index: int = 0,
    trail: np.ndarray | None = None,
    size: tuple[int, int] = (640, 320),
) -> np.ndarray:
    """Draw env ``env_index`` of ``frame``: (H, W, 3) uint8 for ``size`` = (W, H) pixels.

    Top-down view: world boundary, obstacles (cylinders, boxes, spheres) with their trigger
    zone, the target and its success radius, the agent with its heading, the other agents of a
    game (squares, ``frame.others``), and ``trail`` (T, 3).
    Side view (x-z): ground, ceiling, obstacles, target, agent and trail.
    """
    return _renderer((int(size[0]), int(size[1]))).render(scene, frame, env_index, trail)


def save_animation(frames: Sequence[np.ndarray], path: str | Path, *, fps: float = 10.0) -> Path:
    """Write ``frames`` ((H, W, 3) uint8 each) to ``path``: ``.png`` keeps the last frame,
    ``.gif`` is an animation at ``fps`` frames per second (looping). Returns the path."""
    from PIL import Image

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".png", ".gif"):
        raise ValueError(f"path must end in .png or .gif, but got path={str(path)!r}")
    if not frames:
        raise ValueError("frames must hold at least one image, but got an empty list")
    if fps <= 0:
        raise ValueError(f"fps must be > 0, but got fps={fps}")
    path.parent.mkdir(parents=True, exist_ok=True)
    images = [Image.fromarray(np.asarray(f, dtype=np.uint8)) for f in frames]
    if suffix == ".png":
        images[-1].save(path)
    else:
        # One 256-colour palette for the episode (from its last frame, which holds the static
        # scene and the whole trail), each frame mapped onto it without dithering: ~10x
        # faster than a palette per frame, and unchanged pixels stay unchanged between frames.
        palette = images[-1].quantize(colors=256, method=Image.Quantize.MEDIANCUT)
        indexed = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
        duration = max(1, round(1000.0 / fps))  # ms per frame
        indexed[0].save(path, save_all=True, append_images=indexed[1:], duration=duration, loop=0)
    return path


# --- drawing -------------------------------------------------------------------------------


def _horizontal_limits(scene: SceneInfo) -> tuple[tuple[float, float], tuple[float, float]]:
    if scene.world_shape != "cylinder":  # box or planar
        (x0, x1), (y0, y1) = scene.world_x, scene.world_y
    else:
        (cx, cy), r = scene.world_center, scene.world_radius
        x0, x1, y0, y1 = cx - r, cx + r, cy - r, cy + r
    mx, my = MARGIN * (x1 - x0 or 1.0), MARGIN * (y1 - y0 or 1.0)
    return (x0 - mx, x1 + mx), (y0 - my, y1 + my)


def _vertical_limits(scene: SceneInfo) -> tuple[float, float]:
    margin = MARGIN * scene.ceiling
    return scene.ground - margin, scene.ground + scene.ceiling + margin


def _heading(frame: Frame, i: int) -> np.ndarray:
    """(3,) unit forward axis of the body in the world frame."""
    return quat_to_matrix(frame.body.attitude[i : i + 1])[0][:, 0]


def _static_key(scene: SceneInfo, frame: Frame, i: int) -> tuple[object, ...]:
    """What the background of env ``i`` depends on: the scene, its obstacles and target."""
    o = frame.obstacles
    parts = (
        o.cylinders[i][o.cylinder_mask[i]],
        o.boxes[i][o.box_mask[i]],
        o.spheres[i][o.sphere_mask[i]],
        frame.target[i],
    )
    return (scene, *(np.asarray(p, dtype=np.float64).tobytes() for p in parts))


def _add(ax: Axes, patches: list[Patch], style: dict[str, object]) -> None:
    if patches:
        ax.add_collection(PatchCollection(patches, match_original=False, **style))


def _box_top(box: np.ndarray) -> Patch:
    """A box row (8,) seen from above: its footprint, turned by its yaw."""
    cx, cy, _, hx, hy, _, c, s = box
    corners = np.array([(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)])
    turned = corners @ np.array([[c, s], [-s, c]])  # rows (x, y) -> (c x - s y, s x + c y)
    return Polygon(turned + np.array([cx, cy]), closed=True)


def _box_side(box: np.ndarray) -> Patch:
    """A box row (8,) seen from the side (x-z): its extent along x at its yaw."""
    cx, _, cz, hx, hy, hz, c, s = box
    half = abs(c) * hx + abs(s) * hy
    return Rectangle((cx - half, cz - hz), 2 * half, 2 * hz)


def _draw_top(
    ax: Axes,
    scene: SceneInfo,
    frame: Frame,
    i: int,
    x_lim: tuple[float, float],
    y_lim: tuple[float, float],
) -> None:
    if scene.world_shape != "cylinder":  # box or planar
        (x0, x1), (y0, y1) = scene.world_x, scene.world_y
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="black"))
    else:
        ax.add_patch(Circle(scene.world_center, scene.world_radius, fill=False, edgecolor="black"))
    obstacles = frame.obstacles
    cylinders = obstacles.cylinders[i][obstacles.cylinder_mask[i]]
    boxes = obstacles.boxes[i][obstacles.box_mask[i]]
    spheres = obstacles.spheres[i][obstacles.sphere_mask[i]]
    margin = scene.trigger_margin
    solid: list[Patch] = [Circle((x, y), r) for x, y, r, _ in cylinders]
    solid += [_box_top(box) for box in oriented_boxes(boxes)]
    _add(ax, solid, _OBSTACLE)
    _add(ax, [Circle((x, y), r) for x, y, _, r in spheres], _SPHERE)
    if margin > 0:
        zones: list[Patch] = [Circle((x, y), r + margin) for x, y, r, _ in cylinders]
        zones += [Circle((x, y), r + margin) for x, y, _, r in spheres]
        _add(ax, zones, _ZONE)
    no_fly: list[Patch] = [
        Circle(s.center, s.radius) if s.is_disc else Polygon(np.asarray(s.vertices), closed=True)
        for s in scene.zones.shapes
    ]
    _add(ax, no_fly, _NO_FLY)  # a planar world's zones (scenario.zones)
    target = frame.target[i]
    ax.add_patch(Circle((target[0], target[1]), scene.target_radius, color=_TARGET, alpha=0.25))
    ax.plot(target[0], target[1], marker="*", color=_TARGET, markersize=8)
    ax.set_xlim(*x_lim)
    ax.set_ylim(*y_lim)
    ax.set_aspect("equal", adjustable="box")


def _draw_side(
    ax: Axes,
    scene: SceneInfo,
    frame: Frame,
    i: int,
    x_lim: tuple[float, float],
    z_lim: tuple[float, float],
) -> None:
    ground, top = scene.ground, scene.ground + scene.ceiling
    ax.axhspan(z_lim[0], ground, color="#a0825a", alpha=0.5, linewidth=0)
    ax.axhline(ground, color="#6b4f2a", linewidth=1.0)
    ax.axhline(top, color="gray", linestyle="--", linewidth=0.8)
    obstacles = frame.obstacles
    cylinders = obstacles.cylinders[i][obstacles.cylinder_mask[i]]
    boxes = obstacles.boxes[i][obstacles.box_mask[i]]
    spheres = obstacles.spheres[i][obstacles.sphere_mask[i]]
    solid: list[Patch] = [Rectangle((x - r, ground), 2 * r, h) for x, _, r, h in cylinders]
    solid += [_box_side(box) for box in oriented_boxes(boxes)]
    _add(ax, solid, _OBSTACLE)
    _add(ax, [Circle((x, z), r) for x, _, z, r in spheres], _SPHERE)
    target = frame.target[i]
    ax.add_patch(Circle((target[0], target[2]), scene.target_radius, color=_TARGET, alpha=0.25))
    ax.plot(target[0], target[2], marker="*", color=_TARGET, markersize=8)
    ax.set_xlim(*x_lim)
    ax.set_ylim(*z_lim)


def _agent_lines(ax: Axes) -> list[Line2D]:
    """The animated artists of one panel: trail, heading, agent, the other agents of a game
    (drawn in that order)."""
    lines = [
        Line2D([], [], color=_AGENT, alpha=0.5, linewidth=1.0),
        Line2D([], [], color="black", linewidth=1.2),
        Line2D([], [], marker="o", color=_AGENT, markersize=5),
        Line2D([], [], marker="s", linestyle="none", color=_OTHERS, markersize=5),
    ]
    for line in lines:
        line.set_animated(True)
        ax.add_line(line)
    return lines


def _update_agent(
    lines: list[Line2D],
    frame: Frame,
    i: int,
    trail: np.ndarray | None,
    extent: float,
    axes: tuple[int, int],
) -> None:
    """Move the trail, the agent's position and its heading, and the other agents of a game
    (squares), projected on world ``axes``."""
    a, b = axes
    path, heading, agent, others = lines
    if trail is not None and len(trail) > 1:
        path.set_data(trail[:, a], trail[:, b])
    else:
        path.set_data([], [])
    p = frame.body.position[i]
    tip = p + HEADING_LENGTH * extent * _heading(frame, i)
    heading.set_data([p[a], tip[a]], [p[b], tip[b]])
    agent.set_data([p[a]], [p[b]])
    rest = [
        body.position[i]
        for body in (frame.others or {}).values()
        if not np.array_equal(body.position[i], p)
    ]
    others.set_data([q[a] for q in rest], [q[b] for q in rest])
