"""Commands as the dialogue builds them: an intent's CubeAction form, filled in step by step.

A *command* is a plain dict the behaviours keep on the blackboard (``pending``)::

    {"op": "pick_place", "source": {letter, color, position}, "destination": {...},
     "relation": None | "on" | "next_to", "relative_to": {letter, color} | None,
     "confidence": 0.9, "text": "put the black A there", "end": 4.2}

These functions only read and copy commands; the YAML decides when to call them.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

from rosa.engine.messages import IN_GRIPPER, SPOT, WITH_USER

SLOTS = ("source", "destination")
EMPTY = {"letter": None, "color": None, "position": None}


def _cube(value: Any) -> dict:
    out = dict(EMPTY)
    if isinstance(value, dict):
        out.update({k: value.get(k) for k in EMPTY if k in value})
    pos = out["position"]
    if isinstance(pos, (list, tuple)):
        out["position"] = [float(v) for v in pos]
    return out


def command_from(intent: Any, end: float | None = None,
                 vocabulary: Mapping[str, Any] | None = None) -> dict | None:
    """The command an Intent asks for, or None if it is not a command."""
    if not is_cube_op(intent, vocabulary):
        return None
    e = dict(intent.entities or {})
    return {"op": intent.name, "source": _cube(e.get("source")),
            "destination": _cube(e.get("destination")), "relation": e.get("relation"),
            "relative_to": e.get("relative_to"), "confidence": float(intent.confidence),
            "text": intent.text, "speaker": intent.speaker,
            "end": float(end if end is not None else intent.timestamp)}


def is_cube_op(intent: Any, vocabulary: Mapping[str, Any] | None = None) -> bool:
    """Whether ``intent`` is a command: the vocabulary (``rosa_intents``) says so, for a cube
    operation (the speech domain) or "put everything back" (the cube logic); an intent it does not
    name (or with no vocabulary loaded) is one if it carries a source or a destination."""
    if intent is None:
        return False
    spec = (vocabulary or {}).get(intent.name)
    if spec is not None:
        return bool(spec.command)
    entities = getattr(intent, "entities", None) or {}
    return "source" in entities or "destination" in entities


def needs_spot(cmd: dict | None, slot: str) -> bool:
    return bool(cmd) and cmd[slot]["position"] == SPOT


def unspecified(cmd: dict | None, slot: str) -> bool:
    return bool(cmd) and all(v is None for v in cmd[slot].values())


def fill(cmd: dict, slot: str, cell: Any, level: float = 0) -> dict:
    """A copy of ``cmd`` whose ``slot`` points at grid position ``cell`` (level 0: as it is)."""
    out = copy.deepcopy(cmd)
    out[slot]["position"] = [float(cell[0]), float(cell[1]), float(level)]
    return out


def put(cmd: dict, slot: str, position: Any) -> dict:
    """A copy of ``cmd`` with ``slot``'s position set to ``position`` (e.g. the gripper)."""
    out = copy.deepcopy(cmd)
    out[slot]["position"] = list(position) if position is not None else None
    return out


def answer(cmd: dict, slot: str, intent: Any) -> dict:
    """Merge a spoken answer ("the black one", "on the B") into ``slot`` of ``cmd``."""
    out = copy.deepcopy(cmd)
    e = dict(getattr(intent, "entities", None) or {})
    said = _cube(e.get(slot)) if slot in e else _cube(e.get("source") or e.get("destination"))
    for key, value in said.items():
        if value is not None and value != SPOT:
            out[slot][key] = value
    if slot == "destination" and e.get("relation"):
        out["relation"], out["relative_to"] = e.get("relation"), e.get("relative_to")
    return out


def low_confidence(cmd: dict | None, threshold: float) -> bool:
    return bool(cmd) and cmd["confidence"] < threshold


def cube_action(cmd: dict) -> dict:
    """The CubeAction message fields for ``cmd`` (relation 'on': on top of the named cube)."""
    dest = dict(cmd["destination"])
    if cmd.get("relation") == "on" and cmd.get("relative_to"):
        rel = cmd["relative_to"]
        dest = {"letter": rel.get("letter"), "color": rel.get("color"), "position": None}
    return {"source": dict(cmd["source"]), "destination": dest}


def _name(cube: dict) -> str:
    words = [w for w in (cube.get("color"), cube.get("letter")) if w]
    return " ".join(words) if words else "cube"


def describe(cmd: dict | None) -> str:
    """What the command will do, in words, for a confirmation question."""
    if not cmd:
        return "nothing"
    src, dst = cmd["source"], cmd["destination"]
    what = "the cube I hold" if src["position"] == list(IN_GRIPPER) else f"the {_name(src)}"
    if src["position"] == list(WITH_USER):
        what = "the cube you hold"
    if dst["position"] == list(WITH_USER):
        return f"give you {what}"
    if cmd.get("relation") == "on" and cmd.get("relative_to"):
        return f"put {what} on the {_name(cmd['relative_to'])}"
    if dst["position"] == list(IN_GRIPPER):
        return f"pick up {what}"
    pos = dst["position"]
    where = f"at ({pos[0]:g}, {pos[1]:g})" if isinstance(pos, list) else "there"
    if dst.get("letter") or dst.get("color"):
        where = f"on the {_name(dst)}"
    return f"put {what} {where}"


def which(refusal: Any) -> str:
    """The question for an ambiguous source: 'Which cube — the black A or the white A?'; cubes
    of the same letter and colour are told apart by where they are: 'Which one — the black O
    at (4, 6) or at (12, 6)?'"""
    cands = list(getattr(refusal, "candidates", ()) or ())
    if len(cands) < 2:
        return "Which cube do you mean? Point at it or tell me its colour and letter."
    names = [f"the {c.color} {c.letter}" for c in cands]
    if len(set(names)) == 1:
        places = [_where(c.position) for c in cands]
        return f"Which one — {names[0]} " + ", ".join(places[:-1]) + " or " + places[-1] + "?"
    names = [f"{n} {_where(c.position)}" if names.count(n) > 1 else n for n, c in zip(names, cands)]
    return "Which cube — " + ", ".join(names[:-1]) + " or " + names[-1] + "?"


def _where(pos: Any) -> str:
    """Where a candidate cube is, in the cube logic's words."""
    x, y, z = pos
    if (x, y, z) == IN_GRIPPER:
        return "in the gripper"
    if (x, y, z) == WITH_USER:
        return "with you"
    return f"at ({x:g}, {y:g})" + (f" on level {z:g}" if z > 1 else "")


def slot_of(refusal: Any) -> str:
    """Which slot a refusal asks the user to fill again."""
    kind = getattr(refusal, "kind", "")
    if kind == "missing_destination" or (kind == "unresolved_spot" and "put it" in refusal.reason):
        return "destination"
    return "source"
