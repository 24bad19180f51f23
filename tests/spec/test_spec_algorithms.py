"""Algorithm entries: the JSON Schema documents every hyperparameter of every registered kind;
misspelt hyperparameters (entries, search blocks) get a did-you-mean and the list, once."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from uavspec.algos import ALGORITHM_CONFIGS
from uavspec.algos.registry import hyperparameter_names
from uavspec.cli import main
from uavspec.commands.schema import spec_schema
from uavspec.errors import SpecError
from uavspec.spec.loader import load_spec

HERE = Path(__file__).parent
TYPO = HERE / "broken" / "unknown_hyperparameter.yaml"
KINDS = ALGORITHM_CONFIGS.names()


@pytest.fixture(scope="module")
def schema() -> dict[str, Any]:
    return spec_schema()


def test_algorithm_entries_are_a_union_by_kind(schema: dict[str, Any]) -> None:
    items = schema["properties"]["algorithms"]["items"]
    entry = schema["$defs"][items["$ref"].rsplit("/", 1)[1]]
    assert entry["discriminator"]["propertyName"] == "kind"
    mapping = entry["discriminator"]["mapping"]
    assert sorted(mapping) == KINDS
    assert len(entry["oneOf"]) == len(KINDS)


@pytest.mark.parametrize("kind", KINDS)
def test_schema_has_every_field_of_each_algorithm_described(
    schema: dict[str, Any], kind: str
) -> None:
    ref = schema["$defs"]["AlgorithmSpec"]["discriminator"]["mapping"][kind]
    entry = schema["$defs"][ref.rsplit("/", 1)[1]]
    config = ALGORITHM_CONFIGS.get(kind)
    properties = entry["properties"]
    assert set(properties) == {*config.model_fields, "enabled"}
    assert entry["additionalProperties"] is False
    required = [n for n, f in config.model_fields.items() if f.is_required() and n != "kind"]
    assert entry["required"] == ["kind", *required]  # roles: a game's algorithm names them
    assert properties["kind"]["const"] == kind
    undocumented = [name for name, field in properties.items() if not field.get("description")]
    assert undocumented == []
    for name, field in config.model_fields.items():
        if not field.is_required() and field.default_factory is None and name != "kind":
            assert properties[name]["default"] == field.default, name


def test_search_blocks_offer_the_hyperparameter_names(schema: dict[str, Any]) -> None:
    search = schema["$defs"]["Stage"]["properties"]["search"]
    names = search["additionalProperties"]["propertyNames"]["enum"]
    for kind in KINDS:
        assert set(hyperparameter_names(ALGORITHM_CONFIGS.get(kind))) <= set(names)


def test_one_typo_is_one_problem_with_a_did_you_mean(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(TYPO)]) == 2
    _, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(
        f"{TYPO}:7:5: algorithms.0.lr: 'lr' is not a hyperparameter of ppo; "
        "did you mean 'learning_rate'? (ppo has: actor, anneal_lr, "
    )
    assert "learning_rate" in lines[0].split("(ppo has: ")[1]


def test_a_typo_in_a_search_block_names_the_algorithm_and_its_hyperparameters(
    tmp_path: Path,
) -> None:
    text = TYPO.read_text().replace("    lr: 0.001\n", "    num_envs: 4\n")
    text = text.replace("          learning_rate:", "          lr:", 1)
    spec = tmp_path / "s.yaml"
    spec.write_text(text.replace("bases/tiny.yaml", str(HERE / "broken" / "bases" / "tiny.yaml")))
    with pytest.raises(SpecError) as caught:
        load_spec(spec)
    [problem] = caught.value.problems
    assert (problem.line, problem.key) == (14, "curriculum.stages.0.search.ppo.lr")
    assert problem.message.startswith(
        "'lr' is not a hyperparameter of ppo; did you mean 'learning_rate'? (ppo has: "
    )


@pytest.mark.parametrize(
    ("kind", "typo", "meant"),
    [
        ("sac", "lr", "policy_lr"),
        ("ppo", "n_epochs", "update_epochs"),
        ("reinforce", "gama", "gamma"),
    ],
)
def test_aliases_and_close_names_are_suggested(
    tmp_path: Path, kind: str, typo: str, meant: str
) -> None:
    text = TYPO.read_text().replace("kind: ppo\n    lr: 0.001", f"kind: {kind}\n    {typo}: 1")
    text = text.replace("bases/tiny.yaml", str(HERE / "broken" / "bases" / "tiny.yaml"))
    text = text.split("curriculum:")[0]
    spec = tmp_path / "s.yaml"
    spec.write_text(text)
    with pytest.raises(SpecError) as caught:
        load_spec(spec)
    [problem] = caught.value.problems
    assert f"did you mean {meant!r}?" in problem.message


def test_an_invalid_entry_does_not_repeat_in_its_search_ranges(tmp_path: Path) -> None:
    text = TYPO.read_text().replace("    lr: 0.001\n", "    num_envs: 1\n    num_steps: 2\n")
    text = text.replace("kind: ppo\n", "kind: ppo\n    num_minibatches: 8\n", 1)
    text = text.replace("bases/tiny.yaml", str(HERE / "broken" / "bases" / "tiny.yaml"))
    spec = tmp_path / "s.yaml"
    spec.write_text(text)
    with pytest.raises(SpecError) as caught:
        load_spec(spec)
    [problem] = caught.value.problems
    assert problem.key == "algorithms.0"
    assert "num_minibatches must be <= num_envs * num_steps" in problem.message


def test_a_misspelt_kind_does_not_repeat_in_the_stages_labels(tmp_path: Path) -> None:
    text = TYPO.read_text().replace("kind: ppo\n    lr: 0.001", "kind: ppoo\n    num_envs: 4")
    text = text.replace("bases/tiny.yaml", str(HERE / "broken" / "bases" / "tiny.yaml"))
    spec = tmp_path / "s.yaml"
    spec.write_text(text)
    with pytest.raises(SpecError) as caught:
        load_spec(spec)
    [problem] = caught.value.problems
    assert problem.key == "algorithms.0.kind"
    assert "unknown algorithm kind 'ppoo'; did you mean 'ppo'?" in problem.message
