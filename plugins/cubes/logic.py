"""Cube logic (paper 5.3.3): from a CubeAction to RobotActions, or a refusal with a reason.

A ``CubeMessage`` may give any combination of letter, colour, position and id.  The source is
matched against the scene; the destination is the gripper (pick, take), the user (give),
a grid position (place), or a cube to stand on ("on top of the B").  Simple actions use the
gripper as source or destination; complex ones chain two through it: pick-place,
take-place and pick-give (take-give changes nothing and is refused as such).

Level 0 in a position means "whatever level is right there": the top cube for a source,
the resting level for a destination.  Every refusal is a :class:`Refusal` with a
machine-readable ``kind`` and a sentence the dialogue can say.  Two cubes of the same letter
and colour (two black O) are told apart by where they are: "the black O" is then ambiguous,
and the refusal names both places.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from rosa.engine.messages import IN_GRIPPER, SPOT, WITH_USER, CubeAction, CubeMessage, RobotAction

from ..scene.layout import MAX_LEVEL
from .scene import CubeScene, Key, Pos, on_table, where


@dataclass(frozen=True)
class Refusal:
    kind: str            # no_match | ambiguous | contradictory | unresolved_spot | ...
    reason: str          # a sentence for the user
    candidates: tuple[Key, ...] = ()


@dataclass
class Plan:
    actions: list[RobotAction]
    text: str
    moves: list[tuple[Key, Pos, Pos]] = field(default_factory=list)


class Refused(Exception):
    def __init__(self, refusal: Refusal):
        super().__init__(refusal.reason)
        self.refusal = refusal


def _refuse(kind: str, reason: str, candidates: tuple[Key, ...] = ()) -> None:
    raise Refused(Refusal(kind, reason, candidates))


def _describe(scene: CubeScene, keys: list[Key], said: CubeMessage | None = None) -> str:
    """'black A at (4, 8) and white A at (6, 2)', leaving out what ``said`` already names:
    the letter and colour when it names both (two black O: 'at (4, 6) and at (12, 6)')."""
    def part(k: Key) -> str:
        letter, color = scene.kinds[k]
        if said is None or said.letter is None:
            return f"{scene.name(k)} {where(scene.cubes[k])}"
        return f"{color} {where(scene.cubes[k])}" if said.color is None else where(scene.cubes[k])
    parts = [part(k) for k in keys]
    return ", ".join(parts[:-1]) + " and " + parts[-1] if len(parts) > 1 else parts[0]


def _what(msg: CubeMessage) -> str:
    words = [w for w in (msg.color, f"cube {msg.letter}" if msg.letter else "cube") if w]
    return " ".join(words)


def _filter(scene: CubeScene, msg: CubeMessage, keys: list[Key]) -> list[Key]:
    return [k for k in keys if (msg.letter is None or scene.kinds[k][0] == msg.letter)
            and (msg.color is None or scene.kinds[k][1] == msg.color)
            and (msg.id is None or k == msg.id)]


def _interchangeable(scene: CubeScene, keys: list[Key]) -> bool:
    """Cubes no one could tell apart: the same letter and colour in the same place (two black
    O both with the user): any of them will do."""
    return len({(scene.kinds[k], scene.cubes[k]) for k in keys}) == 1


def resolve_source(scene: CubeScene, msg: CubeMessage) -> Key:
    """The one cube a partial source message means, or a refusal saying why not."""
    pos = msg.position
    if pos == SPOT:
        _refuse("unresolved_spot", "Please point at the cube you mean.")
    if msg.is_empty:
        _refuse("missing_source", "Which cube do you mean?")
    if pos is None:
        keys = _filter(scene, msg, scene.sorted(scene.cubes))
        if not keys:
            _refuse("no_match", f"There is no {_what(msg)}.")
        if len(keys) > 1 and not _interchangeable(scene, keys):
            label = f"cubes {msg.letter}" if msg.letter else "cubes"
            label = f"{msg.color} {label}" if msg.color else label
            _refuse("ambiguous", f"There are {len(keys)} {label}: {_describe(scene, keys, msg)}.",
                    tuple(keys))
        return keys[0]
    if pos == IN_GRIPPER:
        held = scene.in_gripper()
        if held is None:
            _refuse("gripper_empty", "The gripper is empty.")
        return _check_contradiction(scene, msg, [held], "in the gripper")
    if pos == WITH_USER:
        keys = _filter(scene, msg, scene.with_user())
        if not keys:
            _refuse("no_match", f"You have no {_what(msg)}." if scene.with_user()
                    else "You have no cube.")
        if len(keys) > 1 and not _interchangeable(scene, keys):
            _refuse("ambiguous", f"You have {len(keys)} cubes: {_describe(scene, keys)}. Which one?",
                    tuple(keys))
        return keys[0]
    x, y, z = pos
    covering = scene.covering(x, y)
    if z > 0:
        covering = [k for k in covering if scene.cubes[k][2] == z]
    if not covering:
        _refuse("no_match", f"There is no cube at ({x:g}, {y:g}).")
    top = scene.cubes[covering[0]][2]
    candidates = [k for k in covering if scene.cubes[k][2] == top]
    if len(candidates) > 1:
        exact = [k for k in candidates if scene.cubes[k][:2] == (x, y)]
        if len(exact) != 1:
            _refuse("ambiguous", f"Do you mean {_describe(scene, candidates)}?", tuple(candidates))
        candidates = exact
    return _check_contradiction(scene, msg, candidates, f"at ({x:g}, {y:g})")


def _check_contradiction(scene: CubeScene, msg: CubeMessage, keys: list[Key], place: str) -> Key:
    key = keys[0]
    if _filter(scene, msg, [key]):
        return key
    _refuse("contradictory", f"The cube {place} is the {scene.name(key)}, not {_article(msg)}.",
            (key,))
    return key


def _article(msg: CubeMessage) -> str:
    what = _what(msg)
    return ("an " if what[0] in "aeiouAEIOU" else "a ") + what


def resolve_destination(scene: CubeScene, msg: CubeMessage, moving: Key) -> Pos:
    """Where the moving cube should go: the gripper, the user, or a checked grid position."""
    pos = msg.position
    if pos == SPOT:
        _refuse("unresolved_spot", "Please point at where I should put it.")
    if pos == IN_GRIPPER or pos == WITH_USER:
        return pos
    if pos is None:
        if msg.letter is None and msg.color is None:
            _refuse("missing_destination", "Where should I put it?")
        base = resolve_source(scene, msg)            # "on top of the B"
        if base == moving:
            _refuse("self", "A cube cannot go on top of itself.")
        if not on_table(scene.cubes[base]):
            _refuse("not_on_table", f"The {scene.name(base)} is {where(scene.cubes[base])}, "
                                    "not on the table.")
        bx, by, bz = scene.cubes[base]
        pos = (bx, by, bz + 1)
        if scene.on_top_of(base):
            _refuse("occupied", f"Something already lies on the {scene.name(base)}: "
                                f"the {_describe(scene, scene.on_top_of(base))}.")
    x, y, z = pos
    return check_target(scene, (x, y, z), moving)


def check_target(scene: CubeScene, pos: Pos, moving: Key) -> Pos:
    """A grid target for ``moving``: on the table, free, and standing (paper 5.3.3)."""
    x, y, z = pos
    grid = scene.grid
    if not grid.contains(x, y):
        _refuse("off_table", f"({x:g}, {y:g}) is not on the table.")
    if x != int(x) or y != int(y):
        _refuse("off_grid", f"({x:g}, {y:g}) is not a grid position.")
    rest = scene.resting_level(x, y, exclude=moving)
    if z <= 0:
        z = rest
    if z > MAX_LEVEL:
        _refuse("too_high", f"That would be level {z:g}; I stack at most {MAX_LEVEL} high.")
    blocking = scene.overlaps(x, y, z, exclude=moving)
    if blocking:
        _refuse("occupied", f"The place at ({x:g}, {y:g}) is taken by the {scene.name(blocking[0])}.",
                tuple(blocking))
    if z > rest:
        _refuse("floating", f"Level {z:g} at ({x:g}, {y:g}) would float: nothing holds it up there.")
    if z < rest:
        above = [k for k in scene.covering(x, y, exclude=moving) if scene.cubes[k][2] >= z]
        _refuse("occupied", f"The place at ({x:g}, {y:g}) is covered by the "
                            f"{scene.name(above[0]) if above else 'cubes there'}.", tuple(above))
    if not scene.supports(x, y, z, exclude=moving):
        _refuse("unsupported", f"A cube at ({x:g}, {y:g}) on level {z:g} would overhang: it can go "
                               "directly on one cube or across two neighbours.")
    return (x, y, z)


def _free_to_lift(scene: CubeScene, key: Key) -> None:
    if on_table(scene.cubes[key]):
        above = scene.on_top_of(key)
        if above:
            _refuse("covered", f"The {_describe(scene, above)} lies on the {scene.name(key)}; "
                               "I have to move it first.", tuple(above))


def plan(scene: CubeScene, action: CubeAction) -> Plan:
    """Turn ``action`` into robot actions against ``scene`` (not changed); raise Refused."""
    key = resolve_source(scene, action.source)
    start = scene.cubes[key]
    held = scene.in_gripper()
    if held is not None and held != key:
        _refuse("gripper_full", f"I am holding the {scene.name(held)}; tell me where to put it first.",
                (held,))
    _free_to_lift(scene, key)
    dest = resolve_destination(scene, action.destination, key)
    letter, color = scene.kinds[key]
    cube = lambda pos: CubeMessage(letter=letter, color=color, position=pos, id=key)  # noqa: E731
    steps: list[RobotAction] = []
    if start == dest:
        _refuse("no_op", f"The {scene.name(key)} is already {where(dest)}.")
    if start == WITH_USER and dest == WITH_USER:
        _refuse("no_op", "Take and give: the cube stays with you.")
    if start == WITH_USER:
        steps.append(RobotAction(mode="take", cube=cube(IN_GRIPPER)))
    elif on_table(start):
        steps.append(RobotAction(mode="pick", position=start, cube=cube(IN_GRIPPER)))
    if dest == WITH_USER:
        steps.append(RobotAction(mode="give", cube=cube(WITH_USER)))
    elif dest != IN_GRIPPER:
        steps.append(RobotAction(mode="place", position=dest, cube=cube(dest)))
    kinds = "-".join(s.mode for s in steps)
    return Plan(steps, f"{kinds} the {scene.name(key)} {where(dest)}", [(key, start, dest)])


def apply_plan(scene: CubeScene, p: Plan) -> None:
    for step in p.actions:
        scene.apply(step)


def homes(scene: CubeScene) -> dict[Key, Pos]:
    """Where "put everything back" takes each cube: where it began, except that cubes of the
    same letter and colour share their homes (no one can tell them apart), so a cube already
    on a twin's home stays there and the twin takes the home left free."""
    out = dict(scene.initial)
    groups: dict[tuple[str, str], list[Key]] = {}
    for k in scene.sorted(scene.initial):
        groups.setdefault(scene.kinds[k], []).append(k)
    for keys in (g for g in groups.values() if len(g) > 1):
        free = [scene.initial[k] for k in keys]
        settled = {k: scene.cubes[k] for k in keys if scene.cubes[k] in free}
        free = [p for p in free if p not in settled.values()]
        for k in (k for k in keys if k not in settled):
            settled[k] = scene.initial[k] if scene.initial[k] in free else free[0]
            free.remove(settled[k])
        out.update(settled)
    return out


