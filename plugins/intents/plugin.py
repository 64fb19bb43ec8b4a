"""``IntentsPlugin``: declares the intents of a domain file, for a workstation without speech.

What is said has one owner, the domain file's ``intents:`` (the speech domain,
``plugins/speech/domain/cubes.yaml``): each intent and its cube ``operation``.  The speech
plugin declares the intents of the domain it understands; a workstation without a
microphone, driven by scenarios that publish intents (WS1), names the same file here, so
that ``rosa-engine check`` holds its behaviours and scenarios to what speech can produce
(and to the commands other plugins declare, such as the cube logic's ``put_back``)::

    plugins:
      - use: intents
        config: {domain: ../plugins/speech/domain/cubes.yaml}

Only the names and operations are read; the templates are the speech plugin's to check.
"""

from __future__ import annotations

from typing import Any

from rosa.engine import hookimpl
from rosa.engine.contracts import IntentSpec
from rosa.engine.errors import PluginError
from rosa.engine.yamlfile import read_yaml


class IntentsPlugin:
    def __init__(self) -> None:
        self.intents: dict[str, IntentSpec] = {}

    @hookimpl
    def rosa_config_schema(self) -> dict:
        return {"type": "object", "additionalProperties": False, "required": ["domain"],
                "properties": {"domain": {"type": "string", "minLength": 1,
                                          "description": "the domain file whose intents: to declare"}}}

    @hookimpl
    def rosa_configure(self, config: dict, context: Any) -> None:
        path = context.path(config["domain"])
        if not path.is_file():
            raise PluginError(f"config.domain: domain file not found: {path}")
        data = read_yaml(path)
        intents = data.get("intents") if isinstance(data, dict) else None
        if not isinstance(intents, dict) or not all(isinstance(v, dict) for v in intents.values()):
            raise PluginError(f"config.domain: {path} has no 'intents:' mapping of intent specs")
        self.intents = {name: IntentSpec.of(spec.get("operation"))
                        for name, spec in intents.items()}

    @hookimpl
    def rosa_intents(self) -> dict[str, IntentSpec]:
        return dict(self.intents)
