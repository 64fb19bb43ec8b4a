"""Statechart and behaviour-tree semantics, driven by messages on a simulated clock."""

from __future__ import annotations

from helpers import engine_for, step, write
from rosa.engine.messages import Attention, Utterance
from rosa.engine.trace import event_consumed, state_entered


def attention(attentive=True):
    return Attention(person_id=1, score=0.9 if attentive else 0.1, attentive=attentive)


def build(tmp_path, chart, tree=None, blackboard="  n: 0\n  log: ''\n", run_trees=""):
    write(tmp_path, "c.yaml", chart)
    trees = ""
    if tree:
        write(tmp_path, "t.yaml", tree)
        trees = "trees: [t.yaml]\n"
    ws = write(tmp_path, "ws.yaml", f"workstation: t\nblackboard:\n{blackboard}charts: [c.yaml]\n"
                                     f"{trees}{run_trees}")
    engine, rec, clock = engine_for(ws)
    engine.start()
    return engine, rec, clock


NESTED = """
statechart: c
initial: idle
states:
  idle:
    enter: [{set: {log: "=log + 'idle+'"}}]
    exit: [{set: {log: "=log + 'idle-'"}}]
    on:
      attention: {target: active, guard: "event.attentive"}
  active:
    enter: [{set: {log: "=log + 'active+'"}}]
    exit: [{set: {log: "=log + 'active-'"}}]
    initial: ready
    on:
      attention:
        - {target: idle, guard: "not event.attentive"}
    states:
      ready:
        enter: [{set: {log: "=log + 'ready+'"}}]
        on:
          wake_word: listening
      listening:
        after: {2s: ready}
        on:
          utterance: {actions: [{increment: n}]}
"""


def test_guards_nested_states_and_enter_exit_order(tmp_path):
    engine, rec, clock = build(tmp_path, NESTED)
    bus = engine.runtime.bus
    bus.publish("attention", attention(False))
    step(engine, clock, 0.1)
    assert engine.states() == {"c": "idle"}           # guard false: no transition
    bus.publish("attention", attention(True))
    step(engine, clock, 0.1)
    assert engine.states() == {"c": "active.ready"}   # parent entered, then its initial child
    assert engine.runtime.blackboard["log"] == "idle+idle-active+ready+"


def test_parent_transition_applies_in_child_and_internal_transition_stays(tmp_path):
    engine, rec, clock = build(tmp_path, NESTED)
    bus = engine.runtime.bus
    bus.publish("attention", attention(True))
    bus.publish("wake_word", Utterance(text="hey rosa"))
    step(engine, clock, 0.1)
    assert engine.states() == {"c": "active.listening"}
    bus.publish("utterance", Utterance(text="hello"))
    step(engine, clock, 0.1)
    assert engine.states() == {"c": "active.listening"}   # internal: no exit
    assert engine.runtime.blackboard["n"] == 1
    bus.publish("attention", attention(False))
    step(engine, clock, 0.1)
    assert engine.states() == {"c": "idle"}                # the parent's transition
    assert state_entered(rec.events, "chart:c", "active.listening")
    assert event_consumed(rec.events, "chart:c", "wake_word")


def test_timeout_fires_on_the_simulated_clock_only(tmp_path):
    engine, rec, clock = build(tmp_path, NESTED)
    bus = engine.runtime.bus
    bus.publish("attention", attention(True))
    bus.publish("wake_word", Utterance(text="hey rosa"))
    step(engine, clock, 1.9)
    assert engine.states() == {"c": "active.listening"}
    step(engine, clock, 0.2)
    assert engine.states() == {"c": "active.ready"}


def test_leaving_a_state_cancels_its_timeout(tmp_path):
    engine, rec, clock = build(tmp_path, NESTED)
    bus = engine.runtime.bus
    bus.publish("attention", attention(True))
    bus.publish("wake_word", Utterance(text="hey rosa"))
    step(engine, clock, 1.0)
    bus.publish("attention", attention(False))
    step(engine, clock, 0.1)
    bus.publish("attention", attention(True))
    step(engine, clock, 3.0)
    assert engine.states() == {"c": "active.ready"}
    timeouts = [e for e in rec.of("transition") if e.data["event"].startswith("after")]
    assert timeouts == []


TREE_CHART = """
statechart: c
initial: waiting
states:
  waiting:
    tree: t
    on:
      t.success: done
      t.failure: failed
  done: {}
  failed: {}
"""


def test_a_state_ticks_its_tree_and_the_tree_result_is_an_event(tmp_path):
    tree = """
    tree: t
    root:
      sequence:
        memory: true
        children:
          - wait: 1s
          - do: [{increment: n}]
          - condition: "n == 1"
    """
    engine, rec, clock = build(tmp_path, TREE_CHART, tree)
    step(engine, clock, 0.9)
    assert engine.states() == {"c": "waiting"}
    assert engine.trees["t"].root.status.name == "RUNNING"
    step(engine, clock, 0.3)
    assert engine.states() == {"c": "done"}
    assert engine.runtime.blackboard["n"] == 1
    assert engine.trees["t"].root.status.name == "INVALID"    # stopped when the state was left


