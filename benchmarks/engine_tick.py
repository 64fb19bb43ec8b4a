"""What the engine costs per tick, next to bare py_trees, and how fast its parts are.

Run from the repository root::

    .venv/bin/python benchmarks/engine_tick.py              # about 30 s on 2 cores
    .venv/bin/python benchmarks/engine_tick.py --quick      # a few seconds, rougher figures
    .venv/bin/python benchmarks/engine_tick.py --markdown   # the table for benchmarks/RESULTS.md

Figures, all measured side by side in one run (each is the median of several repeats, after
a warm-up; the cyclic garbage collector is off inside timed sections, as ``timeit`` does):

1. ``Engine.tick()`` for workstations/ws1.yaml (with scenarios/demo.yaml's ``plugins:``
   override: an in-memory user store holding Alice, tutorial done) on a SimClock at 30 Hz,
   mean and p95 wall time, in two states, each with tracing off and with a
   :class:`Recorder` listening:
   (a) idle, with (non-attentive) attention messages arriving at 10 Hz;
   (b) signed in, ``signed_in.active.understood`` with the ``fusion`` tree RUNNING in the
       ``wait_until`` of "the place pointed at": an intent whose destination is "spot" and
       no selection yet; attentive messages at 10 Hz and Alice's face at 1 Hz, as in demo.yaml.
   The way there is demo.yaml replayed on the sim clock up to 2 s (Alice signed in, ready);
   then the bench cycles wake_word -> intent -> (timed wait, WAIT_TICKS ticks, less than the
   tree's ``spot_after`` window of 1.5 s) -> selection -> cube action sent -> executing
   (dry-run robot) -> ready -> (untimed, until that selection is older than ``spot_before``).
2. The ``fusion`` tree in state (b): the engine's ``TreeRunner.tick()`` (py_trees tick of
   the engine's nodes plus status-change tracing) against the same tree written by hand in
   bare py_trees (same composites and memory flags, leaves evaluating the same conditions
   as Python on a plain dict and calling the interaction plugin's functions directly),
   ticked with ``root.tick_once()``.  Timed in rounds of one 1000-tick block per side, in
   alternating order; the ratio is the median of the rounds' ratios.
3. A 30 Hz workstation as a share of one core: (costliest mean tick of 1 + the loop's own
   cost per tick, measured with the tick stubbed out) x 30 per second.  Next to it, the
   same measured: ws1 run in real time at 30 Hz (sleeping between ticks, as live) in states
   (a) and (b), the thread's CPU time over wall time.  A tick that follows a 33 ms sleep
   runs on cold caches and costs several times a tick in a tight loop.
4. Statechart events per second sent to the session chart: events that fire transitions
   (wake_word, intent 'pick_place' with a pointed destination, intent 'cancel', cycling
   signed_in.active ready -> listening -> understood -> ready) and events it ignores
   (a selection while ready, which no active state answers; attention whose guard is false).
5. Bus messages per second in process: publish + drain of Attention, one subscriber.

The exit status is 0 whatever the timings (a MISS is a figure, not an error); it is 1 only
when the engine did not reach the states the bench needs.
"""

from __future__ import annotations

import argparse
import dataclasses
import gc
import statistics
import sys
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from typing import Any

import py_trees
import report  # noqa: E402
from py_trees.common import Status
from report import command, machine, progress, revision, verdict  # noqa: E402
from rosa.engine.bus import Bus
from rosa.engine.clock import SimClock
from rosa.engine.loop import Engine
from rosa.engine.messages import Attention, Intent
from rosa.engine.scenario import Player, load_scenario, scenario_overrides
from rosa.engine.trace import Recorder
from rosa.engine.workstation import load_workstation
from rosa.plugins.interaction import fusion

ROOT = Path(__file__).resolve().parent.parent
WS1 = ROOT / "workstations" / "ws1.yaml"
DEMO = ROOT / "scenarios" / "demo.yaml"

TARGET_RATIO = 1.5       # engine tree tick / bare py_trees tick
TARGET_CPU = 2.0         # % of one core for a 30 Hz workstation
TARGET_BUS = 200_000     # messages per second
RATE = 30.0
ATTENTION_EVERY = 3      # ticks between attention messages: 10 Hz at 30 Hz
FACE_EVERY = 30          # ticks between face messages while signed in: 1 Hz, as in demo.yaml
WAIT_TICKS = 40          # timed ticks per wait (1.33 s < the tree's spot_after, 1.5 s)
SELECTION_STALE = 2.1    # s after a selection before the next intent (> spot_before, 2 s)
READY = "signed_in.active.ready"
TREE_BLOCK = 1000        # tree ticks per timed block in figure 2 (about 10 ms)


