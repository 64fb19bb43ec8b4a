"""A speech domain file: intents, templates, slots and synonyms (``domain/*.yaml``).

:func:`load_domain` checks the file in two stages, as every RoSA file is checked: its shape
against :data:`SCHEMA`, then its meaning (every rule, slot, operation and role resolves, and
every template parses); each error names the file, the line and the YAML path.
"""

from __future__ import annotations

import hashlib
import random
import string
from dataclasses import dataclass, field
from pathlib import Path

from rosa.engine.errors import ConfigError, Where
from rosa.engine.schema import Validator, suggest
from rosa.engine.yamlfile import line_of, read_yaml

from .templates import (
    Grammar,
    Node,
    Tagged,
    TemplateError,
    final_words,
    first_words,
    names,
    parse,
    pick,
    words_before,
    words_of,
)

DOMAIN_DIR = Path(__file__).resolve().parent
DEFAULT_DOMAIN = DOMAIN_DIR / "cubes.yaml"
LETTERS = list(string.ascii_uppercase)
POSITIONS = ("spot", "gripper", "user")
POINTING = ("none", "source", "destination", "both")
SIDES = ("table", "gripper", "user")

_STRINGS = {"type": "array", "items": {"type": "string", "minLength": 1}}
_PHRASES = {"anyOf": [_STRINGS, {"type": "string"}]}
SCHEMA = {
    "type": "object", "additionalProperties": False,
    "required": ["domain", "slots", "rules", "intents"],
    "properties": {
        "domain": {"type": "string", "minLength": 1},
        "language": {"type": "string"},
        "slots": {"type": "object", "additionalProperties": {
            "type": "object", "additionalProperties": False,
            "properties": {"letters": {"const": True}, "position": {"enum": list(POSITIONS)},
                           "phrases": _STRINGS,
                           "values": {"type": "object", "additionalProperties": _STRINGS}}}},
        "letters": {"type": "object", "propertyNames": {"pattern": "^[A-Z]$"},
                    "additionalProperties": _STRINGS},
        "pronunciations": {"type": "object", "additionalProperties": _STRINGS},
        "rules": {"type": "object", "additionalProperties": _PHRASES},
        "operations": {"type": "object", "additionalProperties": {
            "type": "object", "additionalProperties": False, "required": ["source", "destination"],
            "properties": {"source": {"enum": list(SIDES)}, "destination": {"enum": list(SIDES)}}}},
        "intents": {"type": "object", "additionalProperties": {
            "type": "object", "additionalProperties": False, "required": ["templates"],
            "properties": {"operation": {"type": "string"}, "pointing": {"enum": list(POINTING)},
                           "unknown": {"type": "boolean"}, "templates": _STRINGS}}},
        "wake_phrases": _STRINGS,
    },
}


@dataclass
class IntentSpec:
    name: str
    templates: list[Node]
    operation: str | None = None          # a cube command's operation, else None
    pointing: str = "none"
    unknown: bool = False                 # out-of-domain examples: trains "unknown"


