"""Issue 5's end-to-end check: a spoken WAV command moves a cube in MuJoCo through the
interaction behaviours (wake word, listening, understood, executing)."""

from __future__ import annotations

import shutil

import pytest

pytest.importorskip("mujoco")
pytest.importorskip("pocketsphinx")

from helpers import REPO  # noqa: E402
from rosa.engine.cli import main  # noqa: E402

HERE = REPO / "tests" / "fixtures" / "speech"


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="espeak-ng is not installed")
def test_spoken_command_moves_the_black_c_to_the_user(capsys):
    code = main([str(HERE / "ws1_speech.yaml"), "--scenario", str(HERE / "spoken_command.yaml"),
                 "--view", "lines"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert 'wake_word heard "hey rosa"' in out
    assert "listening -> understood  (intent)" in out
    assert "expectations met" in out
