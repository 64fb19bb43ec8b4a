"""What the engine costs per tick, next to bare py_trees, and how fast its parts are.

Run from the repository root::

    .venv/bin/python benchmarks/engine_tick.py              # about 30 s on 2 cores
    .venv/bin/python benchmarks/engine_tick.py --quick      # a few seconds, rougher figures
    .venv/bin/python benchmarks/engine_tick.py --markdown   # the table for benchmarks/RESULTS.md

Figures, all measured side by side in one run (each is the median of several repeats, after
a warm-up; the cyclic garbage collector is off inside timed sections, as ``timeit`` does):

1. ``Engine.tick()`` for workstations/ws1.yaml on a SimClock at 30 Hz, mean and p95 wall
   time, in two states, each with tracing off and with a :class:`Recorder` listening:
   (a) idle, with (non-attentive) attention messages arriving at 10 Hz;
   (b) signed in, an intent with position 'spot' pending and no fresh spot, so the
       ``commands`` tree is RUNNING in ``wait_until``, with attentive messages at 10 Hz.
   The way there is demo.yaml replayed on the sim clock; then the bench cycles
   wake_word -> intent -> (timed wait, 2 s) -> spot -> command done -> ready.
2. The ``commands`` tree in state (b): the engine's ``TreeRunner.tick()`` (py_trees tick of
   the engine's nodes plus status-change tracing) against the same tree written by hand in
   bare py_trees, with leaves reading a plain dict, ticked with ``root.tick_once()``.
3. A 30 Hz workstation as a share of one core: (costliest mean tick of 1 + the loop's own
   cost per tick, measured with the tick stubbed out) x 30 per second.  Next to it, the
   same measured: ws1 run in real time at 30 Hz (sleeping between ticks, as live) in states
   (a) and (b), the thread's CPU time over wall time.  A tick that follows a 33 ms sleep
   runs on cold caches and costs several times a tick in a tight loop.
4. Statechart events per second sent to the session chart: events that fire transitions
   (wake_word, intent, command_refused cycling ready -> listening -> understood -> ready) and
   events it ignores (command_refused while ready; attention whose guard is false).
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
from rosa.engine.messages import Attention
from rosa.engine.scenario import Player, load_scenario
from rosa.engine.trace import Recorder
from rosa.engine.workstation import load_workstation

ROOT = Path(__file__).resolve().parent.parent
WS1 = ROOT / "workstations" / "ws1.yaml"
DEMO = ROOT / "scenarios" / "demo.yaml"

TARGET_RATIO = 1.5       # engine tree tick / bare py_trees tick
TARGET_CPU = 2.0         # % of one core for a 30 Hz workstation
TARGET_BUS = 200_000     # messages per second
RATE = 30.0
ATTENTION_EVERY = 3      # ticks between attention messages: 10 Hz at 30 Hz
WAIT_TICKS = 60          # timed ticks per wait (2 s < the tree's 3 s timeout)
SPOT_STALE = 2.1         # s after a spot before the next intent, so the old spot is stale


@dataclasses.dataclass(frozen=True)
class Sizes:
    repeats: int
    ticks: int          # timed Engine.tick calls per repeat and state
    tree_ticks: int     # tree ticks per repeat and side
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

class Station:
    """ws1 on a SimClock, ticked at 30 Hz with attention at 10 Hz, each tick timed."""

    def __init__(self, trace: bool, clock: Any = None) -> None:
        self.loaded = dry(load_workstation(WS1, clock or SimClock()))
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
        self.commands = self.engine.trees["commands"]
        self.wait_node = next(n for n in self.commands.nodes if n.name.startswith("until "))
        self.scenario = load_scenario(DEMO, self.loaded.registry, self.loaded.known_events())
        steps = {s.topic: s.message for s in self.scenario.steps if s.topic}
        self.wake, self.intent, self.spot = steps["wake_word"], steps["intent"], steps["spot"]
        self.attentive = False
        self.k = 0
        self.cube_actions = 0
        self.runtime.bus.subscribe("cube_action", self._count)

    def _count(self, topic: str, message: Any) -> None:
        self.cube_actions += 1

    @property
    def state(self) -> str:
        return self.session.state

    def tick(self) -> int:
        """Advance to the next 30 Hz tick, publish attention when due; ns spent in tick()."""
        self.k += 1
        self.clock.sleep_until(round(self.k / RATE, 9))
        if self.k % ATTENTION_EVERY == 0:
            now = self.clock.now()
            score = 0.92 if self.attentive else 0.2
            self.runtime.bus.publish("attention", Attention(
                person_id=1, score=score, attentive=self.attentive, timestamp=now))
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
        self.attentive = True
        need(self.state == "signed_in.ready", f"expected signed_in.ready, got {self.state}")
        return self

    def start_wait(self) -> None:
        """From ready: wake word, then an intent with position 'spot' and no fresh spot."""
        self.publish("wake_word", self.wake)
        self.tick()
        need(self.state == "signed_in.listening", f"expected listening, got {self.state}")
        self.publish("intent", self.intent)
        self.tick()
        need(self.state == "signed_in.understood", f"expected understood, got {self.state}")
        need(self.wait_node.status is Status.RUNNING, "commands tree is not waiting for a spot")

    def end_wait(self) -> None:
        """Point: the tree sends the cube action and the chart goes back to ready."""
        before = self.cube_actions
        self.publish("spot", self.spot)
        for _ in range(8):   # the cube logic checks it, the (dry-run) robot moves, ready
            self.tick()
            if self.state == "signed_in.ready":
                break
        need(self.state == "signed_in.ready", f"expected ready after the spot, got {self.state}")
        need(self.cube_actions == before + 1, "no cube action was published for the spot")
        for _ in range(round(SPOT_STALE * RATE)):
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
        """Timed ticks while waiting for a spot; the ticks between two waits are not timed."""
        out: list[int] = []
        with Timed():
            while len(out) < n:
                self.start_wait()
                for _ in range(min(WAIT_TICKS, n - len(out))):
                    out.append(self.tick())
                    if self.wait_node.status is not Status.RUNNING:
                        raise BenchError("commands tree stopped waiting during the timed ticks")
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


# -- 2. the commands tree, engine against bare py_trees ------------------------------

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


class DictTimeout(py_trees.decorators.Decorator):
    """A bare timeout reading ``d["now"]``: the engine's Timeout logic, on a plain dict.

    py_trees' own Timeout reads time.monotonic() and formats a feedback string on every
    tick, which is dearer; it is measured too, as a second bare variant.
    """

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, seconds: float,
                 d: dict) -> None:
        super().__init__(name=name, child=child)
        self.seconds, self.d, self.until = seconds, d, 0.0

    def initialise(self) -> None:
        self.until = self.d["now"] + self.seconds

    def update(self) -> Status:
        status = self.decorated.status
        if status == Status.RUNNING and self.d["now"] >= self.until:
            self.decorated.stop(Status.INVALID)
            return Status.FAILURE
        return status


def bare_commands(d: dict, own_timeout: bool = False) -> py_trees.behaviour.Behaviour:
    """behaviours/commands.yaml by hand: same composites, memory flags and decorator.

    ``own_timeout``: py_trees.decorators.Timeout instead of :class:`DictTimeout`.
    """

    def nothing(d: dict) -> bool:
        return d["intent_pending"] is None

    def wants_spot(d: dict) -> bool:
        intent = d["intent_pending"]
        return intent is not None and intent.entities.get("position") == "spot"

    def spot_fresh(d: dict) -> bool:
        spot = d["spot"]
        return spot is not None and d["now"] - spot.timestamp < 2

    def move(d: dict) -> None:
        intent, spot = d["intent_pending"], d["spot"]
        d["out"].append(("cube_action", intent.entities.get("letter"), intent.entities.get("color"),
                         [spot.cell[0], spot.cell[1], 1]))
        d["out"].append(("say", "OK"))
        d["intent_pending"] = None
        d["out"].append(("raise", "command_refused"))

    def refuse(d: dict) -> None:
        d["out"].append(("say", "Sorry, I can only move cubes to where you point for now."))
        d["intent_pending"] = None
        d["out"].append(("raise", "command_refused"))

    seq, sel = py_trees.composites.Sequence, py_trees.composites.Selector

    def timeout(name: str, child: py_trees.behaviour.Behaviour, seconds: float):
        if own_timeout:
            return py_trees.decorators.Timeout(name, child, seconds)
        return DictTimeout(name, child, seconds, d)

    return sel("handle command", False, [
        seq("nothing to do", False, [Check("intent_pending == null", d, nothing)]),
        seq("needs a spot", True, [
            Check("position == spot", d, wants_spot),
            timeout("timeout 3s", Check("until spot", d, spot_fresh, Status.RUNNING), 3.0),
            Act("publish, say, set, raise", d, move),
        ]),
        Act("say, set, raise", d, refuse),
    ])


def tick_block(fn: Callable[[], Any], n: int) -> float:
    """µs per call of ``fn`` over ``n`` calls, timed as one block."""
    with Timed():
        t0 = time.perf_counter_ns()
        for _ in range(n):
            fn()
        dt = time.perf_counter_ns() - t0
    return dt / n / 1000.0


def bench_tree(sizes: Sizes) -> dict[str, float]:
    station = Station(trace=False).signed_in()
    station.start_wait()   # a first command, so that the blackboard holds a stale spot, as
    station.end_wait()     # it does in every later one
    station.start_wait()
    runner = station.commands
    bb = station.runtime.blackboard
    need(bb["spot"] is not None and bb["intent_pending"] is not None, "no stale spot / intent")
    d = {"intent_pending": bb["intent_pending"], "spot": bb["spot"], "now": station.clock.now(),
         "out": []}
    bare = bare_commands(d)
    bare_own = bare_commands(d, own_timeout=True)

    def waiting(root: py_trees.behaviour.Behaviour) -> bool:
        wait = root.children[1].children[1].children[0]
        return root.status is Status.RUNNING and wait.status is Status.RUNNING

    def check() -> None:
        need(runner.root.status is Status.RUNNING and station.wait_node.status is Status.RUNNING,
             "engine commands tree is not waiting")
        need(waiting(bare) and waiting(bare_own), "a bare commands tree is not waiting")
        need(not d["out"], "a bare commands tree acted")

    def restart(root: py_trees.behaviour.Behaviour) -> None:
        # py_trees' Timeout reads time.monotonic(): start each block afresh
        root.stop(Status.INVALID)
        root.tick_once()

    # the clock stands still here, so the engine's own Timeout (workstation clock) never fires
    n = sizes.tree_ticks
    sides = {"engine": runner.tick, "bare": bare.tick_once, "bare_own": bare_own.tick_once,
             "engine_root": runner.root.tick_once, "tracing": runner._trace}
    times: dict[str, list[float]] = {k: [] for k in sides}
    for repeat in range(sizes.repeats + 1):  # the first round is the warm-up
        for key, fn in sides.items():
            restart(bare_own)
            us = tick_block(fn, n if repeat else max(200, n // 5))
            if repeat:
                times[key].append(us)
        check()
    out = {k: statistics.median(v) for k, v in times.items()}
    out["ratio"] = out["engine"] / out["bare"]
    return out


# -- 3. the loop's own cost, and a wall-clock cross-check ----------------------------

def bench_loop(sizes: Sizes) -> float:
    """µs per iteration of Engine.run's loop itself (sim clock, tick stubbed out)."""
    loaded = dry(load_workstation(WS1, SimClock()))
    engine = Engine(loaded)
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
    whole loop: the ticks, the attention messages published and the sleeps between ticks.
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
        for _ in range(min(ticks, WAIT_TICKS)):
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
    station = Station(trace=False).signed_in()
    chart = station.session
    bus = station.runtime.bus
    wake, intent = station.wake, station.intent
    not_attentive = Attention(person_id=1, score=0.2, attentive=False, timestamp=2.0)
    send = chart.send

    def cycles(n: int) -> float:
        with Timed():
            t0 = time.perf_counter_ns()
            for _ in range(n):
                send("wake_word", wake)
                send("intent", intent)
                send("command_refused", None)
            dt = time.perf_counter_ns() - t0
        need(chart.state == "signed_in.ready", f"chart cycle ended in {chart.state}")
        bus.drain()  # the screen messages the enter actions published
        return 3 * n / (dt / 1e9)

    def ignored(n: int) -> float:
        fired = 0
        with Timed():
            t0 = time.perf_counter_ns()
            for _ in range(n // 2):
                fired += send("command_refused", None)
                fired += send("attention", not_attentive)
            dt = time.perf_counter_ns() - t0
        need(fired == 0 and chart.state == "signed_in.ready", "an 'ignored' event fired")
        return 2 * (n // 2) / (dt / 1e9)

    # check that each cycle really fires three transitions
    need(send("wake_word", wake) and send("intent", intent) and send("command_refused", None),
         "a cycle event did not fire a transition")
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
                bus.drain()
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
             "waiting": "1b Engine.tick, signed in, commands waiting"}
    for state in ("idle", "waiting"):
        for label in ("trace off", "trace on"):
            mean, p95 = t[f"{state}|{label}"]
            out.append((f"{names[state]} ({label})", f"{mean:.1f} µs (p95 {p95:.1f} µs)",
                        "-", "info"))
    out.append(("2  commands tree: engine TreeRunner.tick / bare py_trees tick_once",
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
        f"engine commands tree, parts timed alone: root.tick_once() (py_trees and the engine's "
        f"leaves) {tree['engine_root']:.1f} µs, status-change scan {tree['tracing']:.1f} µs; "
        f"bare tree with py_trees' own Timeout {tree['bare_own']:.1f} µs "
        f"(ratio {tree['engine'] / tree['bare_own']:.2f}x)",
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
        progress("2. commands tree: engine vs bare py_trees ...")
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
