"""Hot reload: a valid edit takes effect while running; an invalid one keeps the old behaviour."""

from __future__ import annotations

import os

from helpers import engine_for, step, write
from rosa.engine.reload import Reloader

CHART = """
statechart: c
initial: a
states:
  a:
    tree: t
    on:
      say: b
  b:
    on:
      say: a
"""
TREE = """
tree: t
root:
  sequence:
    memory: false
    children:
      - do: [{increment: n}]
"""
WS = "workstation: r\nblackboard:\n  n: 0\ncharts: [c.yaml]\ntrees: [t.yaml]\n"


def edit(path, text):
    before = os.stat(path).st_mtime_ns
    write(path.parent, path.name, text)
    os.utime(path, ns=(before + 10**9, before + 10**9))


def setup(tmp_path):
    write(tmp_path, "c.yaml", CHART)
    tree = write(tmp_path, "t.yaml", TREE)
    engine, rec, clock = engine_for(write(tmp_path, "ws.yaml", WS))
    reloader = Reloader(engine, poll=0.1)
    engine.extra_tick.append(reloader)
    engine.start()
    return engine, rec, clock, tree


def test_invalid_edit_is_reported_and_the_old_tree_keeps_running(tmp_path):
    engine, rec, clock, tree = setup(tmp_path)
    step(engine, clock, 0.5)
    n = engine.runtime.blackboard["n"]
    assert n > 0
    edit(tree, TREE.replace("increment: n", "increment: m"))
    step(engine, clock, 0.5)
    reloads = rec.of("reload")
    assert len(reloads) == 1 and reloads[0].data["ok"] is False
    assert "t.yaml:6" in reloads[0].data["message"]
    assert "unknown blackboard key 'm'" in reloads[0].data["message"]
    assert "previous version keeps running" in reloads[0].data["message"]
    assert engine.runtime.blackboard["n"] >= n + 14        # still counting every tick


def test_valid_edit_replaces_the_tree_while_running(tmp_path):
    engine, rec, clock, tree = setup(tmp_path)
    step(engine, clock, 0.5)
    edit(tree, TREE.replace("increment: n", "increment: {key: n, by: 100}"))
    step(engine, clock, 0.5)
    assert rec.of("reload")[-1].data["ok"] is True
    before = engine.runtime.blackboard["n"]
    step(engine, clock, 0.1)
    assert engine.runtime.blackboard["n"] - before == 300


def test_chart_reload_keeps_the_active_state(tmp_path):
    from rosa.engine.messages import Say

    engine, rec, clock, tree = setup(tmp_path)
    engine.runtime.bus.publish("say", Say(text="x"))
    step(engine, clock, 0.2)
    assert engine.states() == {"c": "b"}
    edit(tmp_path / "c.yaml", CHART + "  c: {}\n")
    step(engine, clock, 0.3)
    assert rec.of("reload")[-1].data["ok"] is True
    assert engine.states() == {"c": "b"}
    assert "c" in engine.chart("c").spec.all_states
    engine.runtime.bus.publish("say", Say(text="x"))
    step(engine, clock, 0.1)
    assert engine.states() == {"c": "a"}                   # the new chart runs
    n = engine.runtime.blackboard["n"]
    step(engine, clock, 0.1)
    assert engine.runtime.blackboard["n"] > n              # and its state's tree too


def test_broken_yaml_in_a_chart_keeps_the_old_chart(tmp_path):
    engine, rec, clock, tree = setup(tmp_path)
    edit(tmp_path / "c.yaml", CHART + "  c: {on: [\n")
    step(engine, clock, 0.3)
    msg = rec.of("reload")[-1].data["message"]
    assert "c.yaml:" in msg and "YAML syntax error" in msg
    assert engine.states() == {"c": "a"}
