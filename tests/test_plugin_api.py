"""The plugin API (issue 19): a typed context, per-topic subscriptions under the watchdog,
and pluggy options the engine cannot honour refused at load, naming the plugin and hook."""

from __future__ import annotations

import sys

import pytest
from helpers import REPO, engine_for, step, write
from rosa.engine import PluginContext
from rosa.engine.clock import SimClock
from rosa.engine.errors import ConfigError, PluginError
from rosa.engine.loop import Engine
from rosa.engine.messages import Say
from rosa.engine.workstation import load_workstation

PLUGINS = """
import time

from rosa.engine import PluginContext, hookimpl


class Listener:
    '''Hears ``say`` through a per-topic subscription; ``seconds``: blocks that long on
    the first one; ``raises``: fails on it.'''

    def __init__(self):
        self.heard = []
        self.config = {}
        self.simulated = None

    @hookimpl
    def rosa_config_schema(self):
        return {"type": "object", "additionalProperties": False,
                "properties": {"seconds": {"type": "number"}, "raises": {"type": "boolean"}}}

    @hookimpl
    def rosa_configure(self, config, context: PluginContext):
        self.config, self.context = config, context

    @hookimpl
    def rosa_start(self, context: PluginContext):
        self.simulated = context.simulated
        context.error("camera lost once; retrying")
        context.emit("pointing", cell=[3, 4])

    @hookimpl
    def rosa_subscriptions(self):
        return {"say": self.on_say}

    def on_say(self, message):
        self.heard.append(message.text)
        if self.config.get("raises"):
            raise RuntimeError("cannot hear " + message.text)
        if len(self.heard) == 1:
            time.sleep(self.config.get("seconds", 0))


class Both(Listener):
    @hookimpl
    def rosa_message(self, topic, message):
        self.heard.append(message.text)


class Wrapped:
    @hookimpl(%(option)s=True)
    def rosa_tick(self, now):
        yield
"""

SCENE = REPO / "scenes/ws1_table.yaml"

WS = """
workstation: api
watchdog: {budget: 0.2s}
plugins:
  - use: api_plugins:Listener
    name: ears
  - use: api_plugins:Listener
    name: broken
    config: {raises: true}
  - use: api_plugins:Listener
    name: slow
    config: {seconds: 1.0}
"""


@pytest.fixture
def plugins(tmp_path, monkeypatch):
    def make(option: str = "wrapper"):
        write(tmp_path / "site", "api_plugins.py", PLUGINS % {"option": option})
        monkeypatch.syspath_prepend(str(tmp_path / "site"))
        sys.modules.pop("api_plugins", None)
    yield make
    sys.modules.pop("api_plugins", None)


def test_per_topic_subscribers_hear_their_topic_and_fail_alone_under_the_watchdog(tmp_path, plugins):
    plugins()
    engine, rec, clock = engine_for(write(tmp_path, "ws.yaml", WS))
    engine.start()
    for text in ("hello", "again"):
        engine.runtime.bus.publish("say", Say(text=text))
        step(engine, clock, 0.1)
    ears, broken, slow = (engine.host.plugins[n] for n in ("ears", "broken", "slow"))
    assert ears.heard == ["hello", "again"]
    assert engine.host.status["ears"] == "ok"
    assert engine.host.status["broken"] == ("failed in rosa_subscriptions (say: on_say): "
                                            "RuntimeError: cannot hear hello")
    assert broken.heard == ["hello"]                     # not called once it failed
    assert engine.host.status["slow"] == ("failed in rosa_subscriptions (say: on_say): "
                                          "rosa_subscriptions (say: on_say) took more than 0.2 s")
    assert any("emergency stop: plugin 'slow' did not return from rosa_subscriptions (say: on_say)"
               in e.data["message"] for e in rec.of("error", "engine"))
    engine.stop()


def test_the_context_says_the_clock_is_simulated_and_reports_to_the_trace(tmp_path, plugins):
    plugins()
    engine, rec, clock = engine_for(write(tmp_path, "ws.yaml", WS))
    engine.start()
    ears = engine.host.plugins["ears"]
    assert isinstance(ears.context, PluginContext)     # the engine's has all it promises
    assert ears.simulated is True
    assert [e.data["message"] for e in rec.of("error", "plugin:ears")] == [
        "camera lost once; retrying"]
    assert [e.data for e in rec.of("pointing", "plugin:ears")] == [{"cell": [3, 4]}]
    engine.stop()


