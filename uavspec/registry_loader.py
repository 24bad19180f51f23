"""Import every plugin module of a package, so that dropping a file in registers it."""

from __future__ import annotations

import importlib
import pkgutil

_INFRASTRUCTURE = {"base", "registry"}


def import_plugins(package_name: str, package_path: list[str]) -> None:
    """Import each non-private module of ``package_name`` (except ``base`` and ``registry``)."""
    for info in sorted(pkgutil.iter_modules(package_path), key=lambda m: m.name):
        if info.name.startswith("_") or info.name in _INFRASTRUCTURE:
            continue
        importlib.import_module(f"{package_name}.{info.name}")
