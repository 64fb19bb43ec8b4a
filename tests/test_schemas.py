"""The written JSON Schemas are valid, and every shipped YAML file satisfies them."""

from __future__ import annotations

import jsonschema
import pytest
from helpers import REPO
from rosa.engine.schemas import all_schemas
from rosa.engine.yamlfile import read_yaml

KIND_OF = {"workstations": "workstation", "scenarios": "scenario"}


def shipped():
    for folder in ("workstations", "scenarios", "behaviours"):
        for path in sorted((REPO / folder).glob("*.yaml")):
            data = read_yaml(path)
            kind = KIND_OF.get(folder) or ("statechart" if "statechart" in data else "tree")
            yield pytest.param(path, kind, id=f"{folder}/{path.name}")


@pytest.mark.parametrize("kind", ["workstation", "statechart", "tree", "scenario"])
def test_schema_is_valid_json_schema(kind):
    jsonschema.Draft202012Validator.check_schema(all_schemas()[kind])


@pytest.mark.parametrize("path,kind", list(shipped()))
def test_shipped_file_satisfies_its_schema(path, kind):
    jsonschema.Draft202012Validator(all_schemas()[kind]).validate(read_yaml(path))