@dataclasses.dataclass(frozen=True)
class Sizes:
    repeats: int
    ticks: int          # timed Engine.tick calls per repeat and state
    tree_ticks: int     # tree ticks per repeat and side (in blocks of TREE_BLOCK)
    cycles: int         # chart transition cycles (3 events each) per repeat
    ignored: int        # ignored chart events per repeat
    messages: int       # bus messages per repeat
    loop_ticks: int     # loop-overhead iterations per repeat
    wall_s: float       # wall-clock cross-check duration


DEFAULT = Sizes(repeats=11, ticks=2000, tree_ticks=12_000, cycles=1200, ignored=6000,
                messages=120_000, loop_ticks=12_000, wall_s=2.0)
QUICK = Sizes(repeats=3, ticks=450, tree_ticks=3000, cycles=300, ignored=1500,
              messages=30_000, loop_ticks=3000, wall_s=0.5)


class BenchError(RuntimeError):
    """The engine is not in the state a measurement needs: the figure would mean nothing."""


def dry(loaded):
    """ws1 with its robot on the dry-run backend: this script measures the engine, and
    benchmarks/robot_sim.py measures the physics."""
    robot = loaded.host.plugins.get("robot")
    if robot is not None:
        robot.config = {**robot.config, "backend": "dryrun"}
    return loaded


def need(ok: bool, what: str) -> None:
    if not ok:
        raise BenchError(what)


def with_timestamp(message: Any, t: float) -> Any:
    if hasattr(message, "timestamp"):
        return dataclasses.replace(message, timestamp=t)
    return message


class Timed:
    """A timed section: the cyclic GC off, after a collection, as ``timeit`` does."""

    def __init__(self) -> None:
        self.enabled = gc.isenabled()

    def __enter__(self) -> None:
        gc.collect()
        gc.disable()

    def __exit__(self, *exc: Any) -> None:
        if self.enabled:
            gc.enable()


# -- 1. a ws1 engine driven on a sim clock -------------------------------------------

def load_ws1(clock: Any) -> Any:
    """ws1 as demo.yaml runs it: its ``plugins:`` override seeds the user store with Alice
    (face identity 1, tutorial done), so that she signs in straight to work."""
    return dry(load_workstation(WS1, clock, overrides=scenario_overrides(DEMO)))


def destination_wait(root: py_trees.behaviour.Behaviour) -> py_trees.behaviour.Behaviour:
    """The ``wait_until`` of "the place pointed at": RUNNING while the tree waits for the
    selection that fills a destination "spot"."""
    seq = next((n for n in root.iterate() if n.name == "the place pointed at"), None)
    need(seq is not None and bool(seq.children), "the fusion tree has no 'the place pointed at'")
    return seq.children[0]