@dataclass
class Domain:
    name: str
    file: Path
    grammar: Grammar
    intents: dict[str, IntentSpec]
    operations: dict[str, dict[str, str]]
    letter_names: dict[str, list[str]]
    pronunciations: dict[str, list[str]]
    wake_phrases: list[str]
    digest: str = ""
    extra_words: set[str] = field(default_factory=set)
    _index: list | None = field(default=None, repr=False, compare=False)

    @property
    def commands(self) -> list[str]:
        """The cube operations' intent names (the 14 of the paper, 5.7.4)."""
        return [n for n, i in self.intents.items() if i.operation]

    def sample(self, intent: str, rng: random.Random, letters: list[str], weighted: bool = True) -> Tagged:
        """One sentence of ``intent``, its letter slots drawn from ``letters``; ``weighted``:
        its wordings as often as the domain file's weights say, else all alike."""
        self._letters(letters)
        template = pick(self.intents[intent].templates, rng, weighted=weighted)
        return self.grammar.sample(template, rng, "", weighted)

    def _letters(self, letters: list[str]) -> None:
        for name, entity in self.grammar.entity.items():
            if entity == "letter":
                self.grammar.slots[name] = {x: [("word", x)] for x in letters}

    def words(self, intent: str) -> set[str]:
        """The words the templates of ``intent`` can produce, letters aside."""
        out: set[str] = set()
        for t in self.intents[intent].templates:
            out |= words_of(t, self.grammar)
        return out

    def vocabulary(self) -> set[str]:
        """Every word the templates can produce, letters aside."""
        out: set[str] = set().union(*(self.words(k) for k in self.intents))
        for phrase in self.wake_phrases:
            out |= set(phrase.split())
        return out

    def final_words(self, intent: str | None = None) -> set[str]:
        """Every word a command of the domain, or of ``intent``, can end with (``"<letter>"``:
        any letter)."""
        out: set[str] = set()
        for spec in [self.intents[intent]] if intent else self.intents.values():
            if spec.unknown:
                continue
            for t in spec.templates:
                out |= final_words(t, self.grammar)[0]
        return out

    def words_before(self, word: str) -> set[str]:
        """Every word that can come right before ``word`` in a command or answer of the
        domain (``"<letter>"``: any letter)."""
        return set().union(*(words_before(t, self.grammar, word) for spec in self.intents.values()
                             if not spec.unknown for t in spec.templates))

    def tags(self, intent: str, words: list[str], memo: dict | None = None) -> list[str] | None:
        """The tags of this sentence as the templates of ``intent`` make it (``"<L>"``: any
        letter), or None if they cannot.  ``memo``: the one :meth:`accepts` was given for the
        same words, so that they are not parsed twice."""
        memo = {} if memo is None else memo
        for t in self.intents[intent].templates:
            if len(words) in self.grammar.ends(t, words, 0, memo):
                found = self.grammar.derive(t, words, 0, len(words), "", memo)
                return None if found is None else list(found)
        return None

    def accepts(self, words: list[str], memo: dict | None = None) -> set[str]:
        """The intents whose templates make exactly this sentence (``"<L>"``: any letter).
        ``memo`` keeps what was parsed, for :meth:`tags` of the same words."""
        if not words:
            return set()
        if self._index is None:       # per template: its words, first words and last words
            def ends(found: set[str]) -> set[str]:
                return {"<L>" if w == "<letter>" else w for w in found}
            self._index = [(k, t, words_of(t, self.grammar) | {"<L>"}, ends(first_words(t, self.grammar)[0]),
                            ends(final_words(t, self.grammar)[0]))
                           for k, spec in self.intents.items() if not spec.unknown for t in spec.templates]
        memo = {} if memo is None else memo
        have = set(words)
        out: set[str] = set()
        for name, t, vocabulary, first, last in self._index:
            if name not in out and words[0] in first and words[-1] in last and have <= vocabulary \
                    and len(words) in self.grammar.ends(t, words, 0, memo):
                out.add(name)
        return out

    def jsgf(self, letters: list[str], wake: str | None = None, unknown: bool = False) -> str:
        """A JSGF grammar of every sentence of the domain (optionally after ``wake``)."""
        self._letters(letters)
        lines = ["#JSGF V1.0;", f"grammar {self.name};"]
        alts = []
        for name, spec in self.intents.items():
            if spec.unknown and not unknown:
                continue
            lines.append(f"<i_{name}> = " + " | ".join(self.grammar.jsgf(t) for t in spec.templates) + ";")
            alts.append(f"<i_{name}>")
        head = f"[{wake}] " if wake else ""
        lines.insert(2, f"public <utterance> = {head}({' | '.join(alts)});")
        return "\n".join(lines + self.grammar.jsgf_rules(letters)) + "\n"


def _fail(where: Where, text: str) -> ConfigError:
    return ConfigError(where, text)


