"""A synthetic archive whose PB / DB rankings are known by hand (shared by the self-play tests).

=====  =====  ===========  =========
name   round  performance  k
=====  =====  ===========  =========
a      0      0.1          0.0
b      1      0.5          0.3
c      2      0.9          0.1
d      3      0.5          0.3        (ties b on both: later first, so d before b)
e      4      0.7          0.5
f      5      0.2          0.2
=====  =====  ===========  =========

By performance: c e d b f a; by diversity: e d b f c a.
"""

from __future__ import annotations

from uavspec.selfplay import Archive, ArchiveEntry

ROWS = [
    ("a", 0, 0.1, 0.0),
    ("b", 1, 0.5, 0.3),
    ("c", 2, 0.9, 0.1),
    ("d", 3, 0.5, 0.3),
    ("e", 4, 0.7, 0.5),
    ("f", 5, 0.2, 0.2),
]


def entry(name: str, rnd: int, perf: float, k: float) -> ArchiveEntry:
    return ArchiveEntry(name, rnd, 1000 * rnd, perf, k, f"archive/{name}.pt", "learned", None)


def synthetic_archive() -> Archive:
    return Archive([entry(*row) for row in ROWS])