class Station:
    """ws1 on a SimClock, ticked at 30 Hz with attention at 10 Hz (and, once signed in, the
    signed-in face at 1 Hz), each tick timed."""

    def __init__(self, trace: bool, clock: Any = None) -> None:
        self.loaded = load_ws1(clock or SimClock())
        self.engine = Engine(self.loaded)
        self.runtime = self.loaded.runtime
        self.clock = self.engine.clock
        self.recorder: Recorder | None = None
        self.traced = 0   # trace events recorded (and dropped) so far
        if trace:
            self.recorder = Recorder()
            self.runtime.trace.listen(self.recorder)
        self.session = self.engine.chart("session")
        need(self.session is not None, "ws1 has no 'session' chart")
        need("fusion" in self.engine.trees, "ws1 has no 'fusion' tree")
        self.fusion = self.engine.trees["fusion"]
        self.wait_node = destination_wait(self.fusion.root)
        self.scenario = load_scenario(DEMO, self.loaded.registry, self.loaded.known_events())
        steps = {s.topic: s.message for s in self.scenario.steps if s.topic}
        self.wake, self.intent = steps["wake_word"], steps["intent"]
        self.selection, self.face = steps["selection"], steps["face"]
        need(fusion.needs_spot(fusion.command_from(self.intent), "destination"),
             "demo.yaml's intent does not ask for a pointed destination")
        bb = self.runtime.blackboard
        need((WAIT_TICKS + 2) / RATE < bb["spot_after"] and SELECTION_STALE > bb["spot_before"],
             f"ws1's pointing windows (spot_before {bb['spot_before']}, spot_after "
             f"{bb['spot_after']}) do not fit WAIT_TICKS and SELECTION_STALE")
        self.attentive = False
        self.faces = False
        self.k = 0
        self.cube_actions = 0
        self.runtime.bus.subscribe("cube_action", self._count)

    def _count(self, topic: str, message: Any) -> None:
        self.cube_actions += 1

    @property
    def state(self) -> str:
        return self.session.state

    def tick(self) -> int:
        """Advance to the next 30 Hz tick, publish attention (and face) when due; ns spent
        in tick()."""
        self.k += 1
        self.clock.sleep_until(round(self.k / RATE, 9))
        if self.k % ATTENTION_EVERY == 0:
            now = self.clock.now()
            score = 0.92 if self.attentive else 0.2
            self.runtime.bus.publish("attention", Attention(
                person_id=1, score=score, attentive=self.attentive, timestamp=now))
        if self.faces and self.k % FACE_EVERY == 0:
            self.publish("face", self.face)
        t0 = time.perf_counter_ns()
        self.engine.tick()
        return time.perf_counter_ns() - t0

    def publish(self, topic: str, message: Any) -> None:
        self.runtime.bus.publish(topic, with_timestamp(message, self.clock.now()))

    def clear_trace(self) -> None:
        if self.recorder is not None:
            self.traced += len(self.recorder.events)
            self.recorder.events.clear()

    # states
    def idle(self) -> Station:
        self.engine.start()
        self.tick()
        need(self.state == "idle", f"expected session idle, got {self.state}")
        return self

    def signed_in(self) -> Station:
        """Replay demo.yaml up to 2 s: Alice is recognised and signed in, ready."""
        player = Player(self.scenario, self.engine)
        self.engine.run(until=2.0, before_tick=player, stop=False)
        self.k = round(self.clock.now() * RATE)
        self.attentive = self.faces = True
        need(self.state == READY, f"expected {READY}, got {self.state}")
        return self

    def start_wait(self) -> None:
        """From ready: wake word, then an intent with destination 'spot' and no selection."""
        self.publish("wake_word", self.wake)
        self.tick()
        need(self.state == "signed_in.active.listening", f"expected listening, got {self.state}")
        self.publish("intent", self.intent)
        self.tick()
        need(self.state == "signed_in.active.understood",
             f"expected understood, got {self.state}")
        need(self.wait_node.status is Status.RUNNING,
             "fusion tree is not waiting for the destination's selection")

    def end_wait(self) -> None:
        """Point: the tree sends the cube action, the robot moves, the chart is ready."""
        before = self.cube_actions
        self.publish("selection", self.selection)
        for _ in range(8):   # the cube logic checks it, the (dry-run) robot moves, ready
            self.tick()
            if self.state == READY:
                break
        need(self.state == READY, f"expected ready after the selection, got {self.state}")
        need(self.cube_actions == before + 1, "no cube action was published for the selection")
        for _ in range(round(SELECTION_STALE * RATE)):
            self.tick()

    # measurements
    def measure_idle(self, n: int) -> list[int]:
        out = []
        with Timed():
            for _ in range(n):
                out.append(self.tick())
                if self.session.state != "idle":
                    raise BenchError(f"idle station left idle: {self.state}")
        self.clear_trace()
        return out

    def measure_waiting(self, n: int) -> list[int]:
        """Timed ticks while waiting for a selection; the ticks between two waits are not
        timed."""
        out: list[int] = []
        with Timed():
            while len(out) < n:
                self.start_wait()
                for _ in range(min(WAIT_TICKS, n - len(out))):
                    out.append(self.tick())
                    if self.wait_node.status is not Status.RUNNING:
                        raise BenchError("fusion tree stopped waiting during the timed ticks")
                self.end_wait()
                self.clear_trace()
        return out


def mean_us(samples: list[int]) -> float:
    return statistics.fmean(samples) / 1000.0


def p95_us(samples: list[int]) -> float:
    ordered = sorted(samples)
    return ordered[min(len(ordered) - 1, int(0.95 * len(ordered)))] / 1000.0


