"""Typed errors. Every problem with user input is a :class:`SpecError` that knows where it is."""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """Return ``"; did you mean 'x'?"`` for the closest candidate, or an empty string."""
    matches = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f"; did you mean {matches[0]!r}?" if matches else ""


class UavspecError(Exception):
    """Base class of every error uavspec raises on purpose."""


class UnknownKindError(UavspecError, KeyError):
    """A registry was asked for a name it does not hold."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


@dataclass(frozen=True)
class Problem:
    """One located problem in a spec file: ``file:line:column: key.path: message``."""

    file: str
    line: int
    column: int
    key: str
    message: str

    def __str__(self) -> str:
        key = f"{self.key}: " if self.key else ""
        return f"{self.file}:{self.line}:{self.column}: {key}{self.message}"


class SpecError(UavspecError):
    """A spec is invalid; carries every problem found, each with file, line and key."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = problems
        super().__init__("\n".join(str(p) for p in problems))


class CompatibilityError(UavspecError):
    """A checkpoint, spec or stage does not fit another (observation or action spaces differ)."""


class DivergenceError(UavspecError):
    """Training diverged: a loss or statistic became NaN or infinite (the message says which)."""