def put_everything_back(scene: CubeScene) -> Plan:
    """Move every cube to its initial position (:func:`homes`) in an order that keeps stacks
    standing."""
    work = scene.copy()
    home = homes(scene)
    actions: list[RobotAction] = []
    moves: list[tuple[Key, Pos, Pos]] = []

    def do(key: Key, target: Pos) -> None:
        letter, color = work.kinds[key]
        p = plan(work, CubeAction(source=CubeMessage(letter=letter, color=color, id=key),
                                  destination=CubeMessage(position=target)))
        apply_plan(work, p)
        actions.extend(p.actions)
        moves.extend(p.moves)

    for _ in range(4 * len(work.cubes) + 4):
        todo = sorted((k for k, p in work.cubes.items() if p != home.get(k, p)),
                      key=lambda k: (work.in_gripper() != k, home[k][2], work.order(k)))
        if not todo:
            break
        for key in todo:
            try:
                do(key, home[key])
                break
            except Refused:
                continue
        else:
            # Nothing can go home yet: park a cube that is in the way somewhere free.
            if not _park_one(work, todo, do):
                raise Refused(Refusal("stuck", "I cannot put everything back: the cubes block "
                                               "each other and there is no free place."))
    return Plan(actions, f"put back {len(moves)} cubes", moves)


def _park_one(work: CubeScene, todo: list[Key], do) -> bool:
    grid = work.grid
    span = grid.span
    spots = [(x, y, 1) for y in range(span, grid.rows - span + 1, span)
             for x in range(span, grid.columns - span + 1, span)]
    reserved = set(work.initial.values())
    for key in todo:
        for spot in spots:
            if any(abs(spot[0] - r[0]) < span and abs(spot[1] - r[1]) < span
                   for r in reserved if on_table(r)):
                continue
            try:
                do(key, spot)
                return True
            except Refused:
                continue
    return False
