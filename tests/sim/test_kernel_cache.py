"""The kernels' cache folder is named by their sources, and by the modules they import."""

from __future__ import annotations

from pathlib import Path

import pytest

from uavspec.sim import _jit
from uavspec.sim._kernel_cache import cache_dir, kernel_key, kernel_sources


def _package(root: Path) -> Path:
    package = root / "uavspec"
    (package / "sim").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "sim" / "__init__.py").write_text("")
    (package / "sim" / "_step_kernel.py").write_text(
        "from uavspec.sim import _tables\nfrom uavspec.sim.codes import (\n    CODE,\n)\n\n"
        "@njit()\ndef step(x):\n    return x + CODE\n"
    )
    (package / "sim" / "_tables.py").write_text("TABLE = 1\n")
    (package / "sim" / "codes.py").write_text("from uavspec.sim.deep import DEEP\nCODE = 2\n")
    (package / "sim" / "deep.py").write_text("DEEP = 3\n")
    (package / "sim" / "report.py").write_text("TEXT = 'no kernel reads this'\n")
    return package


def test_the_sources_are_the_kernels_and_what_they_import(tmp_path: Path) -> None:
    package = _package(tmp_path)
    names = [p.relative_to(package).as_posix() for p in kernel_sources(package)]
    assert names == ["sim/__init__.py", "sim/_step_kernel.py", "sim/_tables.py", "sim/codes.py",
                     "sim/deep.py"]  # fmt: skip


@pytest.mark.parametrize("edited", ["_step_kernel.py", "_tables.py", "codes.py", "deep.py"])
def test_an_edit_to_a_kernel_or_what_it_reads_changes_the_key(tmp_path: Path, edited: str) -> None:
    package = _package(tmp_path)
    before = kernel_key(package)
    path = package / "sim" / edited
    path.write_text(path.read_text() + "# edited\n")
    assert kernel_key(package) != before


def test_an_edit_elsewhere_keeps_the_key(tmp_path: Path) -> None:
    package = _package(tmp_path)
    before = kernel_key(package)
    (package / "sim" / "report.py").write_text("TEXT = 'edited'\n")
    assert kernel_key(package) == before


def test_the_folder_is_under_numbas_cache_dir_when_one_is_set(tmp_path: Path) -> None:
    package = _package(tmp_path)
    key = kernel_key(package)
    assert cache_dir(None, package) == str(package / "__pycache__" / f"kernels-{key}")
    assert cache_dir("/elsewhere", package) == f"/elsewhere/kernels-{key}"


@pytest.mark.skipif(not _jit.HAVE_NUMBA, reason="numba is not installed")
def test_the_package_kernels_cache_there_and_numbas_setting_is_restored() -> None:
    import numba

    from uavspec.sim._events_kernel import first_events

    folder = _jit._kernel_cache()
    assert first_events._cache._cache_path.startswith(folder)
    assert folder != numba.config.CACHE_DIR  # set only while a kernel is decorated
