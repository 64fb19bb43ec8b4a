"""The plugin API (issue 19): a typed context, per-topic subscriptions under the watchdog,
and pluggy options the engine cannot honour refused at load, naming the plugin and hook."""

from __future__ import annotations

import sys

import pytest
from helpers import engine_for, step, write
from rosa.engine.clock import SimClock
from rosa.engine.errors import ConfigError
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


class Wrapped:
    @hookimpl(%(option)s=True)
    def rosa_tick(self, now):
        yield
"""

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
    assert engine.host.status["broken"] == ("failed in rosa_subscriptions (on_say): "
                                            "RuntimeError: cannot hear hello")
    assert broken.heard == ["hello"]                     # not called once it failed
    assert engine.host.status["slow"] == ("failed in rosa_subscriptions (on_say): "
                                          "rosa_subscriptions (on_say) took more than 0.2 s")
    assert any("emergency stop: plugin 'slow' did not return from rosa_subscriptions (on_say)"
               in e.data["message"] for e in rec.of("error", "engine"))
    engine.stop()


def test_the_context_says_the_clock_is_simulated_and_reports_to_the_trace(tmp_path, plugins):
    plugins()
    engine, rec, clock = engine_for(write(tmp_path, "ws.yaml", WS))
    engine.start()
    assert engine.host.plugins["ears"].simulated is True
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
