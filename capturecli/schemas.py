"""JSON Schemas of the tool's input files, generated from the pydantic models (committed in schemas/)."""

from __future__ import annotations

import json
from pathlib import Path

from pydantic import BaseModel

from capturecli.errors import BadInput
from capturecli.fileio import write_text_atomic
from capturecli.robot.description import RobotDescription
from capturecli.scenario import Scenario
from capturecli.sweep.model import Sweep

SCHEMAS: dict[str, type[BaseModel]] = {"scenario.schema.json": Scenario, "sweep.schema.json": Sweep,
                                      "robot.schema.json": RobotDescription}


def schema_text(model: type[BaseModel]) -> str:
    """The model's JSON Schema as stable, pretty JSON text (ends with a newline)."""
    schema = model.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return json.dumps(schema, indent=2, sort_keys=True) + "\n"


def write_schemas(directory: Path) -> list[Path]:
    """Write every schema into `directory`; returns the paths written."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise BadInput(f"{directory}: cannot create the schema directory ({e.strerror}).") from None
    out = []
    for name, model in SCHEMAS.items():
        p = directory / name
        write_text_atomic(p, schema_text(model))
        out.append(p)
    return out


def stale_schemas(directory: Path) -> list[Path]:
    """The schema files in `directory` that are missing or differ from the models."""
    return [directory / n for n, m in SCHEMAS.items()
            if not (directory / n).is_file() or (directory / n).read_text() != schema_text(m)]
