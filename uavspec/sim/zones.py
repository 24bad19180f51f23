"""Zones of a planar world (no-fly and SAM zones): simple polygons and discs, and the batched
queries over them.

Every query has a numpy reference and a compiled twin (:mod:`uavspec.sim._zones_kernel`), chosen
by the backend in effect (:func:`uavspec.sim._jit.backend`). A spec's zones are static (the same in every env), so :class:`ZoneGeometry` holds them as
tuples (hashable: part of :class:`~uavspec.sim.types.SceneInfo`) and derives the arrays the
queries read. Every query is a pure numpy function over ``P`` points or segments (flatten
``(N, M)`` agents, or ``(R, N)`` physics steps, into ``P``) against all ``Z`` zones at once:
the loops run over a spec's few zones, never over envs or points.

- :func:`contains`: ``(P, Z)`` point inside (even-odd crossings for polygons, so any simple
  polygon, convex or not; a disc's closed disc);
- :func:`nearest_boundary`: ``(P, Z)`` distance to each zone's boundary and ``(P, Z, 2)`` the
  nearest boundary point; :func:`signed_distance`: negative inside;
- :func:`segment_entry`: ``(P, Z)`` the fraction ``t`` in [0, 1] along ``a -> b`` of the first
  point in each zone (0 where ``a`` is inside, ``inf`` where the segment misses it).

``tests/sim/test_zones_pymunk.py`` checks every query against pymunk's ``point_query`` and
``segment_query`` on random scenes.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from uavspec.sim import _jit, _zones_kernel

Point = tuple[float, float]


@dataclass(frozen=True)
class ZoneShape:
    """One zone: a simple polygon (``vertices``, either orientation) or, with ``radius > 0``,
    the disc of that radius about ``center`` [m]."""

    name: str
    vertices: tuple[Point, ...] = ()
    center: Point = (0.0, 0.0)
    radius: float = 0.0

    @property
    def is_disc(self) -> bool:
        return self.radius > 0.0


@dataclass(frozen=True)
class ZoneGeometry:
    """Every zone of a spec, in order; the arrays the queries read are derived on first use."""

    shapes: tuple[ZoneShape, ...] = ()

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.shapes)

    def __len__(self) -> int:
        return len(self.shapes)

    def indices(self, names: tuple[str, ...] | list[str] | None) -> np.ndarray:
        """The zone indices of ``names`` (``None``: every zone); a name that is no zone's is
        skipped (a spec that names one is refused at load time)."""
        if names is None:
            return np.arange(len(self.shapes))
        return np.array([self.names.index(n) for n in names if n in self.names], dtype=np.int64)

    @cached_property
    def polygon_zones(self) -> np.ndarray:
        """(Zp,) indices of the polygon zones."""
        return np.array([i for i, s in enumerate(self.shapes) if not s.is_disc], dtype=np.int64)

    @cached_property
    def disc_zones(self) -> np.ndarray:
        """(Zd,) indices of the disc zones."""
        return np.array([i for i, s in enumerate(self.shapes) if s.is_disc], dtype=np.int64)

    @cached_property
    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Polygon edges ``a, b`` (E, 2) and ``starts`` (Zp,): the first edge of each polygon
        zone (a polygon's edges are contiguous, the last closes it)."""
        a: list[np.ndarray] = []
        b: list[np.ndarray] = []
        starts: list[int] = []
        for i in self.polygon_zones:
            v = np.asarray(self.shapes[i].vertices, dtype=np.float64)
            starts.append(sum(x.shape[0] for x in a))
            a.append(v)
            b.append(np.roll(v, -1, axis=0))
        if not a:
            return np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0, dtype=np.int64)
        return np.concatenate(a), np.concatenate(b), np.array(starts, dtype=np.int64)

    @cached_property
    def discs(self) -> np.ndarray:
        """(Zd, 3) centre x, y and radius of the disc zones [m]."""
        rows = [(*self.shapes[i].center, self.shapes[i].radius) for i in self.disc_zones]
        return np.array(rows, dtype=np.float64).reshape(-1, 3)

    @cached_property
    def kernel_arrays(self) -> tuple[np.ndarray, ...]:
        """``kind, lo, hi, a, b, disc`` as :mod:`uavspec.sim._zones_kernel` reads them."""
        z = len(self.shapes)
        kind, lo, hi = np.zeros(z, np.int64), np.zeros(z, np.int64), np.zeros(z, np.int64)
        disc = np.zeros((z, 3))
        a, b, starts = self.edges
        ends = [*starts[1:], a.shape[0]] if len(starts) else []
        for i, start, end in zip(self.polygon_zones, starts, ends, strict=True):
            lo[i], hi[i] = start, end
        for i, row in zip(self.disc_zones, self.discs, strict=True):
            kind[i], disc[i] = 1, row
        return kind, lo, hi, np.ascontiguousarray(a), np.ascontiguousarray(b), disc


