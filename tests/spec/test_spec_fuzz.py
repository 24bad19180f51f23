"""Mutation fuzzing of the committed specs: bad input is a located ``SpecError`` or it works.

Each mutant is one committed spec (``specs/**/*.yaml``, copied with its bases to a temporary
folder) with one line changed: deleted, duplicated, re-indented, or one scalar replaced by a
value of another type, a huge, negative or non-finite number. Every mutant either loads and its
env resets and steps, or raises :class:`SpecError` whose problems name a file of the tree and a
line (and a key, whenever the mutant is still valid YAML). Anything else fails with the mutant.
"""

from __future__ import annotations

import re
import shutil
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
import pytest
import yaml

from uavspec.envs.factory import make_env
from uavspec.envs.parallel import UavParallelEnv
from uavspec.errors import SpecError
from uavspec.spec._game_checks import is_game
from uavspec.spec.loader import load_spec, load_spec_data

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "specs"
MUTANTS_PER_SPEC = 30
STEPS = 3
_NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d+)?([eE][-+]?\d+)?(?![\w.])")
_SCALAR = re.compile(r"(:\s+|\[\s*|,\s*)([A-Za-z_][\w.]*|-?\d[\w.+-]*)")

Mutation = Callable[[list[str], int, np.random.Generator], list[str] | None]


def _delete(lines: list[str], i: int, rng: np.random.Generator) -> list[str] | None:
    return lines[:i] + lines[i + 1 :]


def _duplicate(lines: list[str], i: int, rng: np.random.Generator) -> list[str] | None:
    return lines[: i + 1] + lines[i:]


def _reindent(lines: list[str], i: int, rng: np.random.Generator) -> list[str] | None:
    line = lines[i]
    if line.startswith("  ") and rng.random() < 0.5:
        return [*lines[:i], line[2:], *lines[i + 1 :]]
    return [*lines[:i], "  " + line, *lines[i + 1 :]]


def _replace_number(values: list[str]) -> Mutation:
    def mutate(lines: list[str], i: int, rng: np.random.Generator) -> list[str] | None:
        found = list(_NUMBER.finditer(lines[i]))
        if not found:
            return None
        match = found[int(rng.integers(len(found)))]
        number = match.group(0)
        value = str(rng.choice(values)).replace(
            "NEG", number[1:] if number[0] == "-" else "-" + number
        )
        line = lines[i][: match.start()] + value + lines[i][match.end() :]
        return [*lines[:i], line, *lines[i + 1 :]]

    return mutate


def _other_type(lines: list[str], i: int, rng: np.random.Generator) -> list[str] | None:
    found = list(_SCALAR.finditer(lines[i].split(" #")[0]))
    if not found:
        return None
    match = found[int(rng.integers(len(found)))]
    value = str(rng.choice(["abc", "[1, 2]", "{a: 1}", "true", "null", "'7'", "3"]))
    line = lines[i][: match.start(2)] + value + lines[i][match.end(2) :]
    return [*lines[:i], line, *lines[i + 1 :]]


MUTATIONS: dict[str, Mutation] = {
    "delete": _delete,
    "duplicate": _duplicate,
    "reindent": _reindent,
    "other_type": _other_type,
    "huge": _replace_number(["1.0e+308", "1e300", "99999999999999999999"]),
    "negative": _replace_number(["NEG", "-1", "-1.0e+9"]),
    "non_finite": _replace_number([".nan", ".inf", "-.inf"]),
}


def _content_lines(lines: list[str]) -> list[int]:
    return [i for i, line in enumerate(lines) if line.strip() and not line.lstrip().startswith("#")]


def mutants(path: Path, n: int, seed: int) -> list[tuple[str, int, list[str]]]:
    """``n`` (mutation, line index, mutated lines) of the spec at ``path``, from ``seed``."""
    lines = path.read_text(encoding="utf-8").splitlines(keepends=False)
    candidates = _content_lines(lines)
    rng = np.random.default_rng(seed)
    names = sorted(MUTATIONS)
    found: list[tuple[str, int, list[str]]] = []
    for _ in range(20 * n):
        if len(found) == n or not candidates:
            break
        name = names[int(rng.integers(len(names)))]
        applicable = [i for i in candidates if MUTATIONS[name](lines, i, rng) is not None]
        if not applicable:
            continue
        i = applicable[int(rng.integers(len(applicable)))]
        mutated = MUTATIONS[name](lines, i, rng)
        if mutated is not None and mutated != lines:
            found.append((name, i, mutated))
    return found


