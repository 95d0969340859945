"""The shipped robot data is current and self-contained: the derived files are what the tools make now,
the robot schema is the model's, and nothing points outside the package."""

from __future__ import annotations

import importlib.util
import json
import tomllib
import xml.etree.ElementTree as ET
from types import ModuleType

import pytest

from capturecli.data import data_dir
from capturecli.robot.description import RobotDescription
from capturecli.schemas import SCHEMAS, schema_text, stale_schemas
from tests.helpers import ROOT

ROBOTS = data_dir("robots")


def _tool(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_robot_schema_is_current() -> None:
    assert SCHEMAS["robot.schema.json"] is RobotDescription
    assert stale_schemas(ROOT / "schemas") == []
    schema = json.loads((ROOT / "schemas" / "robot.schema.json").read_text())
    assert schema == json.loads(schema_text(RobotDescription))
    assert schema["$defs"]["Arm"]["properties"]["joints"]["maxItems"] == 16


def test_ur5_pair_model_file_is_what_the_tool_writes() -> None:
    assert (ROBOTS / "ur5_pair" / "dual_ur5.xml").read_text() == _tool("derive_ur5_pair").ur5_pair_mjcf()


def test_ur10_pair_model_file_is_what_the_tool_writes() -> None:
    assert (ROBOTS / "ur10_pair" / "dual_ur10.xml").read_text() == _tool("derive_ur10_pair").ur10_pair_mjcf()


def test_valkyrie_model_file_is_what_the_tool_writes() -> None:
    tool = _tool("derive_valkyrie")
    if not (tool.DEFAULT_SOURCE / "robots" / tool.URDF_NAME).is_file():
        pytest.skip(f"the Valkyrie source data is not here ({tool.DEFAULT_SOURCE})")
    text, fitted = tool.derive(tool.DEFAULT_SOURCE)
    assert (ROBOTS / "valkyrie" / "valkyrie.urdf").read_text() == text and fitted == 55


def test_valkyrie_ships_no_mesh_and_names_its_source() -> None:
    root = ET.parse(ROBOTS / "valkyrie" / "valkyrie.urdf").getroot()
    assert not list(root.iter("mesh")) and not list(root.iter("visual"))
    assert len(list(root.iter("box"))) >= 55
    source = (ROBOTS / "valkyrie" / "SOURCE.md").read_text()
    assert "NASA" in source and "gkjohnson/nasa-urdf-robots" in source and "val_description" in source


def test_fitted_box_holds_every_vertex() -> None:
    """The box fit on a closed form: a regular grid filling a tilted cuboid gives back that cuboid (its
    principal axes are the cuboid's), which is tighter than the box along the frame's axes."""
    import numpy as np

    tool = _tool("derive_valkyrie")
    axes = [np.linspace(-h, h, 5) for h in (0.1, 0.03, 0.01)]
    pts = np.array(np.meshgrid(*axes)).reshape(3, -1).T
    R = tool._rotation_from_rpy(np.array([0.3, -0.5, 1.1]))
    centre, R_box, size = tool.fit_box(pts @ R.T + [0.2, 0.0, -0.1])
    np.testing.assert_allclose(sorted(size), [0.02, 0.06, 0.2], atol=1e-9)
    np.testing.assert_allclose(centre, [0.2, 0.0, -0.1], atol=1e-9)
    local = (pts @ R.T + [0.2, 0.0, -0.1] - centre) @ R_box
    assert np.all(np.abs(local) <= size / 2 + 1e-12)


def test_the_robot_data_is_package_data() -> None:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    globs = config["tool"]["setuptools"]["package-data"]["capturecli.data"]
    shipped = {p.relative_to(ROBOTS.parent) for p in ROBOTS.rglob("*") if p.is_file()}
    covered = {p.relative_to(ROBOTS.parent) for g in globs for p in ROBOTS.parent.glob(g) if p.is_file()}
    assert shipped and shipped <= covered
    for robot in ROBOTS.glob("*.yaml"):
        text = robot.read_text()
        assert "../" not in text and "/work/" not in text, robot
