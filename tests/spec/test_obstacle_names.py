"""Fixed obstacles have names that overrides address, and boxes a yaw."""

from __future__ import annotations

from pathlib import Path

import pytest
from pydantic import ValidationError

from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec
from uavspec.spec.scenario import BoxObstacle, CylinderObstacle

VALID = Path(__file__).parent / "valid" / "named_obstacles.yaml"


def test_overrides_address_obstacles_by_name() -> None:
    fixed = load_spec(VALID).scenario.obstacles.fixed
    assert [o.name for o in fixed] == ["wall_left", "wall_right", "mast", None]
    left, right, mast, ball = fixed
    assert isinstance(left, BoxObstacle) and isinstance(right, BoxObstacle)
    assert left.center == (3.0, 6.0, 3.0) and left.yaw_deg == 30.0
    assert right.yaw_deg == -15.0
    assert isinstance(mast, CylinderObstacle) and mast.position == (-6.0, 2.0)
    assert ball.kind == "sphere" and ball.name is None


def test_box_yaw_defaults_to_axis_aligned() -> None:
    box = BoxObstacle(center=(0, 0, 1), size=(1, 2, 3))
    assert box.yaw_deg == 0.0 and box.name is None


@pytest.mark.parametrize("name", ["1", "wall.left", "", "a b"])
def test_names_that_an_override_path_could_not_address_are_refused(name: str) -> None:
    with pytest.raises(ValidationError, match="pattern"):
        BoxObstacle(name=name, center=(0, 0, 1), size=(1, 1, 1))


def test_schema_documents_name_and_yaw() -> None:
    box = Spec.model_json_schema()["$defs"]["BoxObstacle"]["properties"]
    assert "overrides can address it" in box["name"]["description"]
    assert "Rotation about the vertical axis" in box["yaw_deg"]["description"]