def _committed_specs() -> list[Path]:
    """The scenario specs (the fleet game's, without a scenario, have their own loader)."""
    return sorted(p for p in SPECS.rglob("*.yaml") if "scenario" in load_spec_data(p)[0])


def _is_yaml(text: str) -> bool:
    try:
        yaml.safe_load(text)
    except yaml.YAMLError:
        return False
    return True


def _run_mutant(spec_path: Path, tree: Path, text: str) -> str | None:
    """None if the mutant behaves; otherwise what went wrong."""
    try:
        spec = load_spec(spec_path)
    except SpecError as error:
        files = {str(p) for p in tree.rglob("*.yaml")}
        for problem in error.problems:
            if problem.file not in files or problem.line < 1:
                return f"problem without a file and line of the tree: {problem}"
            if not problem.key and _is_yaml(text):
                return f"problem without a key in valid YAML: {problem}"
        return None
    except Exception:
        return f"load_spec raised outside SpecError:\n{traceback.format_exc()}"
    try:
        if is_game(spec):
            _play_game(spec)
            return None
        env = make_env(spec, seed=0)
        env.reset(seed=0)
        env.action_space.seed(0)
        for _ in range(STEPS):
            _, _, terminated, truncated, _ = env.step(env.action_space.sample())
            if terminated or truncated:
                env.reset()
        env.close()
    except Exception:
        return f"a spec that loads fails in its env:\n{traceback.format_exc()}"
    return None


def _play_game(spec: Any) -> None:
    """A few steps of random actions in one game of a spec of several agents."""
    game = UavParallelEnv(spec, seed=0)
    game.reset(seed=0)
    rng = np.random.default_rng(0)
    for a in game.possible_agents:
        game.action_space(a).seed(0)  # a tuple action (goal_choice) samples from its space
    for _ in range(STEPS):
        if not game.agents:
            game.reset()
        actions = {
            a: rng.uniform(-1, 1, space.shape)
            if isinstance(space := game.action_space(a), gymnasium.spaces.Box)
            else space.sample()
            for a in game.agents
        }
        game.step(actions)
    game.close()


def _ids() -> list[str]:
    return [str(p.relative_to(SPECS)) for p in _committed_specs()]


@pytest.mark.parametrize("relative", _ids())
def test_every_mutant_loads_and_steps_or_is_a_located_spec_error(
    relative: str, tmp_path: Path
) -> None:
    tree = tmp_path / "specs"
    shutil.copytree(SPECS, tree)
    target = tree / relative
    original = target.read_text(encoding="utf-8")
    seed = sum(relative.encode())  # fixed per file, independent of the test order
    failures = []
    for name, i, lines in mutants(SPECS / relative, MUTANTS_PER_SPEC, seed):
        text = "\n".join(lines) + "\n"
        target.write_text(text, encoding="utf-8")
        failure = _run_mutant(target, tree, text)
        if failure is not None:
            shown = lines[i] if name != "delete" and i < len(lines) else "(deleted)"
            failures.append(f"{relative} line {i + 1} ({name}): {shown!r}\n{failure}")
    target.write_text(original, encoding="utf-8")
    assert not failures, "\n\n".join(failures)


def test_mutants_are_seeded_and_each_changes_the_file() -> None:
    path = SPECS / "quickstart.yaml"
    first, again = mutants(path, 10, 3), mutants(path, 10, 3)
    assert first == again
    assert len(first) == 10
    original = path.read_text(encoding="utf-8").splitlines()
    assert all(lines != original for _, _, lines in first)
    assert len({name for name, _, _ in mutants(path, 60, 4)}) == len(MUTATIONS)
