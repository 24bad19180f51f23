"""The batched zone queries (:mod:`uavspec.sim.zones`) against pymunk on shared random scenes.

Each scene is built twice: as a :class:`ZoneGeometry` and as static shapes in a pymunk
``Space`` (a convex polygon one ``Poly``, a disc one ``Circle``, a star-shaped non-convex
polygon the fan of convex triangles about its centre). Thousands of random points and segments
then ask both: inside, distance to the boundary, nearest boundary point, first entry along a
segment (pymunk's ``point_query`` and ``segment_query``).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pymunk
import pytest

from uavspec.sim._jit import use_backend
from uavspec.sim.zones import (
    ZoneGeometry,
    ZoneShape,
    contains,
    nearest_boundary,
    polygon_problem,
    segment_entry,
    signed_distance,
)


@pytest.fixture(params=["numpy", "numba"], autouse=True)
def backend(request: pytest.FixtureRequest) -> Iterator[str]:
    """Every test runs on both backends: the numpy reference and the compiled kernel."""
    with use_backend(request.param):
        yield request.param


SCALE = 20_000.0  # m: a kilometre-scale world
ATOL = 1e-6  # m
QUERIES = 3000


def _convex(rng: np.random.Generator) -> np.ndarray:
    """A random convex polygon: sorted angles on a rotated ellipse (3 to 9 vertices)."""
    k = int(rng.integers(3, 10))
    angles = np.sort(rng.uniform(0, 2 * np.pi, k))
    rx, ry, turn = rng.uniform(500, 5000), rng.uniform(500, 5000), rng.uniform(0, np.pi)
    x, y = rx * np.cos(angles), ry * np.sin(angles)
    c, s = np.cos(turn), np.sin(turn)
    centre = rng.uniform(-SCALE / 2, SCALE / 2, 2)
    return np.stack([c * x - s * y, s * x + c * y], 1) + centre


def _star(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A random star-shaped (simple, usually non-convex) polygon and its centre."""
    k = int(rng.integers(5, 12))
    angles = np.sort(rng.uniform(0, 2 * np.pi, k))
    radius = rng.uniform(800, 5000, k)
    centre = rng.uniform(-SCALE / 2, SCALE / 2, 2)
    return np.stack([radius * np.cos(angles), radius * np.sin(angles)], 1) + centre, centre


def _scene(seed: int) -> tuple[ZoneGeometry, list[list[pymunk.Shape]], pymunk.Space]:
    """Zones and, per zone, its pymunk shapes (one, or the triangles of a star's fan)."""
    rng = np.random.default_rng(seed)
    space = pymunk.Space()
    shapes, parts = [], []
    for i in range(6):
        kind = ("convex", "disc", "star")[i % 3]
        if kind == "convex":
            v = _convex(rng)
            shapes.append(ZoneShape(f"z{i}", vertices=tuple(map(tuple, v))))
            parts.append([pymunk.Poly(space.static_body, v.tolist())])
        elif kind == "disc":
            c, r = rng.uniform(-SCALE / 2, SCALE / 2, 2), float(rng.uniform(300, 4000))
            shapes.append(ZoneShape(f"z{i}", center=(float(c[0]), float(c[1])), radius=r))
            parts.append([pymunk.Circle(space.static_body, r, c.tolist())])
        else:
            v, c = _star(rng)
            shapes.append(ZoneShape(f"z{i}", vertices=tuple(map(tuple, v))))
            fan = [[c, v[j], v[(j + 1) % len(v)]] for j in range(len(v))]
            parts.append([pymunk.Poly(space.static_body, np.array(t).tolist()) for t in fan])
    for group in parts:
        space.add(*group)
    return ZoneGeometry(tuple(shapes)), parts, space


def _points(seed: int, n: int = QUERIES) -> np.ndarray:
    return np.random.default_rng(seed + 1000).uniform(-SCALE * 0.75, SCALE * 0.75, (n, 2))