def _compiled() -> bool:
    return _jit.backend() == "numba"


def _points(points: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 2))


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The z component of ``u x v`` for (..., 2) vectors."""
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def contains(geometry: ZoneGeometry, points: np.ndarray) -> np.ndarray:
    """(P, Z) bool: point ``points[p]`` (P, 2) [m] lies inside zone ``z``.

    Polygons by the even-odd rule (a horizontal ray from the point crosses the boundary an odd
    number of times: exact for any simple polygon); discs ``|p - c| <= r``.
    """
    p = _points(points)
    if _compiled():
        return _zones_kernel.point_queries(p, *geometry.kernel_arrays)[0]
    out = np.zeros((p.shape[0], len(geometry)), dtype=bool)
    a, b, starts = geometry.edges
    if len(starts):
        px, py = p[:, 0:1], p[:, 1:2]  # (P, 1) against (E,)
        straddles = (a[:, 1] > py) != (b[:, 1] > py)
        dy = np.where(b[:, 1] == a[:, 1], 1.0, b[:, 1] - a[:, 1])
        x_at = a[:, 0] + (py - a[:, 1]) * (b[:, 0] - a[:, 0]) / dy
        crossings = (straddles & (px < x_at)).astype(np.int64)
        out[:, geometry.polygon_zones] = np.add.reduceat(crossings, starts, axis=1) % 2 == 1
    if len(geometry.disc_zones):
        c, r = geometry.discs[:, :2], geometry.discs[:, 2]
        d2 = ((p[:, None, :] - c[None]) ** 2).sum(axis=-1)
        out[:, geometry.disc_zones] = d2 <= r * r
    return out


def nearest_boundary(geometry: ZoneGeometry, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distance (P, Z) [m] from each point (P, 2) to each zone's boundary, and the nearest
    boundary point (P, Z, 2): the nearest point of the nearest edge (polygons), or
    ``c + r (p - c) / |p - c|`` (discs; ``c + (r, 0)`` at the centre)."""
    p = _points(points)
    if _compiled():
        _, distance, nearest = _zones_kernel.point_queries(p, *geometry.kernel_arrays)
        return distance, nearest
    n, z = p.shape[0], len(geometry)
    distance, nearest = np.zeros((n, z)), np.zeros((n, z, 2))
    a, b, starts = geometry.edges
    if len(starts):
        f = b - a  # (E, 2)
        t = ((p[:, None, :] - a[None]) * f[None]).sum(axis=-1) / (f * f).sum(axis=-1)
        q = a[None] + np.clip(t, 0.0, 1.0)[..., None] * f[None]  # (P, E, 2)
        d = np.sqrt(((p[:, None, :] - q) ** 2).sum(axis=-1))
        ends = [*starts[1:], a.shape[0]]
        rows = np.arange(n)
        for zone, start, end in zip(geometry.polygon_zones, starts, ends, strict=True):
            k = start + np.argmin(d[:, start:end], axis=1)
            distance[:, zone], nearest[:, zone] = d[rows, k], q[rows, k]
    if len(geometry.disc_zones):
        c, r = geometry.discs[None, :, :2], geometry.discs[None, :, 2]
        offset = p[:, None, :] - c  # (P, Zd, 2)
        length = np.sqrt((offset**2).sum(axis=-1))
        safe = np.where(length > 0.0, length, 1.0)[..., None]
        unit = np.where(length[..., None] > 0.0, offset / safe, np.array([1.0, 0.0]))
        distance[:, geometry.disc_zones] = np.abs(length - r)
        nearest[:, geometry.disc_zones] = c + r[..., None] * unit
    return distance, nearest


def signed_distance(geometry: ZoneGeometry, points: np.ndarray) -> np.ndarray:
    """(P, Z) distance [m] from each point (P, 2) to each zone's boundary, negative inside."""
    p = _points(points)
    if _compiled():
        inside, distance, _ = _zones_kernel.point_queries(p, *geometry.kernel_arrays)
        return np.where(inside, -distance, distance)
    distance, _ = nearest_boundary(geometry, p)
    return np.where(contains(geometry, p), -distance, distance)


