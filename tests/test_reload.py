"""Hot reload: a valid edit takes effect while running; an invalid one keeps the old behaviour."""

from __future__ import annotations

import os

import pytest
from helpers import engine_for, step, write
from rosa.engine.reload import Reloader
from test_limits import HOSTILE, assert_one_line_naming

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


@pytest.mark.parametrize("name", list(HOSTILE))
def test_a_hostile_edit_is_one_line_and_the_old_tree_keeps_running(name, tmp_path):
    engine, rec, clock, tree = setup(tmp_path)
    step(engine, clock, 0.5)
    n = engine.runtime.blackboard["n"]
    text, line, says = HOSTILE[name]
    before = os.stat(tree).st_mtime_ns
    tree.write_text(text, encoding="utf-8")
    os.utime(tree, ns=(before + 10**9, before + 10**9))
    step(engine, clock, 0.5)
    reloads = rec.of("reload")
    assert len(reloads) == 1 and reloads[0].data["ok"] is False
    message = reloads[0].data["message"]
    assert_one_line_naming(message, "t.yaml", line, says)
    assert "previous version keeps running" in message
    assert engine.runtime.blackboard["n"] >= n + 14        # the old tree still counts every tick


def test_a_chart_edited_to_hold_a_nul_byte_keeps_the_old_chart(tmp_path):
    engine, rec, clock, tree = setup(tmp_path)
    (tmp_path / "c.yaml").write_text(CHART.replace("initial: a", "initial: a\0"), "utf-8")
    os.utime(tmp_path / "c.yaml", ns=(10**18, 10**18))
    step(engine, clock, 0.3)
    reloads = rec.of("reload")
    assert len(reloads) == 1 and reloads[0].data["ok"] is False
    assert_one_line_naming(reloads[0].data["message"], "c.yaml", 3, "#x0000")
    assert engine.states() == {"c": "a"}
