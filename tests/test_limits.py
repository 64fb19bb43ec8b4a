"""Hostile or broken input (engine/limits.py): refused at once, in one line naming file and line.

Each file below once hung the reader, exhausted memory or ended in a traceback.  Now each is
one message naming the file, the line where there is one, and the bound it went over, when
the workstation loads, under ``rosa-engine check`` and with ``--scenario``.  test_reload.py
reloads the same files into a running workstation.
"""

from __future__ import annotations

import pytest
from helpers import REPO, write
from rosa.engine.cli import main
from rosa.engine.clock import SimClock
from rosa.engine.errors import ConfigError, ConfigErrors
from rosa.engine.limits import MAX_FILE_BYTES, MAX_YAML_DEPTH
from rosa.engine.workstation import load_workstation
from rosa.engine.yamlfile import parse_yaml

TREE = """\
tree: t
root:
  sequence:
    memory: false
    children:
      - condition: "n >= 0"
      - do: [{increment: n}]
"""
WS = "workstation: r\nblackboard:\n  n: 0\ncharts: [c.yaml]\ntrees: [t.yaml]\n"
CHART = "statechart: c\ninitial: a\nstates:\n  a:\n    tree: t\n"


def billion_laughs(levels: int = 9) -> str:
    """The classic alias bomb: nine lines that expand to 9**9 values."""
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]")
    return "\n".join(lines) + "\n"


def guard(expression: str) -> str:
    return TREE.replace('"n >= 0"', f'"{expression}"')


# name: (the text of t.yaml, the line the message names or None, what it says)
HOSTILE = {
    "NUL byte": (TREE.replace("memory: false", "memory: false\0"), 4, "#x0000"),
    "10 000 levels": ("tree: t\nroot: " + "[" * 10_000 + "]" * 10_000 + "\n", 2,
                      f"nested more than {MAX_YAML_DEPTH} levels"),
    "alias bomb": (billion_laughs(), 6, "more than 100000 values once its aliases are expanded"),
    "50 MB": (TREE + "#" * (50 * 2**20) + "\n", None, f"the limit is {MAX_FILE_BYTES} bytes"),
    "5000 parens": (guard("(" * 5000 + "n" + ")" * 5000 + " >= 0"), 6, "over the limit of 10000"),
    "'x' * 10**8": (guard("'x' * 10**8 == ''"), 6, "there is no power operator '**'"),
    "10**10**10": (guard("10**10**10 > 0"), 6, "there is no power operator '**'"),
    "'x' * 100000000": (guard("'x' * 100000000 == ''"), 6, "over the limit of 100000 items"),
    "'%999999999d' % 1": (guard("'%999999999d' % 1 == ''"), 6, "'%' is for numbers"),
}


def workstation(folder, tree: str):
    write(folder, "c.yaml", CHART)
    (folder / "t.yaml").write_text(tree, encoding="utf-8")
    return write(folder, "ws.yaml", WS)


def assert_one_line_naming(message: str, file: str, line: int | None, says: str) -> None:
    assert "\n" not in message.strip() and "Traceback" not in message
    assert says in message
    assert f"{file}:{line}:" in message if line else f"{file}: " in message


@pytest.mark.parametrize("name", list(HOSTILE))
def test_a_hostile_behaviour_file_is_one_message_with_file_and_line(name, tmp_path):
    text, line, says = HOSTILE[name]
    with pytest.raises((ConfigError, ConfigErrors)) as info:
        load_workstation(workstation(tmp_path, text), SimClock())
    assert_one_line_naming(str(info.value), "t.yaml", line, says)