def load_domain(path: str | Path = DEFAULT_DOMAIN) -> Domain:
    """Read and check a domain file; raise ConfigError naming file, line and YAML path."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(Where(str(path)), "speech domain file not found")
    data = read_yaml(path)
    root = Where(str(path), getattr(data, "line", 1))
    Validator(SCHEMA).validate(data, root)

    def at(*keys: str | int) -> Where:
        where, node = root, data
        for k in keys:
            where = where.child(k, line_of(node, k, where.line))
            node = node[k]
        return where

    def parsed(text: str, *keys: str | int) -> Node:
        try:
            return parse(text)
        except TemplateError as exc:
            raise _fail(at(*keys), str(exc)) from None

    rules = {}
    for name, alts in data["rules"].items():
        alts = [alts] if isinstance(alts, str) else alts
        rules[name] = [parsed(a, "rules", name) for a in alts]
    slots: dict[str, dict[str, list[Node]]] = {}
    entity: dict[str, str] = {}
    for name, spec in data["slots"].items():
        if spec.get("letters"):
            slots[name], entity[name] = {x: [("word", x)] for x in LETTERS}, "letter"
        elif "position" in spec:
            slots[name] = {spec["position"]: [parsed(p, "slots", name, "phrases")
                                              for p in spec.get("phrases", [])]}
            entity[name] = spec["position"]
        elif "values" in spec:
            slots[name] = {v: [parsed(p, "slots", name, "values", v) for p in ps]
                           for v, ps in spec["values"].items()}
            entity[name] = name
        else:
            raise _fail(at("slots", name), "a slot needs `letters: true`, `values` or `position`")
    grammar = Grammar(rules, slots, entity)
    operations = {k: dict(v) for k, v in (data.get("operations") or {}).items()}
    intents: dict[str, IntentSpec] = {}
    for name, spec in data["intents"].items():
        op = spec.get("operation")
        if op is not None and op not in operations:
            raise _fail(at("intents", name, "operation"), f"unknown operation '{op}'"
                        f"{suggest(op, sorted(operations))}; expected one of: {', '.join(operations)}")
        templates = [parsed(t, "intents", name, "templates", i) for i, t in enumerate(spec["templates"])]
        intents[name] = IntentSpec(name, templates, op, spec.get("pointing", "none"),
                                   bool(spec.get("unknown", False)))
    for where_keys, node in _all_nodes(data, rules, intents):
        for ref in names(node, "ref"):
            if ref not in rules:
                raise _fail(at(*where_keys), f"unknown rule <{ref}>{suggest(ref, sorted(rules))}")
        for slot in names(node, "slot"):
            if slot not in slots:
                raise _fail(at(*where_keys), f"unknown slot {{{slot}}}{suggest(slot, sorted(slots))}")
    loop = _loop(rules)
    if loop:
        raise _fail(at("rules", loop[0]), f"rule <{loop[0]}> refers to itself: "
                    + " → ".join(f"<{r}>" for r in loop) + "; a rule may not be recursive")
    if "letter" not in entity.values():
        raise _fail(at("slots"), "the domain needs a slot with `letters: true`")
    letter_names = {k: list(v) for k, v in (data.get("letters") or {}).items()}
    return Domain(
        name=data["domain"], file=path, grammar=grammar, intents=intents, operations=operations,
        letter_names=letter_names,
        pronunciations={k: list(v) for k, v in (data.get("pronunciations") or {}).items()},
        wake_phrases=list(data.get("wake_phrases") or []),
        digest=hashlib.sha256(path.read_bytes()).hexdigest()[:16])


def _loop(rules: dict[str, list[Node]]) -> list[str]:
    """A chain of rules that leads back to its first one (``[a, b, a]``), or ``[]``: the
    walks over the templates (sampling, the words a command may end with) would not end."""
    refs = {k: sorted(set().union(*(names(a, "ref") for a in alts))) for k, alts in rules.items()}
    free: set[str] = set()                       # rules known to lead to no loop

    def walk(name: str, path: list[str]) -> list[str]:
        if name in path:
            return path[path.index(name):] + [name]
        if name in free:
            return []
        for ref in refs.get(name, ()):
            found = walk(ref, path + [name])
            if found:
                return found
        free.add(name)
        return []

    for name in refs:
        found = walk(name, [])
        if found:
            return found
    return []


def _all_nodes(data, rules, intents):
    for name, alts in rules.items():
        for a in alts:
            yield ("rules", name), a
    for name, spec in intents.items():
        for i, t in enumerate(spec.templates):
            yield ("intents", name, "templates", i), t
