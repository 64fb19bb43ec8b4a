"""Plugins: discovery by entry point and dotted path, hooks, and isolation of a failing one."""

from __future__ import annotations

import sys
import textwrap

from helpers import engine_for, step, write

WS = """
workstation: test
blackboard:
  n: 0
plugins:
  - use: sample_plugins:Greeter
    config: {greeting: Welcome}
  - use: sample_plugins:Crasher
charts: [main.yaml]
trees: [work.yaml]
run_trees: [work]
"""
CHART = """
statechart: main
initial: a
states:
  a:
    enter:
      - greet_user: Alice
    on:
      go: b
  b:
    enter:
      - explode
      - increment: n
    on:
      go: a
"""
TREE = """
tree: work
root:
  sequence:
    memory: false
    children:
      - count_ticks: null
      - condition: "greeted_at_least(1)"
      - do:
          - raise: go
"""


def make(tmp_path):
    write(tmp_path, "main.yaml", CHART)
    write(tmp_path, "work.yaml", TREE)
    return engine_for(write(tmp_path, "ws.yaml", WS))


def test_plugin_action_condition_node_and_messages(tmp_path):
    engine, rec, clock = make(tmp_path)
    greeter = engine.host.plugins["greeter"]
    assert greeter.config == {"greeting": "Welcome"}
    step(engine, clock, 0.2)
    assert greeter.started
    assert greeter.greeted >= 1                      # the chart's action ran
    assert greeter.ticks >= 1                        # the plugin's tree leaf ticked
    assert ("say", "Welcome Alice") in greeter.messages   # rosa_message got the bus message
    engine.stop()
    assert greeter.stopped


def test_a_plugin_that_raises_is_isolated_and_the_loop_goes_on(tmp_path):
    write(tmp_path, "main.yaml", CHART.replace("      - explode\n", ""))
    write(tmp_path, "work.yaml", TREE)
    engine, rec, clock = engine_for(write(tmp_path, "ws.yaml", WS))
    step(engine, clock, 1.0)
    failures = rec.of("plugin", "crasher")
    assert len(failures) == 1                        # reported once
    assert "ZeroDivisionError" in failures[0].data["message"]
    assert "crasher" in engine.host.failed
    assert engine.host.status["crasher"].startswith("failed in")
    assert engine.host.status["greeter"] == "ok"
    ticks = engine.ticks
    step(engine, clock, 1.0)
    assert engine.ticks == ticks + 30                # still ticking
    assert engine.host.plugins["crasher"].ticks == 3  # skipped since it failed


def test_a_plugin_action_that_raises_fails_the_action_not_the_chart(tmp_path):
    engine, rec, clock = make(tmp_path)
    step(engine, clock, 0.5)
    errors = [e.data["message"] for e in rec.of("error")]
    assert any("explode" in m and "blew up" in m for m in errors)
    assert engine.host.status["crasher"].startswith("failed in action explode")
    assert any("skipped: plugin 'crasher' has failed" in m for m in errors)
    assert engine.runtime.blackboard["n"] >= 2       # the actions after it still ran
    # the chart kept cycling between a and b
    assert len([e for e in rec.of("enter") if e.data["state"] == "b"]) >= 2


def test_entry_point_discovery(tmp_path, monkeypatch):
    site = tmp_path / "site"
    write(site, "ep_demo_plugin.py", """
        from rosa.engine import hookimpl

        class Plugin:
            @hookimpl
            def rosa_conditions(self):
                return {"always": lambda: True}
        """)
    dist = site / "ep_demo-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: ep-demo\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text(textwrap.dedent("""
        [rosa.plugins]
        demo = ep_demo_plugin:Plugin
        """))
    monkeypatch.syspath_prepend(str(site))
    write(tmp_path, "c.yaml", """
        statechart: c
        initial: x
        states:
          x: {on: {say: {target: y, guard: "always()"}}}
          y: {}
        """)
    ws = write(tmp_path, "ws.yaml", "workstation: ep\nplugins:\n  - use: demo\ncharts: [c.yaml]\n")
    engine, rec, clock = engine_for(ws)
    assert "demo" in engine.host.plugins
    from rosa.engine.messages import Say
    engine.start()
    engine.runtime.bus.publish("say", Say(text="hi"))
    step(engine, clock, 0.1)
    assert engine.states() == {"c": "y"}
    sys.modules.pop("ep_demo_plugin", None)


def test_two_workstations_do_not_share_state(tmp_path):
    a, _, ca = make(tmp_path)
    b, _, cb = make(tmp_path)
    step(a, ca, 0.5)
    assert a.runtime.blackboard["n"] > 0
    assert b.runtime.blackboard["n"] == 0
    assert a.host.plugins["greeter"] is not b.host.plugins["greeter"]