@pytest.mark.parametrize("name", ["NUL byte", "alias bomb", "50 MB", "5000 parens"])
def test_check_says_what_is_wrong_in_one_line(name, tmp_path, capsys):
    text, line, says = HOSTILE[name]
    assert main(["check", str(workstation(tmp_path, text))]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:")
    assert_one_line_naming(err, "t.yaml", line, says)


@pytest.mark.parametrize("text, line, says", [
    ("scenario: s\nsteps: []\nexpect: [\0]\n", 3, "#x0000"),
    ("scenario: s\n" + billion_laughs(), 7, "aliases are expanded"),
    ("scenario: s\nsteps: " + "{a: " * 5000 + "1" + "}" * 5000 + "\n", 2, "nested more than"),
], ids=["NUL byte", "alias bomb", "5000 levels"])
def test_a_hostile_scenario_is_one_message(text, line, says, tmp_path, capsys):
    scenario = tmp_path / "s.yaml"
    scenario.write_text(text, encoding="utf-8")
    code = main([str(REPO / "workstations/ws1.yaml"), "--scenario", str(scenario),
                 "--view", "none"])
    assert code == 2
    assert_one_line_naming(capsys.readouterr().err.strip(), "s.yaml", line, says)


# -- the YAML reader on its own ----------------------------------------------------------

@pytest.mark.parametrize("text, line, says", [
    ("a: &x [1, *x]\n", 1, "the alias *x is used inside the value it names"),
    ("a: 1\nb: 1" + "0" * 5000 + "\n", 2, "cannot read the value '10000"),
    ("a: 1\nb: 0x" + "f" * 500 + "\n", 2, "is too large"),
    ("a: 1\nwhen: 2001-13-45\n", 2, "month must be in 1..12"),
    ("a: 1\nb: !!float x\n", 2, "could not convert"),
    ("a: 1\nb: \x07\n", 2, "the character #x0007 at column 4 is not allowed"),
], ids=["recursive alias", "5000 digits", "500 hex digits", "bad date", "bad float", "BEL"])
def test_values_the_reader_cannot_take_are_config_errors(text, line, says):
    with pytest.raises(ConfigError) as info:
        parse_yaml(text, "f.yaml")
    assert_one_line_naming(str(info.value), "f.yaml", line, says)


def test_a_file_that_is_not_utf8_names_its_line(tmp_path):
    ws = workstation(tmp_path, "")
    (tmp_path / "t.yaml").write_bytes(b"tree: t\nroot: caf\xe9\n")
    with pytest.raises((ConfigError, ConfigErrors)) as info:
        load_workstation(ws, SimClock())
    assert_one_line_naming(str(info.value), "t.yaml", 2, "not UTF-8")


def test_aliases_and_nesting_within_the_bounds_still_load():
    data = parse_yaml("m: &m {x: 1}\nn: *m\ndeep: " + "[" * (MAX_YAML_DEPTH - 1) + "]" *
                      (MAX_YAML_DEPTH - 1) + "\n")
    assert data["n"] == {"x": 1}
    assert parse_yaml(billion_laughs(levels=5))["a4"][0][0][0][0] == ["lol"] * 9


# -- the bus ------------------------------------------------------------------------------

@pytest.mark.slow
def test_a_flood_of_messages_is_bounded_dropped_with_a_log_and_never_drops_a_stop(tmp_path):
    """100 000 messages published at once: the queue keeps QUEUE_LIMIT, the rest are dropped
    and traced once, by topic; a tick delivers at most DRAIN_LIMIT of them; a stop sent into
    the full queue still reaches the robot."""
    from rosa.engine.limits import DRAIN_LIMIT, QUEUE_LIMIT
    from rosa.engine.loop import Engine
    from rosa.engine.messages import Attention, RobotAction
    from rosa.engine.trace import Recorder

    ws = (REPO / "workstations/ws1.yaml").read_text().replace("../", str(REPO) + "/")
    ws = ws.replace("config: {backend: mujoco,", "config: {backend: dryrun,")
    path = write(tmp_path, "ws1.yaml", ws)
    loaded = load_workstation(path, SimClock())
    rec = Recorder()
    loaded.runtime.trace.listen(rec)
    engine = Engine(loaded)
    engine.start()
    bus = engine.runtime.bus
    flood = Attention(person_id=5, score=0.1, attentive=False)
    queued = sum(bus.publish("attention", flood, "plugin:scene") for _ in range(100_000))
    assert queued < QUEUE_LIMIT and bus.transport.pending() == QUEUE_LIMIT
    assert bus.publish("robot_action", RobotAction(mode="abort"), "plugin:scene")   # a stop
    engine.tick()
    delivered = len(rec.of("message", "attention"))
    assert 0 < delivered <= DRAIN_LIMIT * 5          # the first drain and the settle passes
    dropped = [e.data["message"] for e in rec.of("error", "bus")]
    assert len(dropped) == 1 and f"dropped {100_000 - queued} on attention" in dropped[0]
    for _ in range(QUEUE_LIMIT // DRAIN_LIMIT + 1):
        engine.tick()
    assert [e.data["message"].mode for e in rec.of("message", "robot_action")][-1] == "abort"
    engine.stop()