@pytest.mark.parametrize("option", ["wrapper", "hookwrapper", "tryfirst", "trylast"])
def test_a_hookimpl_option_the_engine_does_not_honour_is_refused_at_load(tmp_path, plugins, option):
    plugins(option)
    ws = write(tmp_path, "ws.yaml", "workstation: w\nplugins:\n  - use: api_plugins:Wrapped\n")
    with pytest.raises(ConfigError) as info:
        load_workstation(ws, SimClock())
    message = str(info.value)
    assert message.startswith(f"{ws}:3: ")
    assert (f"plugin 'wrapped': rosa_tick is marked @hookimpl({option}=True), which the engine "
            f"does not honour") in message


# -- robot backends from the entry-point group rosa.robot_backends ------------------------

BACKEND = """
from rosa.plugins.robot.backend import Progress
from rosa.plugins.robot.backends import BackendSpec


class Blinky:
    '''A third party's robot: it blinks instead of moving, ``blinks`` times an action.'''

    name = "blinky"

    def __init__(self, scene, blinks):
        self.scene, self.blinks, self.done = scene, blinks, []

    def start(self): pass
    def stop(self): pass
    def abort(self, now): pass
    def measured_cubes(self): return None

    def begin(self, action, now):
        self.done.append(f"{action.mode} x{self.blinks}")

    def step(self, now):
        return Progress(done=True)


BACKEND = BackendSpec({"type": "object", "additionalProperties": False, "required": ["blinks"],
                       "properties": {"blinks": {"type": "integer", "minimum": 1}}},
                      lambda scene, options: Blinky(scene, **options))
"""

ROBOT_WS = f"""
workstation: blink
plugins:
  - use: robot
    config:
      backend: %(backend)s
      scene: {SCENE}
      %(options)s
charts: [c.yaml]
"""
GREET = """
statechart: c
initial: a
states:
  a:
    enter: [{publish: {topic: robot_action, message: {mode: greet}}}]
"""


@pytest.fixture
def blinky(tmp_path, monkeypatch):
    """A backend installed at run time: a distribution with a rosa.robot_backends entry point."""
    site = tmp_path / "site"
    write(site, "blinky_backend.py", BACKEND)
    dist = site / "blinky-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: blinky\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[rosa.robot_backends]\nblinky = blinky_backend:BACKEND\n")
    monkeypatch.syspath_prepend(str(site))
    write(tmp_path, "c.yaml", GREET)
    yield lambda backend, options: write(tmp_path, "ws.yaml", ROBOT_WS % {
        "backend": backend, "options": options})
    sys.modules.pop("blinky_backend", None)


def test_a_robot_backend_installed_by_a_third_party_runs_with_its_own_options(blinky):
    engine, rec, clock = engine_for(blinky("blinky", "blinky: {blinks: 3}"))
    engine.start()
    step(engine, clock, 0.2)
    robot = engine.host.plugins["robot"]
    assert robot.backend.name == "blinky" and robot.backend.done == ["greet x3"]
    assert engine.runtime.blackboard["robot_state"].state == "ready"
    engine.stop()


@pytest.mark.parametrize("backend, options, says", [
    ("mujco", "", "config.backend: expected one of blinky, dryrun, mujoco, rtde, got 'mujco' "
                  "(did you mean 'mujoco'?)"),
    ("blinky", "blinky: {blinks: 3, blink: 3}",
     "config.blinky.blink: unknown key 'blink' (did you mean 'blinks'?)"),
    ("blinky", "", "the blinky backend needs 'blinky: {blinks: ...}'"),
])
def test_a_robot_backend_config_error_names_the_file_and_the_installed_backends(
        blinky, backend, options, says):
    ws = blinky(backend, options)
    with pytest.raises(ConfigError) as info:
        load_workstation(ws, SimClock())
    assert str(info.value).startswith(f"{ws}:")
    assert says in str(info.value)


def test_rosa_message_beside_per_topic_subscribers_is_refused_not_left_silent(tmp_path, plugins):
    plugins()
    loaded = load_workstation(write(tmp_path, "ws.yaml", "workstation: w\nplugins:\n"
                                    "  - use: api_plugins:Both\n"), SimClock())
    with pytest.raises(PluginError, match="plugin 'both': rosa_message would never run, since "
                                          "rosa_subscriptions gives a function per topic"):
        Engine(loaded)