def test_timeout_retry_inverter_and_wait_until(tmp_path):
    tree = """
    tree: t
    root:
      sequence:
        memory: true
        children:
          - retry:
              attempts: 3
              child:
                sequence:
                  memory: true
                  children:
                    - do: [{increment: n}]
                    - condition: "n >= 3"
          - inverter:
              child: {condition: "n > 10"}
          - timeout:
              after: 0.5s
              child: {wait_until: "n > 10"}
    """
    engine, rec, clock = build(tmp_path, TREE_CHART, tree)
    step(engine, clock, 0.3)
    assert engine.runtime.blackboard["n"] == 3          # retried until the condition held
    assert engine.states() == {"c": "waiting"}          # wait_until is running
    step(engine, clock, 0.4)
    assert engine.states() == {"c": "failed"}           # the timeout read the sim clock


def test_parallel_and_tree_status_changes_are_traced(tmp_path):
    tree = """
    tree: t
    root:
      parallel:
        policy: all
        children:
          - wait: 0.2s
          - do: [{increment: n}]
    """
    engine, rec, clock = build(tmp_path, TREE_CHART, tree)
    step(engine, clock, 0.5)
    assert engine.states() == {"c": "done"}
    changes = [(e.data["node"], e.data["status"]) for e in rec.of("tree", "tree:t")]
    assert ("parallel", "RUNNING") in changes and ("parallel", "SUCCESS") in changes


def test_raise_action_and_runaway_loop_is_cut(tmp_path):
    chart = """
    statechart: c
    initial: a
    states:
      a:
        on:
          ping: {actions: [{increment: n}, {raise: ping}]}
          say: {actions: [{raise: ping}]}
    """
    engine, rec, clock = build(tmp_path, chart)
    from rosa.engine.messages import Say
    engine.runtime.bus.publish("say", Say(text="go"))
    step(engine, clock, 0.1)
    assert engine.runtime.blackboard["n"] == 1000
    assert any("a loop of raise actions" in e.data["message"] for e in rec.of("error"))
    step(engine, clock, 0.1)                            # and the loop still runs
    assert engine.ticks == 6


def test_expression_error_at_run_time_is_reported_not_raised(tmp_path):
    chart = """
    statechart: c
    initial: a
    states:
      a:
        on:
          utterance: {target: b, guard: "len(n) > 0"}
      b: {}
    """
    engine, rec, clock = build(tmp_path, chart)
    engine.runtime.bus.publish("utterance", Utterance(text="x"))
    step(engine, clock, 0.1)
    assert engine.states() == {"c": "a"}
    assert any("len" in e.data["message"] for e in rec.of("error"))


RETRY = """
statechart: c
initial: idle
states:
  idle:
    on: {wake_word: asking}
  asking:
    enter: [{set: {log: "=log + 'ask@' + str(round(now, 2)) + ' '"}}]
    after:
      2s:
        - {target: asking, guard: "n < 2", actions: [{increment: n}]}
        - {target: idle, actions: [{set: {log: "=log + 'gave up@' + str(round(now, 2))"}}]}
      5s: idle     # restarted on each re-entry too: never due while asking re-enters every 2 s
"""


def test_a_state_re_entering_itself_restarts_its_timeouts(tmp_path):
    engine, rec, clock = build(tmp_path, RETRY)
    engine.runtime.bus.publish("wake_word", Utterance(text="hey rosa"))
    engine.run(until=8.0, stop=False)       # ticks at exact multiples of the period
    assert engine.runtime.blackboard["log"] == "ask@0.0 ask@2.0 ask@4.0 gave up@6.0"
    assert engine.states() == {"c": "idle"}


def test_a_state_left_for_its_parent_restarts_and_one_not_left_keeps_its_timeouts(tmp_path):
    chart = """
    statechart: c
    initial: outer
    states:
      outer:
        initial: a
        after: {3s: done}            # outer is not left by a -> b: still due 3 s after entry
        on: {utterance: outer}       # leaves outer and enters it again: its 3 s restart
        states:
          a: {on: {wake_word: b}}
          b: {}
      done: {}
    """
    engine, rec, clock = build(tmp_path, chart)
    bus = engine.runtime.bus
    step(engine, clock, 1.0)
    bus.publish("wake_word", Utterance(text="hey rosa"))
    step(engine, clock, 1.5)
    assert engine.states() == {"c": "outer.b"}
    step(engine, clock, 0.6)                       # 3.1 s after outer was entered
    assert engine.states() == {"c": "done"}

    engine, rec, clock = build(tmp_path, chart)
    step(engine, clock, 2.0)
    engine.runtime.bus.publish("utterance", Utterance(text="again"))
    step(engine, clock, 2.0)                       # 4 s after start, 2 s after re-entry
    assert engine.states() == {"c": "outer.a"}
    step(engine, clock, 1.1)
    assert engine.states() == {"c": "done"}
