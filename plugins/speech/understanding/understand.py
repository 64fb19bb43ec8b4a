"""From a transcript to an intent with the paper's CubeAction entities (5.7.4).

The intent model scores the domain's intents; the scores of the cube intents that share an
operation are added up, so the operation (pick, place, pick_place, ...) is decided first.
The tag model marks each word as a source, destination or relative letter, colour, "spot" or
"gripper".  A sentence the domain file's templates make (``Domain.accepts``) is understood as
they say: its intent is one of theirs, and its tags are theirs (``Domain.tags``); the models
decide only what the templates leave open, and everything about other sentences.  The
entities are assembled from the tags, the operation's implicit sides are filled in (picking
ends in the gripper, giving with the user), and the intent's name follows from the operation
and which sides are pointed at, so name and entities always agree.

Entities of a cube command::

    {"source": {"letter": "A", "color": "black", "position": None},
     "destination": {"letter": None, "color": None, "position": "spot"}}

``position`` is None, "spot" (where the user points), [0, 0, -1] (the gripper) or [0, 0, 99]
(the user's hand).  "On top of the B" puts the B into the destination (the cube logic reads a
destination with a letter as "on that cube"); "next to the white A" adds ``"relation":
"next_to"`` and ``"relative_to": {"letter": "A", "color": "white"}`` with no destination
position (the interaction picks the free cell).  An empty source in place or give ("give me
the block") is the paper's ambiguous case: the held cube or the one pointed at.  Words tagged
as a letter that name none are listed under ``"unknown"``.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml
from rosa.engine.messages import IN_GRIPPER, SPOT, WITH_USER

from ..domain import Domain
from .features import OOV, sentence_features, shape, token_features, tokens
from .softmax import SoftmaxModel

UNKNOWN = "unknown"
LETTERS_FILE = Path(__file__).with_name("letters.yaml")
_STRICTLY_BEFORE_LETTER: list[str] = yaml.safe_load(LETTERS_FILE.read_text(encoding="utf-8"))["before_letter"]
_RECENT = 64                     # texts whose results are kept
_SIDE_POSITION = {"gripper": list(IN_GRIPPER), "user": list(WITH_USER)}
_POINTING = {(False, False): "none", (True, False): "source", (False, True): "destination",
             (True, True): "both"}


def empty_cube() -> dict[str, Any]:
    return {"letter": None, "color": None, "position": None}


@dataclass(frozen=True)
class Understood:
    name: str
    confidence: float
    entities: dict[str, Any] = field(default_factory=dict)
    text: str = ""
    said: bool = False                  # a sentence the domain file's templates make


class Understanding:
    """The NLU of one domain: ``understand(text) -> Understood``."""

    def __init__(self, domain: Domain, intents: SoftmaxModel, tags: SoftmaxModel,
                 min_confidence: float = 0.45) -> None:
        self.domain = domain
        self.intents = intents
        self.tags = tags
        self.min_confidence = min_confidence
        self.recent: dict[str, Understood] = {}    # the pipeline asks again at each pause
        self.group = {n: (s.operation or n) for n, s in domain.intents.items()}
        self.variants = {(s.operation, s.pointing): n for n, s in domain.intents.items() if s.operation}
        self.letter_of = {w: x for x, ws in domain.letter_names.items() for w in ws}
        self.known = domain.vocabulary() | set(self.letter_of)
        self.colors = {}
        for slot, values in domain.grammar.slots.items():
            if domain.grammar.entity[slot] == slot:
                for value, phrases in values.items():
                    for p in phrases:
                        if p[0] == "word":
                            self.colors[p[1]] = value
        # typed text writes letters in lower case too ("the white e"): such a word is a
        # letter after a word that comes before letters in the templates; one that is also
        # a word of the domain ("a", "i") only after a word of ``letters.yaml`` or a colour
        self.before_letter = domain.words_before("<letter>")
        self.words = domain.vocabulary()
        self.strictly_before_letter = set(_STRICTLY_BEFORE_LETTER) | set(self.colors)

    def __call__(self, text: str) -> Understood:
        u = self.recent.pop(text, None)          # put back last: the least recently used go first
        if u is None:
            if len(self.recent) >= _RECENT:
                del self.recent[next(iter(self.recent))]
            u = self.understand(text)
        self.recent[text] = u
        return replace(u, entities=copy.deepcopy(u.entities))    # the caller's own to change

    def letters_named(self, words: list[str]) -> list[str]:
        """``words`` with each lower-case letter that names a cube's letter as a capital."""
        out = list(words)
        for i in range(1, len(out)):
            w = out[i]
            if len(w) == 1 and w.isalpha() and w.islower() and \
                    out[i - 1] in (self.strictly_before_letter if w in self.words else self.before_letter):
                out[i] = w.upper()
        return out

    def understand(self, text: str) -> Understood:
        words = self.letters_named(tokens(text))
        if not words:
            return Understood(UNKNOWN, 0.0, {}, text)
        p = self.intents.probabilities(sentence_features(self.shapes(words)))
        groups: dict[str, float] = {}
        for label, prob in zip(self.intents.labels, p):
            g = self.group.get(label, label)
            groups[g] = groups.get(g, 0.0) + float(prob)
        shaped = [shape(w) for w in words]
        memo: dict = {}
        accepted = self.domain.accepts(shaped, memo)
        said = {self.group[k] for k in accepted}
        tags = None
        if said:                 # a sentence of the domain file: its intent and its tags
            best = max(said, key=groups.__getitem__)
            total = sum(groups[g] for g in said)
            conf = groups[best] / total if total > 0 else 1.0
            prob = dict(zip(self.intents.labels, p))
            tags = self.domain.tags(max((k for k in accepted if self.group[k] == best),
                                        key=lambda k: prob.get(k, 0.0)), shaped, memo)
        else:
            best = max(groups, key=groups.__getitem__)
            conf = groups[best]
        if best == UNKNOWN or conf < self.min_confidence:
            known = max((v for k, v in groups.items() if k != UNKNOWN), default=0.0)
            return Understood(UNKNOWN, round(min(known, 1 - groups.get(UNKNOWN, 0.0)), 3), {}, text)
        if best not in self.domain.operations:
            return Understood(best, round(conf, 3), {}, text, bool(said))
        entities = self.entities(words, best, tags)
        return Understood(self.pointed(best, entities), round(conf, 3), entities, text, bool(said))

    def pointed(self, operation: str, entities: dict[str, Any]) -> str:
        """The intent of ``operation`` with the sides pointed at ("spot"); a side the operation
        cannot point at ("put the block here": what it places is in the gripper) loses its
        spot, so that name and entities agree."""
        spots = [r for r in ("source", "destination") if entities[r]["position"] == SPOT]
        for drop in ([], *([r] for r in spots), spots):    # drop as few as will do
            kept = tuple(r in spots and r not in drop for r in ("source", "destination"))
            name = self.variants.get((operation, _POINTING[kept]))
            if name is not None:
                for r in drop:
                    entities[r]["position"] = None
                return name
        return operation

    def shapes(self, words: list[str]) -> list[str]:
        """The words as the models see them: a word the domain never uses is ``<oov>``."""
        return [w if w in self.known or (len(w) == 1 and w.isupper()) else OOV for w in words]

    def tag(self, words: list[str]) -> list[str]:
        probs = self.tags.predict_many(token_features(self.shapes(words)))
        return [self.tags.labels[i] for i in probs.argmax(axis=1)]

    def entities(self, words: list[str], operation: str, tags: list[str] | None = None) -> dict[str, Any]:
        """The CubeAction entities of ``words`` (tagged by the model unless ``tags`` are given)."""
        cubes = {"source": empty_cube(), "destination": empty_cube(),
                 "relative": {"letter": None, "color": None}}
        unknown = []
        for word, tag in zip(words, tags if tags is not None else self.tag(words)):
            if not tag:
                continue
            role, _, what = tag.partition(".")
            cube = cubes[role]
            if what == "letter":
                letter = word.upper() if len(word) == 1 else self.letter_of.get(word)
                if letter is None or not ("A" <= letter <= "Z"):
                    unknown.append(word)
                elif cube["letter"] is None:
                    cube["letter"] = letter
            elif what == "color":
                if word in self.colors and cube["color"] is None:
                    cube["color"] = self.colors[word]
            elif role != "relative":
                cube["position"] = SPOT if what == "spot" else list(IN_GRIPPER)
        for role in ("source", "destination"):   # a letter names the cube: "that A" needs no pointing
            if cubes[role]["letter"] and cubes[role]["position"] == SPOT:
                cubes[role]["position"] = None
        sides = self.domain.operations[operation]
        for role in ("source", "destination"):
            side = sides[role]
            if side in ("user",) or (side == "gripper" and role == "destination"):
                cubes[role] = {"letter": None, "color": None, "position": _SIDE_POSITION[side]}
        out: dict[str, Any] = {"source": cubes["source"], "destination": cubes["destination"]}
        relative = cubes["relative"]
        if relative["letter"] or relative["color"]:
            out["relation"] = "next_to"
            out["relative_to"] = relative
        if unknown:
            out["unknown"] = unknown
        return out
