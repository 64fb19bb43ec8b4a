"""The domain file's template language: parse, sample tagged sentences, write JSGF.

A template is a JSGF-like string: ``word``, ``(a | b)``, ``[optional]``, ``<rule>``,
``<role:rule>`` (the slots inside belong to that cube role) and ``{slot}``.  A sampled sentence
is a list of ``(word, tag)``: the tag is ``role.entity`` for a slot's words (``source.letter``,
``destination.spot``) and ``""`` for the rest.  The same parsed templates become the speech
recogniser's grammar, so the two can never disagree.

An alternative, or an item of a list of templates, rule alternatives or slot phrases, may
begin with a JSGF weight, ``/0.3/``: how often a weighted sample picks it against the others
(1 when left out).  Weights change how often a wording is generated, never what is accepted.
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass
from typing import Any

Node = tuple  # ("seq", [..]) ("alt", [..]) ("alt", [..], weights) ("opt", n) ("word", w)
#               ("ref", name, role) ("slot", name)
Tagged = list[tuple[str, str]]

_TOKEN = re.compile(r"\s*(/[^/\s]*/|<[^<>\s]+>|\{[^{}\s]+\}|[()\[\]|]|[^\s()\[\]|<>{}/]+)")
ROLES = ("source", "destination", "relative")


class TemplateError(ValueError):
    """A template that cannot be parsed; the message says what and where in the string."""


def parse(text: str) -> Node:
    """Parse one template string into a tree of nodes."""
    tokens: list[str] = []
    pos = 0
    text = text.strip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or not m.group(1):
            raise TemplateError(f"unexpected character {text[pos]!r} at position {pos} in {text!r}")
        tokens.append(m.group(1))
        pos = m.end()
    node, i = _alternatives(tokens, 0, text)
    if i != len(tokens):
        raise TemplateError(f"unbalanced {tokens[i]!r} in {text!r}")
    return node


def _alternatives(tokens: list[str], i: int, text: str) -> tuple[Node, int]:
    options, weights = [], []
    while True:
        weight, i = _weight(tokens, i, text)
        seq, i = _sequence(tokens, i, text)
        options.append(seq)
        weights.append(weight)
        if i >= len(tokens) or tokens[i] != "|":
            break
        i += 1
    if any(w != 1.0 for w in weights):     # a lone weighted item: an alternative of one
        return ("alt", options, tuple(weights)), i
    return (options[0] if len(options) == 1 else ("alt", options)), i


def _weight(tokens: list[str], i: int, text: str) -> tuple[float, int]:
    if i >= len(tokens) or not tokens[i].startswith("/"):
        return 1.0, i
    try:
        weight = float(tokens[i][1:-1])
    except ValueError:
        weight = -1.0
    if not weight > 0 or weight == float("inf"):
        raise TemplateError(f"the weight {tokens[i]} is not a positive number in {text!r}")
    return weight, i + 1


def alt_weights(node: Node) -> tuple[float, ...]:
    """The weights of an alternative's options: 1 each unless the template gave them."""
    return node[2] if len(node) > 2 else (1.0,) * len(node[1])


def weight(node: Node) -> float:
    """The weight a list item (a template, a rule alternative, a slot phrase) was given."""
    return alt_weights(node)[0] if node[0] == "alt" and len(node[1]) == 1 else 1.0


def pick(nodes: list[Node], rng: random.Random, weights: tuple[float, ...] | None = None,
         weighted: bool = True) -> Node:
    """One of ``nodes``, by ``weights``, or by the items' own (:func:`weight`); all alike
    when not ``weighted``."""
    if weights is None:
        weights = tuple(weight(n) if weighted else 1.0 for n in nodes)
    if all(w == 1.0 for w in weights):      # the same draws as without weights
        return rng.choice(nodes)
    return rng.choices(nodes, weights)[0]


def _sequence(tokens: list[str], i: int, text: str) -> tuple[Node, int]:
    items: list[Node] = []
    while i < len(tokens) and tokens[i] not in ("|", ")", "]"):
        tok = tokens[i]
        if tok.startswith("/"):
            raise TemplateError(f"a weight {tok} must begin an alternative, in {text!r}")
        if tok in ("(", "["):
            inner, i = _alternatives(tokens, i + 1, text)
            close = ")" if tok == "(" else "]"
            if i >= len(tokens) or tokens[i] != close:
                raise TemplateError(f"missing {close!r} in {text!r}")
            items.append(inner if tok == "(" else ("opt", inner))
            i += 1
        elif tok.startswith("<"):
            role, _, name = tok[1:-1].rpartition(":")
            if role and role not in ROLES:
                raise TemplateError(f"unknown role {role!r} in {tok} (expected one of "
                                    f"{', '.join(ROLES)}) in {text!r}")
            items.append(("ref", name, role))
            i += 1
        elif tok.startswith("{"):
            items.append(("slot", tok[1:-1]))
            i += 1
        else:
            items.append(("word", tok))
            i += 1
    if not items:
        raise TemplateError(f"an empty alternative in {text!r}")
    return (items[0] if len(items) == 1 else ("seq", items)), i