def segment_entry(geometry: ZoneGeometry, start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """(P, Z) the fraction ``t`` in [0, 1] along each segment ``start -> end`` (P, 2) [m] at
    which it first enters each zone: 0 where ``start`` is inside, ``inf`` where it never is.

    Polygons: the first crossing of an edge (``a + t d = e0 + u f`` with ``t, u`` in [0, 1]);
    discs: the smaller root of ``|a + t d - c| = r``. A segment that only runs along an edge
    (parallel, overlapping) is taken as missing it.
    """
    s, e = _points(start), _points(end)
    if _compiled():
        return _zones_kernel.segment_queries(s, e, *geometry.kernel_arrays)
    n = s.shape[0]
    out = np.full((n, len(geometry)), np.inf)
    d = e - s  # (P, 2)
    a, b, starts = geometry.edges
    if len(starts):
        f = b - a
        denom = _cross(d[:, None, :], f[None])  # (P, E)
        w = a[None] - s[:, None, :]
        safe = np.where(denom == 0.0, 1.0, denom)
        t, u = _cross(w, f[None]) / safe, _cross(w, d[:, None, :]) / safe
        hit = (denom != 0.0) & (t >= 0.0) & (t <= 1.0) & (u >= 0.0) & (u <= 1.0)
        first = np.minimum.reduceat(np.where(hit, t, np.inf), starts, axis=1)
        out[:, geometry.polygon_zones] = first
    if len(geometry.disc_zones):
        c, r = geometry.discs[None, :, :2], geometry.discs[None, :, 2]
        m = s[:, None, :] - c  # (P, Zd, 2)
        qa = (d * d).sum(axis=-1)[:, None]
        qb = 2.0 * (d[:, None, :] * m).sum(axis=-1)
        qc = (m * m).sum(axis=-1) - r * r
        root = qb * qb - 4.0 * qa * qc
        safe = np.where(qa > 0.0, qa, 1.0)
        t0 = (-qb - np.sqrt(np.maximum(root, 0.0))) / (2.0 * safe)
        hit = (qa > 0.0) & (root >= 0.0) & (t0 >= 0.0) & (t0 <= 1.0)
        out[:, geometry.disc_zones] = np.where(hit, t0, np.inf)
    return np.where(contains(geometry, s), 0.0, out)


def _segments_cross(p: Point, q: Point, r: Point, s: Point) -> bool:
    """Whether the closed segments ``p q`` and ``r s`` share a point."""

    def orient(a: Point, b: Point, c: Point) -> float:
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    def on(a: Point, b: Point, c: Point) -> bool:  # c on segment a b, given collinear
        return min(a[0], b[0]) <= c[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= c[1] <= max(
            a[1], b[1]
        )

    d1, d2, d3, d4 = orient(r, s, p), orient(r, s, q), orient(p, q, r), orient(p, q, s)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return True
    return (
        (d1 == 0 and on(r, s, p))
        or (d2 == 0 and on(r, s, q))
        or (d3 == 0 and on(p, q, r))
        or (d4 == 0 and on(p, q, s))
    )


def polygon_problem(vertices: list[Point] | tuple[Point, ...]) -> str | None:
    """Why ``vertices`` are not a simple polygon (``None`` if they are): at least 3 distinct
    vertices, a non-zero area, and no two edges meeting except neighbours at their vertex."""
    v = [(float(x), float(y)) for x, y in vertices]
    if len(v) < 3:
        return f"a polygon needs at least 3 vertices, but got {len(v)}"
    if len(set(v)) != len(v):
        return "a polygon's vertices must be distinct (do not repeat the first at the end)"
    k = len(v)
    for i in range(k):
        for j in range(i + 1, k):
            if j == i + 1 or (i == 0 and j == k - 1):
                continue  # neighbours share a vertex
            if _segments_cross(v[i], v[(i + 1) % k], v[j], v[(j + 1) % k]):
                return (
                    f"a polygon must be simple, but its edges {i} and {j} intersect "
                    f"({v[i]}-{v[(i + 1) % k]} and {v[j]}-{v[(j + 1) % k]})"
                )
    area = sum(v[i][0] * v[(i + 1) % k][1] - v[(i + 1) % k][0] * v[i][1] for i in range(k))
    if abs(area) <= 1e-9 * max(1.0, max(abs(c) for p in v for c in p)) ** 2:
        return "a polygon must have a non-zero area (its vertices are collinear)"
    return None


__all__ = [
    "ZoneGeometry",
    "ZoneShape",
    "contains",
    "nearest_boundary",
    "polygon_problem",
    "segment_entry",
    "signed_distance",
]
