"""One registry type for every plugin point (dynamics, sensors, reward terms, algorithms).

A plugin is a single file that calls ``REGISTRY.register("kind")`` on its implementation.
Unknown names raise :class:`~uavspec.errors.UnknownKindError` with a did-you-mean hint.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

from uavspec.errors import UnknownKindError, did_you_mean

T = TypeVar("T")


class Registry(Generic[T]):
    """A name -> object mapping that rejects duplicates and suggests close names."""

    def __init__(self, what: str) -> None:
        self.what = what
        self._items: dict[str, T] = {}

    def register(self, name: str) -> Callable[[T], T]:
        """Decorator: ``@SENSORS.register("rays")``."""

        def add(item: T) -> T:
            if name in self._items:
                raise ValueError(f"{self.what} {name!r} is already registered")
            self._items[name] = item
            return item

        return add

    def get(self, name: str) -> T:
        try:
            return self._items[name]
        except KeyError:
            raise UnknownKindError(
                f"unknown {self.what} {name!r}{did_you_mean(name, self._items)}"
                f" (known: {', '.join(sorted(self._items))})"
            ) from None

    def names(self) -> list[str]:
        return sorted(self._items)

    def items(self) -> list[tuple[str, T]]:
        return sorted(self._items.items())

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self._items)