def names(node: Node, kind: str) -> set[str]:
    """The rule (``kind="ref"``) or slot (``"slot"``) names a template uses."""
    out: set[str] = set()
    if node[0] == kind:
        out.add(node[1])
    if node[0] in ("seq", "alt"):
        for child in node[1]:
            out |= names(child, kind)
    elif node[0] == "opt":
        out |= names(node[1], kind)
    return out


@dataclass
class Grammar:
    """Parsed rules and slots of a domain, able to sample and to write JSGF."""

    rules: dict[str, list[Node]]               # rule name -> alternatives
    slots: dict[str, dict[str, list[Node]]]    # slot -> {value: phrases}
    entity: dict[str, str]                     # slot -> tag suffix: letter, color, spot, ...

    def sample(self, node: Node, rng: random.Random, role: str = "", weighted: bool = True) -> Tagged:
        """One tagged sentence of the node; ``weighted``: by the alternatives' weights, else
        each alternative as often as the others."""
        kind = node[0]
        if kind == "word":
            return [(node[1], "")]
        if kind == "seq":
            return [t for child in node[1] for t in self.sample(child, rng, role, weighted)]
        if kind == "alt":
            if len(node[1]) == 1:           # a lone weighted item: its list drew it already
                return self.sample(node[1][0], rng, role, weighted)
            weights = alt_weights(node) if weighted else (1.0,) * len(node[1])
            return self.sample(pick(node[1], rng, weights), rng, role, weighted)
        if kind == "opt":
            return self.sample(node[1], rng, role, weighted) if rng.random() < 0.5 else []
        if kind == "ref":
            rule = pick(self.rules[node[1]], rng, weighted=weighted)
            return self.sample(rule, rng, node[2] or role, weighted)
        values = self.slots[node[1]]
        value = rng.choice(sorted(values))
        words = self.sample(pick(values[value], rng, weighted=weighted), rng, role, weighted)
        suffix = self.entity[node[1]]
        tag = f"{role}.{suffix}" if role else ""
        if suffix == "letter":        # the recogniser writes a letter as one capital
            return [(value, tag)]
        return [(w, t or tag) for w, t in words]   # a slot inside keeps its own tag

    def jsgf(self, node: Node) -> str:
        kind = node[0]
        if kind == "word":
            return node[1]
        if kind == "seq":
            return " ".join(self.jsgf(c) for c in node[1])
        if kind == "alt":
            return "(" + " | ".join(("" if w == 1.0 else f"/{w:g}/ ") + self.jsgf(c)
                                    for c, w in zip(node[1], alt_weights(node))) + ")"
        if kind == "opt":
            return "[" + self.jsgf(node[1]) + "]"
        if kind == "ref":
            return f"<r_{node[1]}>"
        return f"<s_{node[1]}>"

    def phrases(self, slot: str) -> list[Node]:
        """Every phrase of a slot, whatever value it gives."""
        return [p for ps in self.slots[slot].values() for p in ps]

    def ends(self, node: Node, words: list[str], i: int, memo: dict) -> set[int]:
        """Where a sentence of the node that begins at ``words[i]`` can end (indices after its
        last word); ``"<L>"`` in ``words`` is any letter.  ``memo`` is shared by all the
        calls for one list of words."""
        key = (id(node), i)
        if key in memo:
            return memo[key]
        kind = node[0]
        out: set[int] = set()
        if kind == "word":
            if i < len(words) and words[i] == node[1]:
                out = {i + 1}
        elif kind == "seq":
            out = {i}
            for child in node[1]:
                out = set().union(*(self.ends(child, words, j, memo) for j in out))
                if not out:
                    break
        elif kind == "opt":
            out = {i} | self.ends(node[1], words, i, memo)
        else:
            if kind == "alt":
                alts = node[1]
            elif kind == "ref":
                alts = self.rules[node[1]]
            elif self.entity[node[1]] == "letter":
                alts = [("word", "<L>")]
            else:
                alts = self.phrases(node[1])
            for child in alts:
                out |= self.ends(child, words, i, memo)
        memo[key] = out
        return out

    def derive(self, node: Node, words: list[str], i: int, j: int, role: str, memo: dict) -> list[str] | None:
        """The tags of ``words[i:j]`` as one sentence of the node makes them (as
        :meth:`sample` tags them), or None if it cannot make them; the first way found wins.
        ``memo`` is shared with :meth:`ends` for one list of words."""
        key = ("d", id(node), i, j, role)
        if key in memo:
            return memo[key]
        kind = node[0]
        out: list[str] | None = None
        if kind == "word":
            out = [""] if j == i + 1 and words[i] == node[1] else None
        elif kind == "seq":
            out = self._derive_seq(node[1], 0, words, i, j, role, memo)
        elif kind == "opt":
            out = [] if i == j else self.derive(node[1], words, i, j, role, memo)
        elif kind in ("alt", "ref"):
            alts, inner = (node[1], role) if kind == "alt" else (self.rules[node[1]], node[2] or role)
            for child in alts:
                if j in self.ends(child, words, i, memo):
                    out = self.derive(child, words, i, j, inner, memo)
                    if out is not None:
                        break
        else:
            suffix = self.entity[node[1]]
            tag = f"{role}.{suffix}" if role else ""
            if suffix == "letter":
                out = [tag] if j == i + 1 and words[i] == "<L>" else None
            else:
                for child in self.phrases(node[1]):
                    if j in self.ends(child, words, i, memo):
                        inner = self.derive(child, words, i, j, role, memo)
                        if inner is not None:
                            out = [t or tag for t in inner]
                            break
        memo[key] = out
        return out

    def _derive_seq(self, children: list[Node], k: int, words: list[str], i: int, j: int, role: str,
                    memo: dict) -> list[str] | None:
        if k == len(children):
            return [] if i == j else None
        for m in sorted(self.ends(children[k], words, i, memo)):
            if m > j:
                break
            rest = self._derive_seq(children, k + 1, words, m, j, role, memo)
            if rest is not None:
                head = self.derive(children[k], words, i, m, role, memo)
                if head is not None:
                    return head + rest
        return None

    def jsgf_rules(self, letters: list[str]) -> list[str]:
        out = []
        for name, alts in sorted(self.rules.items()):
            out.append(f"<r_{name}> = " + " | ".join(self.jsgf(a) for a in alts) + ";")
        for name, values in sorted(self.slots.items()):
            if self.entity[name] == "letter":
                body = " | ".join(letters)
            else:
                body = " | ".join(self.jsgf(p) for v in sorted(values) for p in values[v])
            out.append(f"<s_{name}> = {body};")
        return out