def _pymunk_point(parts: list[pymunk.Shape], p: np.ndarray) -> tuple[float, float]:
    """(smallest signed distance over the parts, the smallest |distance| over the parts)."""
    infos = [s.point_query(tuple(p)) for s in parts]
    return min(i.distance for i in infos), min(abs(i.distance) for i in infos)


SEEDS = [0, 1, 2, 3]


@pytest.mark.parametrize("seed", SEEDS)
def test_inside_agrees_with_pymunk_point_query(seed: int) -> None:
    geometry, parts, _ = _scene(seed)
    points = _points(seed)
    ours = contains(geometry, points)
    checked = 0
    for z, group in enumerate(parts):
        for p, inside in zip(points, ours[:, z], strict=True):
            lowest, closest = _pymunk_point(group, p)
            if closest < 1e-3:  # on a boundary (or a star's inner fan edge): either answer
                continue
            assert inside == (lowest < 0.0), (z, p)
            checked += 1
    assert checked > 0.99 * len(points) * len(parts)
    assert ours.any() and not ours.all()  # the scenes have points inside and out


@pytest.mark.parametrize("seed", SEEDS)
def test_boundary_distance_and_nearest_point_agree_with_pymunk(seed: int) -> None:
    geometry, parts, _ = _scene(seed)
    points = _points(seed)
    distance, nearest = nearest_boundary(geometry, points)
    signed = signed_distance(geometry, points)
    compared = 0
    for z, group in enumerate(parts):
        single = len(group) == 1  # a convex polygon or a disc: pymunk's is the same boundary
        for k, p in enumerate(points):
            infos = [s.point_query(tuple(p)) for s in group]
            if single:
                info = infos[0]
                assert distance[k, z] == pytest.approx(abs(info.distance), abs=ATOL)
                assert signed[k, z] == pytest.approx(info.distance, abs=ATOL)
                np.testing.assert_allclose(nearest[k, z], tuple(info.point), atol=1e-5)
                compared += 1
            elif all(i.distance > 0 for i in infos):  # outside a star: the nearest triangle
                assert distance[k, z] == pytest.approx(min(i.distance for i in infos), abs=ATOL)
                assert signed[k, z] > 0
                compared += 1
    assert compared > 0.9 * len(points) * len(parts)


def _pymunk_entry(group: list[pymunk.Shape], a: np.ndarray, b: np.ndarray) -> float:
    alphas = [
        info.alpha
        for s in group
        if (info := s.segment_query(tuple(a), tuple(b), 0.0)) is not None and info.shape is not None
    ]
    return min(alphas, default=np.inf)


@pytest.mark.parametrize("seed", SEEDS)
def test_segment_entry_agrees_with_pymunk_segment_query(seed: int) -> None:
    geometry, parts, _ = _scene(seed)
    rng = np.random.default_rng(seed + 2000)
    a = _points(seed)
    b = a + rng.normal(0.0, 6000.0, a.shape)  # long segments: many cross a zone
    ours = segment_entry(geometry, a, b)
    inside = contains(geometry, a)
    hits = 0
    for z, group in enumerate(parts):
        for k in range(len(a)):
            if len(group) > 1 and inside[k, z]:
                continue  # a start inside a star: pymunk answers per triangle
            theirs = _pymunk_entry(group, a[k], b[k])
            if np.isinf(theirs):
                assert np.isinf(ours[k, z]), (z, a[k], b[k], ours[k, z])
            else:
                assert ours[k, z] == pytest.approx(theirs, abs=1e-9), (z, a[k], b[k])
                hits += 1
    assert hits > 500  # the check saw many entries, not only misses