def bench_ticks(sizes: Sizes) -> dict[str, tuple[float, float]]:
    """Median over repeats of (mean, p95) µs per Engine.tick, per state and trace setting."""
    runs: dict[str, tuple[Station, Callable[[int], list[int]]]] = {}
    for trace in (False, True):
        label = "trace on" if trace else "trace off"
        idle = Station(trace).idle()
        runs[f"idle|{label}"] = (idle, idle.measure_idle)
        busy = Station(trace).signed_in()
        runs[f"waiting|{label}"] = (busy, busy.measure_waiting)
    for _, measure in runs.values():  # warm-up
        measure(max(WAIT_TICKS, sizes.ticks // 5))
    results: dict[str, list[tuple[float, float]]] = {k: [] for k in runs}
    for _ in range(sizes.repeats):
        for key, (_, measure) in runs.items():  # interleaved: side by side, same conditions
            samples = measure(sizes.ticks)
            results[key].append((mean_us(samples), p95_us(samples)))
    for key, (station, _) in runs.items():
        traced = station.recorder is not None
        need((station.traced > 0) == traced, f"{key}: trace events recorded: {station.traced}")
    return {k: (statistics.median(m for m, _ in v), statistics.median(p for _, p in v))
            for k, v in results.items()}


# -- 2. the fusion tree, engine against bare py_trees --------------------------------

class Check(py_trees.behaviour.Behaviour):
    """A bare condition leaf: SUCCESS when ``test(d)``, else ``otherwise``."""

    def __init__(self, name: str, d: dict, test: Callable[[dict], bool],
                 otherwise: Status = Status.FAILURE) -> None:
        super().__init__(name)
        self.d, self.test, self.otherwise = d, test, otherwise

    def update(self) -> Status:
        return Status.SUCCESS if self.test(self.d) else self.otherwise


class Act(py_trees.behaviour.Behaviour):
    """A bare action leaf: runs ``fn(d)`` and succeeds."""

    def __init__(self, name: str, d: dict, fn: Callable[[dict], None]) -> None:
        super().__init__(name)
        self.d, self.fn = d, fn

    def update(self) -> Status:
        self.fn(self.d)
        return Status.SUCCESS


def bare_fusion(d: dict) -> py_trees.behaviour.Behaviour:
    """behaviours/fusion.yaml by hand: same composites, memory flags and leaves.

    ``d`` holds the blackboard keys the tree reads (``pending``, ``now``, ``spot_before``,
    ``spot_after``, ``two_point_wait``, ``confirm_below``), the plugin's ``people`` and the
    session's body; the YAML's functions are called as the plugin calls them: the
    ``fusion`` module's, and ``People.selection_between`` / ``selections_after`` as
    ``selection_near`` / ``selections_after`` do.  ``gripper_cube`` is the cubes plugin's
    function (not reached while waiting).  Actions append to ``d["out"]``.
    """
    GIVE = ("give", "pick_give", "pick_give_spot")

    def near(d: dict, t: Any, before: float, after: float) -> list | None:
        if t is None:
            return None
        sel = d["people"].selection_between(t - before, t + after, d["session_body"])
        return list(sel.cell) if sel else None

    def after(d: dict, t: Any) -> list:
        if t is None:
            return []
        return [list(s.cell) for s in d["people"].selections_after(t, d["session_body"])]

    def ask(question: str, slot: str | None) -> Callable[[dict], None]:
        def fn(d: dict) -> None:
            d["question"] = question
            if slot is not None:
                d["ask_slot"] = slot
            d["out"].append(("raise", "ask"))
        return fn

    # put everything back
    def put_back(d: dict) -> bool:
        return d["pending"]["op"] == "put_back"

    def put_everything_back(d: dict) -> None:
        d["out"].append(("put_everything_back",))
        d["out"].append(("raise", "command_sent"))

    # two-point pointing
    def not_two_points(d: dict) -> bool:
        p = d["pending"]
        return not (fusion.needs_spot(p, "source") and fusion.needs_spot(p, "destination"))

    def until_two(d: dict) -> bool:
        p = d["pending"]
        return (len(after(d, p["end"] - d["spot_before"])) >= 2
                or d["now"] > p["end"] + d["two_point_wait"])

    def two(d: dict) -> bool:
        return len(after(d, d["pending"]["end"] - d["spot_before"])) >= 2

    def fill_two(d: dict) -> None:
        p = d["pending"]
        sels = after(d, p["end"] - d["spot_before"])
        d["pending"] = fusion.fill(fusion.fill(p, "source", sels[0]), "destination", sels[1])

    # the source
    def holds(d: dict) -> bool:
        p = d["pending"]
        return (p["op"] in GIVE
                and (fusion.unspecified(p, "source") or fusion.needs_spot(p, "source"))
                and d["gripper_cube"]() is not None)

    def give_held(d: dict) -> None:
        d["pending"] = fusion.put(d["pending"], "source", [0, 0, -1])

    def source_known(d: dict) -> bool:
        p = d["pending"]
        return (not fusion.needs_spot(p, "source")
                and not (p["op"] in GIVE and fusion.unspecified(p, "source")))

    def until_near(d: dict) -> bool:
        p = d["pending"]
        return (near(d, p["end"], d["spot_before"], d["spot_after"]) is not None
                or d["now"] > p["end"] + d["spot_after"])

    def pointed(d: dict) -> bool:
        return near(d, d["pending"]["end"], d["spot_before"], d["spot_after"]) is not None

    def filler(slot: str) -> Callable[[dict], None]:
        def fn(d: dict) -> None:
            p = d["pending"]
            d["pending"] = fusion.fill(p, slot, near(d, p["end"], d["spot_before"],
                                                     d["spot_after"]))
        return fn

    # the destination
    def destination_known(d: dict) -> bool:
        return not fusion.needs_spot(d["pending"], "destination")

    # confirm, send
    def sure(d: dict) -> bool:
        return not fusion.low_confidence(d["pending"], d["confirm_below"])

    def confirm(d: dict) -> None:
        d["question"] = "Did you mean: " + fusion.describe(d["pending"]) + "?"
        d["out"].append(("raise", "confirm"))

    def send(d: dict) -> None:
        d["out"].append(("cube_action", fusion.cube_action(d["pending"])))
        d["out"].append(("raise", "command_sent"))

    seq, sel = py_trees.composites.Sequence, py_trees.composites.Selector
    fail = py_trees.behaviours.Failure
    return sel("fuse speech and pointing", True, [
        seq("put everything back", True, [
            Check("op == put_back", d, put_back),
            Act("put_everything_back, raise", d, put_everything_back),
        ]),
        seq("compose the cube action", True, [
            sel("two-point pointing", True, [
                Check("not two spots", d, not_two_points),
                seq("this one, there", True, [
                    Check("until two selections", d, until_two, Status.RUNNING),
                    Check("two selections", d, two),
                    Act("set", d, fill_two),
                ]),
                seq("ask for both", True, [
                    Act("set, raise", d, ask("Point at the cube and hold, then point at where "
                                             "it should go.", "source")),
                    fail("failure"),
                ]),
            ]),
            sel("the source", True, [
                seq("give what I hold", True, [
                    Check("gives what it holds", d, holds),
                    Act("set", d, give_held),
                ]),
                Check("source known", d, source_known),
                seq("the cube pointed at", True, [
                    Check("until a selection", d, until_near, Status.RUNNING),
                    Check("a selection", d, pointed),
                    Act("set", d, filler("source")),
                ]),
                seq("ask which cube", True, [
                    Act("set, raise", d, ask("Which cube do you mean? Point at it, or tell me "
                                             "its colour and letter.", "source")),
                    fail("failure"),
                ]),
            ]),
            sel("the destination", True, [
                Check("destination known", d, destination_known),
                seq("the place pointed at", True, [
                    Check("until a selection", d, until_near, Status.RUNNING),
                    Check("a selection", d, pointed),
                    Act("set", d, filler("destination")),
                ]),
                seq("ask where", True, [
                    Act("set, raise", d, ask("Where should I put it? Point at the place.",
                                             "destination")),
                    fail("failure"),
                ]),
            ]),
            sel("confirm if unsure", True, [
                Check("sure", d, sure),
                seq("sequence", True, [Act("set, raise", d, confirm), fail("failure")]),
            ]),
            Act("publish, raise", d, send),
        ]),
    ])


def shape(nodes: list[py_trees.behaviour.Behaviour]) -> list[tuple]:
    """Composites with their memory flag and child count, leaves with what they return
    when not succeeding, in iterate order: what must agree between engine and bare trees."""
    out = []
    for n in nodes:
        if n.children:
            out.append((type(n).__name__, getattr(n, "memory", None), len(n.children)))
        else:
            out.append(("leaf", getattr(n, "otherwise", None)))
    return out


def bench_tree(sizes: Sizes) -> dict[str, float]:
    station = Station(trace=False).signed_in()
    station.start_wait()   # a first command, so that the plugin holds an old selection, as
    station.end_wait()     # it does in every later one
    station.start_wait()
    runner = station.fusion
    bb = station.runtime.blackboard
    people = station.loaded.host.plugins["interaction"].people
    need(bb["pending"] is not None and len(people.selections) > 0,
         "no pending command / no earlier selection")
    keys = ("pending", "spot_before", "spot_after", "two_point_wait", "confirm_below",
            "session_body", "question", "ask_slot")
    d = {k: bb[k] for k in keys}
    d.update(now=station.clock.now(), people=people, out=[],
             gripper_cube=station.loaded.registry.functions["gripper_cube"])
    bare = bare_fusion(d)
    bare_nodes = list(bare.iterate())
    need(shape(bare_nodes) == shape(runner.nodes), "the bare fusion tree is not shaped as the "
         f"engine's:\n{shape(bare_nodes)}\n{shape(runner.nodes)}")

    def check() -> None:
        need(runner.root.status is Status.RUNNING and station.wait_node.status is Status.RUNNING,
             "engine fusion tree is not waiting")
        # node by node (both in py_trees' iterate order), the same statuses: the same nodes
        # were ticked, with the same results
        need([n.status for n in bare_nodes] == [n.status for n in runner.nodes],
             "the bare fusion tree is not in the engine tree's state")
        need(not d["out"] and d["pending"] is bb["pending"], "the bare fusion tree acted")

    # The clock stands still here, so the wait for a selection (spot_after) never ends.
    # Rounds of one short block per side, in alternating order: on a shared machine a block
    # of 100 ms or more is often slowed for one side only; one such block per side and
    # repeat gave a ratio of medians from 1.4x to 2.1x between runs, where the median of
    # per-round ratios stayed within 1.61x-1.66x.
    block = min(TREE_BLOCK, sizes.tree_ticks)
    rounds = sizes.repeats * max(1, sizes.tree_ticks // block)
    sides = {"engine": runner.tick, "bare": bare.tick_once,
             "engine_root": runner.root.tick_once, "tracing": runner._trace}
    keys = list(sides)
    times: dict[str, list[float]] = {k: [] for k in sides}
    ratios: list[float] = []
    bare.tick_once()
    check()
    warm_up = max(2, rounds // 10)
    for i in range(warm_up + rounds):
        us = {}
        with Timed():
            for key in (keys if i % 2 == 0 else keys[::-1]):
                fn = sides[key]
                t0 = time.perf_counter_ns()
                for _ in range(block):
                    fn()
                us[key] = (time.perf_counter_ns() - t0) / block / 1000.0
        check()
        if i >= warm_up:
            for key in keys:
                times[key].append(us[key])
            ratios.append(us["engine"] / us["bare"])
    out = {k: statistics.median(v) for k, v in times.items()}
    out["ratio"] = statistics.median(ratios)
    # the fastest block of each side: what a quiet machine gives, for a shared one
    out["best_engine"], out["best_bare"] = min(times["engine"]), min(times["bare"])
    out["nodes"] = len(runner.nodes)
    return out


# -- 3. the loop's own cost, and a wall-clock cross-check ----------------------------

def bench_loop(sizes: Sizes) -> float:
    """µs per iteration of Engine.run's loop itself (sim clock, tick stubbed out)."""
    engine = Engine(load_ws1(SimClock()))
    engine.start()
    engine.tick = lambda: None  # type: ignore[method-assign]
    out = []
    engine.run(max_ticks=sizes.loop_ticks // 5, stop=False)  # warm-up
    for _ in range(sizes.repeats):
        with Timed():
            t0 = time.perf_counter_ns()
            engine.run(max_ticks=sizes.loop_ticks, stop=False)
            out.append((time.perf_counter_ns() - t0) / sizes.loop_ticks / 1000.0)
    return statistics.median(out)


class HandoverClock:
    """Simulated until :meth:`live`, then wall time going on from the simulated time.

    The bench reaches a state on simulated time (as fast as the machine allows) and then
    runs the workstation in real time, sleeping between ticks as a live one does.
    """

    def __init__(self) -> None:
        self._t = 0.0
        self._live: float | None = None

    def now(self) -> float:
        if self._live is None:
            return self._t
        return self._t + (time.monotonic() - self._live)

    def sleep_until(self, t: float) -> None:
        if self._live is None:
            self._t = max(self._t, float(t))
            return
        delay = t - self.now()
        if delay > 0:
            time.sleep(delay)

    def live(self) -> None:
        self._live = time.monotonic()


def bench_wall(sizes: Sizes) -> dict[str, tuple[float, float]]:
    """Per state: (% of one core, mean µs per tick) of ws1 at 30 Hz on the wall clock.

    CPU is the thread's CPU time (user + system, sleeping excluded) over wall time, for the
    whole loop: the ticks, the attention (and face) messages published and the sleeps between
    ticks.  Idle runs ``wall_s``; waiting runs one wait of at most WAIT_TICKS ticks (the
    fusion tree stops waiting for a selection after ``spot_after``, 1.5 s).
    """
    out = {}
    ticks = max(3, round(sizes.wall_s * RATE))
    for state in ("idle", "waiting"):
        clock = HandoverClock()
        station = Station(trace=False, clock=clock)
        if state == "idle":
            station.idle()
        else:
            station.signed_in().start_wait()
        clock.live()
        samples = []
        w0, c0 = time.perf_counter(), time.thread_time()
        for _ in range(ticks if state == "idle" else min(ticks, WAIT_TICKS)):
            samples.append(station.tick())
        cpu, wall = time.thread_time() - c0, time.perf_counter() - w0
        if state == "idle":
            need(station.state == "idle", f"wall-clock station left idle: {station.state}")
        else:
            need(station.wait_node.status is Status.RUNNING, "wall-clock station stopped waiting")
        out[state] = (100.0 * cpu / wall, mean_us(samples))
    return out


# -- 4. statechart events ------------------------------------------------------------

def bench_chart(sizes: Sizes) -> dict[str, float]:
    """Events sent straight to the session chart (``Chart.send``), signed in and ready.

    Firing: wake_word (ready -> listening), demo.yaml's intent (listening -> understood,
    ``pending`` set from it) and an intent 'cancel' (understood -> ready, answered by
    ``signed_in.active``: abort, say, clear ``pending``).  Ignored: a selection (no active
    state answers it while ready) and attention whose guard is false (not attentive).
    """
    station = Station(trace=False).signed_in()
    chart = station.session
    bus = station.runtime.bus
    now = station.clock.now()
    wake = with_timestamp(station.wake, now)
    intent = with_timestamp(station.intent, now)
    cancel = Intent(name="cancel", text="cancel", confidence=0.95, timestamp=now)
    selection = with_timestamp(station.selection, now)
    not_attentive = Attention(person_id=1, score=0.2, attentive=False, timestamp=now)
    send = chart.send

    def cycles(n: int) -> float:
        with Timed():
            t0 = time.perf_counter_ns()
            for _ in range(n):
                send("wake_word", wake)
                send("intent", intent)
                send("intent", cancel)
            dt = time.perf_counter_ns() - t0
        need(chart.state == READY, f"chart cycle ended in {chart.state}")
        bus.drain()  # the screen, say and robot_action messages the actions published
        return 3 * n / (dt / 1e9)

    def ignored(n: int) -> float:
        fired = 0
        with Timed():
            t0 = time.perf_counter_ns()
            for _ in range(n // 2):
                fired += send("selection", selection)
                fired += send("attention", not_attentive)
            dt = time.perf_counter_ns() - t0
        need(fired == 0 and chart.state == READY, "an 'ignored' event fired")
        return 2 * (n // 2) / (dt / 1e9)

    # check that each cycle really fires three transitions, through the states named
    steps = (("wake_word", wake, "signed_in.active.listening"),
             ("intent", intent, "signed_in.active.understood"), ("intent", cancel, READY))
    for event, data, state in steps:
        need(send(event, data) and chart.state == state,
             f"cycle event {event} did not fire a transition to {state} ({chart.state})")
    need(station.runtime.blackboard["pending"] is None, "'cancel' did not clear pending")
    bus.drain()
    cycles(max(50, sizes.cycles // 5))
    ignored(max(100, sizes.ignored // 5))
    fired, skipped = [], []
    for _ in range(sizes.repeats):
        fired.append(cycles(sizes.cycles))
        skipped.append(ignored(sizes.ignored))
    return {"fired": statistics.median(fired), "ignored": statistics.median(skipped)}


# -- 5. the bus ----------------------------------------------------------------------

def bench_bus(sizes: Sizes) -> float:
    bus = Bus()
    bus.declare("attention", Attention)
    got = [0]

    def subscriber(topic: str, message: Any) -> None:
        got[0] += 1

    bus.subscribe("attention", subscriber)
    batch = 1000
    messages = [Attention(person_id=i % 4, score=0.5, attentive=True, timestamp=i * 0.1)
                for i in range(batch)]
    publish = bus.publish

    def run(n: int) -> float:
        got[0] = 0
        rounds = max(1, n // batch)
        with Timed():
            t0 = time.perf_counter_ns()
            for _ in range(rounds):
                for m in messages:
                    publish("attention", m)
                bus.drain(batch)
            dt = time.perf_counter_ns() - t0
        need(got[0] == rounds * batch, "the subscriber missed messages")
        return rounds * batch / (dt / 1e9)

    run(max(batch, sizes.messages // 5))
    return statistics.median(run(sizes.messages) for _ in range(sizes.repeats))


# -- report --------------------------------------------------------------------------

def rows(r: dict) -> list[tuple[str, str, str, str]]:
    t, tree = r["ticks"], r["tree"]
    out = []
    names = {"idle": "1a Engine.tick, idle, attention 10 Hz",
             "waiting": "1b Engine.tick, signed in, fusion waiting"}
    for state in ("idle", "waiting"):
        for label in ("trace off", "trace on"):
            mean, p95 = t[f"{state}|{label}"]
            out.append((f"{names[state]} ({label})", f"{mean:.1f} µs (p95 {p95:.1f} µs)",
                        "-", "info"))
    out.append(("2  fusion tree: engine TreeRunner.tick / bare py_trees tick_once",
                f"{tree['ratio']:.2f}x ({tree['engine']:.1f} / {tree['bare']:.1f} µs)",
                f"<= {TARGET_RATIO:g}x", verdict(tree["ratio"] <= TARGET_RATIO)))
    out.append((f"3  30 Hz workstation, share of one core ({r['cpu_basis']})",
                f"{r['cpu']:.2f} %", f"<= {TARGET_CPU:g} %", verdict(r["cpu"] <= TARGET_CPU)))
    for state, label in (("idle", "idle"), ("waiting", "signed in, waiting")):
        share, tick = r["wall"][state]
        out.append((f"3' the same, measured: 30 Hz on the wall clock, {label}",
                    f"{share:.2f} % (tick {tick:.0f} µs)", f"<= {TARGET_CPU:g} %",
                    verdict(share <= TARGET_CPU)))
    out.append(("4a statechart events/s, firing transitions",
                f"{r['chart']['fired']:,.0f} /s", "-", "info"))
    out.append(("4b statechart events/s, ignored",
                f"{r['chart']['ignored']:,.0f} /s", "-", "info"))
    out.append(("5  bus messages/s, publish + drain, 1 subscriber",
                f"{r['bus']:,.0f} /s", f">= {TARGET_BUS:,}", verdict(r["bus"] >= TARGET_BUS)))
    return out


def notes(r: dict) -> list[str]:
    tree = r["tree"]
    return [
        f"engine fusion tree, parts timed alone: root.tick_once() (py_trees and the engine's "
        f"leaves) {tree['engine_root']:.1f} µs, status-change scan of its "
        f"{tree['nodes']:.0f} nodes {tree['tracing']:.1f} µs; fastest block of each side "
        f"{tree['best_engine']:.1f} / {tree['best_bare']:.1f} µs "
        f"(ratio {tree['best_engine'] / tree['best_bare']:.2f}x)",
        f"Engine.run loop without the tick: {r['loop']:.2f} µs per iteration (sim clock)",
        f"medians of {r['sizes'].repeats} repeats of {r['sizes'].ticks} ticks per state; "
        f"GC off inside timed sections; run took {r['elapsed']:.1f} s",
    ]


def text_report(r: dict) -> str:
    return report.text_report("engine_tick", r, rows(r), notes(r))


def markdown_report(r: dict) -> str:
    return report.markdown_report(r, rows(r), notes(r))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="smaller runs (a few seconds)")
    parser.add_argument("--markdown", action="store_true", help="print a markdown block")
    args = parser.parse_args(argv)
    sizes = QUICK if args.quick else DEFAULT
    started = time.perf_counter()
    r: dict[str, Any] = {"sizes": sizes}
    try:
        progress("1. Engine.tick in ws1 states ...")
        r["ticks"] = bench_ticks(sizes)
        progress("2. fusion tree: engine vs bare py_trees ...")
        r["tree"] = bench_tree(sizes)
        progress("3. loop overhead and wall-clock run ...")
        r["loop"] = bench_loop(sizes)
        r["wall"] = bench_wall(sizes)
        progress("4. statechart events ...")
        r["chart"] = bench_chart(sizes)
        progress("5. bus ...")
        r["bus"] = bench_bus(sizes)
    except BenchError as exc:
        print(f"engine_tick: cannot measure: {exc}", file=sys.stderr)
        return 1
    worst = max(r["ticks"], key=lambda k: r["ticks"][k][0])
    state, label = worst.split("|")
    r["cpu_basis"] = f"{'signed in, waiting' if state == 'waiting' else 'idle'}, {label}"
    r["cpu"] = (r["ticks"][worst][0] + r["loop"]) * 1e-6 * RATE * 100.0
    r["elapsed"] = time.perf_counter() - started
    r["date"] = datetime.now(UTC).strftime("%a %b %d %H:%M:%S UTC %Y")
    r["machine"] = machine("py_trees", "transitions")
    r["command"] = command()
    r["revision"] = revision()
    print(markdown_report(r) if args.markdown else text_report(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