def words_of(node: Node, grammar: Grammar, seen: set[str] | None = None) -> set[str]:
    """Every literal word a node can produce (letters excluded)."""
    seen = set() if seen is None else seen
    kind = node[0]
    if kind == "word":
        return {node[1]}
    if kind in ("seq", "alt"):
        return set().union(*(words_of(c, grammar, seen) for c in node[1]))
    if kind == "opt":
        return words_of(node[1], grammar, seen)
    key = f"{kind}:{node[1]}"
    if key in seen:
        return set()
    seen.add(key)
    if kind == "ref":
        return set().union(*(words_of(a, grammar, seen) for a in grammar.rules[node[1]]))
    if grammar.entity[node[1]] == "letter":
        return set()
    return set().union(*(words_of(p, grammar, seen) for p in grammar.phrases(node[1])))


def final_words(node: Node, grammar: Grammar) -> tuple[set[str], bool]:
    """The words a node can end with, and whether it can be empty; ``"<letter>"`` stands
    for any letter."""
    return _edge_words(node, grammar, last=True)


def first_words(node: Node, grammar: Grammar) -> tuple[set[str], bool]:
    """The words a node can begin with, and whether it can be empty (as :func:`final_words`)."""
    return _edge_words(node, grammar, last=False)


def _edge_words(node: Node, grammar: Grammar, last: bool) -> tuple[set[str], bool]:
    kind = node[0]
    if kind == "word":
        return {node[1]}, False
    if kind == "alt":
        words, empty = set(), False
        for c in node[1]:
            e, z = _edge_words(c, grammar, last)
            words, empty = words | e, empty or z
        return words, empty
    if kind == "opt":
        return _edge_words(node[1], grammar, last)[0], True
    if kind == "seq":
        words = set()
        for c in (reversed(node[1]) if last else node[1]):
            e, z = _edge_words(c, grammar, last)
            words |= e
            if not z:
                return words, False
        return words, True
    if kind == "ref":
        return _edge_words(("alt", grammar.rules[node[1]]), grammar, last)
    if grammar.entity[node[1]] == "letter":
        return {"<letter>"}, False
    return _edge_words(("alt", grammar.phrases(node[1])), grammar, last)


def words_before(node: Node, grammar: Grammar, word: str) -> set[str]:
    """The words that can come right before ``word`` in a sentence of the node
    (``"<letter>"``: any letter)."""
    kind = node[0]
    if kind == "seq":
        out: set[str] = set()
        for i, c in enumerate(node[1]):
            out |= words_before(c, grammar, word)
            if i and word in first_words(c, grammar)[0]:
                out |= final_words(("seq", node[1][:i]), grammar)[0]
        return out
    if kind == "alt":
        return set().union(*(words_before(c, grammar, word) for c in node[1]))
    if kind == "opt":
        return words_before(node[1], grammar, word)
    if kind == "ref":
        return words_before(("alt", grammar.rules[node[1]]), grammar, word)
    if kind == "word" or grammar.entity[node[1]] == "letter":
        return set()
    return words_before(("alt", grammar.phrases(node[1])), grammar, word)


def as_text(tagged: Any) -> str:
    return " ".join(w for w, _ in tagged)