def test_space_queries_find_the_same_zone_as_the_kernel() -> None:
    # pymunk's space-wide nearest query against the kernel's nearest zone (outside all zones)
    geometry, parts, space = _scene(7)
    owner = {id(s): z for z, group in enumerate(parts) for s in group}
    points = _points(7, 500)
    signed = signed_distance(geometry, points)
    for p, row in zip(points, signed, strict=True):
        if (row <= 0).any():
            continue
        info = space.point_query_nearest(tuple(p), SCALE * 10, pymunk.ShapeFilter())
        assert info is not None
        assert owner[id(info.shape)] == int(np.argmin(row))
        assert info.distance == pytest.approx(row.min(), abs=ATOL)


def test_the_backends_agree() -> None:
    # the same formulas in the same order; a few results differ in the last bit (1e-13 m)
    geometry, _, _ = _scene(11)
    a = _points(11)
    b = a + np.random.default_rng(3).normal(0.0, 6000.0, a.shape)
    answers = {}
    for name in ("numpy", "numba"):
        with use_backend(name):
            answers[name] = (
                contains(geometry, a), *nearest_boundary(geometry, a),
                signed_distance(geometry, a), segment_entry(geometry, a, b),
            )  # fmt: skip
    np.testing.assert_array_equal(answers["numpy"][0], answers["numba"][0])  # inside
    for ours, theirs in zip(answers["numpy"][1:], answers["numba"][1:], strict=True):
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9)


def test_a_known_square_and_disc() -> None:
    geometry = ZoneGeometry(
        (
            ZoneShape("square", vertices=((0, 0), (2, 0), (2, 2), (0, 2))),
            ZoneShape("disc", center=(10, 0), radius=1.0),
        )
    )
    points = np.array([[1.0, 1.0], [3.0, 1.0], [10.0, 0.5], [0.0, 5.0]])
    np.testing.assert_array_equal(
        contains(geometry, points), [[True, False], [False, False], [False, True], [False, False]]
    )
    np.testing.assert_allclose(signed_distance(geometry, points)[:, 0], [-1.0, 1.0, 8.0, 3.0])
    np.testing.assert_allclose(
        signed_distance(geometry, points)[:, 1],
        [np.hypot(9, 1) - 1, np.hypot(7, 1) - 1, -0.5, np.hypot(10, 5) - 1],
    )
    t = segment_entry(
        geometry, np.array([[-2.0, 1.0], [8.0, 0.0]]), np.array([[2.0, 1.0], [12.0, 0.0]])
    )
    np.testing.assert_allclose(t, [[0.5, np.inf], [np.inf, 0.25]])


@pytest.mark.parametrize("which", ["disc", "polygon"])
def test_scenes_of_one_kind_of_zone(which: str) -> None:
    shape = (
        ZoneShape("z", center=(0.0, 0.0), radius=1.0)
        if which == "disc"
        else ZoneShape("z", vertices=((-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)))
    )
    geometry = ZoneGeometry((shape,))
    points = np.array([[0.0, 0.0], [3.0, 0.0]])
    np.testing.assert_array_equal(contains(geometry, points)[:, 0], [True, False])
    np.testing.assert_allclose(signed_distance(geometry, points)[:, 0], [-1.0, 2.0])
    t = segment_entry(geometry, points[1:], np.array([[-3.0, 0.0]]))
    np.testing.assert_allclose(t, [[1 / 3]])


@pytest.mark.parametrize(
    ("vertices", "words"),
    [
        ([(0, 0), (1, 0)], "at least 3"),
        ([(0, 0), (1, 0), (2, 0)], "non-zero area"),
        ([(0, 0), (2, 2), (2, 0), (0, 2)], "edges 0 and 2 intersect"),  # a bow tie
        ([(0, 0), (1, 0), (1, 1), (0, 0)], "distinct"),
    ],
)
def test_polygons_that_are_not_simple_are_named(vertices: list, words: str) -> None:
    problem = polygon_problem(vertices)
    assert problem is not None and words in problem


def test_a_simple_non_convex_polygon_is_accepted() -> None:
    assert polygon_problem([(0, 0), (4, 0), (4, 4), (2, 1), (0, 4)]) is None
