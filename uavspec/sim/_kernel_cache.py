"""Where numba keeps the compiled kernels: a folder named by the kernels' sources.

numba's on-disk cache (``cache=True``) checks only the file that defines a function: a kernel
that calls or inlines a kernel of another module, or reads a module constant of another
module (an index of a parameter vector, a table code), is loaded stale from the cache after
that other module is edited, and computes with the old code. So the cache of this package
lives in a folder named by a digest of every module that defines a kernel and of every
uavspec module those import (transitively): an edit to any of them starts a fresh folder,
and switching back to an older checkout finds its own folder again.
"""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]
"""The uavspec package folder (its modules are what the digest reads)."""

_IMPORT = re.compile(
    rb"^[ \t]*from[ \t]+(uavspec(?:\.\w+)*)[ \t]+import[ \t]+(\([^)]*\)|[^\n]*)", re.M
)
_DEFINES_KERNEL = b"@njit"


def _module_files(package: Path, module: str, names: bytes) -> list[Path]:
    """The files of ``module`` (``uavspec.a.b``) and of those of ``names`` that are modules."""
    base = package.joinpath(*module.split(".")[1:])
    files = [p for p in (base.with_suffix(".py"), base / "__init__.py") if p.is_file()]
    for name in re.findall(rb"\w+", names):
        sub = base / f"{name.decode()}.py"
        if sub.is_file():
            files.append(sub)
    return files


def kernel_sources(package: Path = PACKAGE) -> list[Path]:
    """Every module of ``package`` that defines a kernel, and every module of the package
    that those import, transitively; sorted."""
    pending = [p for p in package.rglob("*.py") if _DEFINES_KERNEL in p.read_bytes()]
    seen: set[Path] = set()
    while pending:
        path = pending.pop()
        if path in seen:
            continue
        seen.add(path)
        for module, names in _IMPORT.findall(path.read_bytes()):
            pending += _module_files(package, module.decode(), names)
    return sorted(seen)


def kernel_key(package: Path = PACKAGE) -> str:
    """A digest (16 hex digits) of the paths and contents of :func:`kernel_sources`."""
    digest = hashlib.blake2b(digest_size=8)
    for path in kernel_sources(package):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()


def cache_dir(user_dir: str | None, package: Path = PACKAGE) -> str:
    """The folder for numba's cache: ``kernels-<key>`` under ``user_dir`` (numba's
    ``NUMBA_CACHE_DIR``, when set) or under the package's ``__pycache__``."""
    root = user_dir or os.fspath(package / "__pycache__")
    return os.path.join(root, f"kernels-{kernel_key(package)}")


__all__ = ["cache_dir", "kernel_key", "kernel_sources"]
