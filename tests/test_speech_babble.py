"""Commands spoken while other people talk behind the user (babble): the VAD hears their
talk as speech too, so the endpointer weighs the voice against the room's background."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import skip_without_speech

skip_without_speech()

from rosa.plugins.speech.audio import FRAME_S, Frame, frames_of  # noqa: E402
from rosa.plugins.speech.config import merged  # noqa: E402
from rosa.plugins.speech.domain import load_domain  # noqa: E402
from rosa.plugins.speech.nlu import train as nlu_train  # noqa: E402
from rosa.plugins.speech.pipeline import assemble  # noqa: E402
from rosa.plugins.speech.testaudio import babble, mix, silence, speak, speech_end  # noqa: E402
from rosa.plugins.speech.tts import MicGate  # noqa: E402
from rosa.plugins.speech.vad import Endpointer, EndpointerConfig, make_vad  # noqa: E402

LETTERS = sorted(set("ABCRSTEMOPU"))
LEAD = 8.5           # seconds of the room before the command: it is learnt (6 s) first


@pytest.fixture(scope="module")
def nlu():
    return nlu_train.load(load_domain())


@pytest.fixture(scope="module")
def room():
    return babble(16.0, talkers=6)


def heard(nlu, audio: np.ndarray, **vad):
    """The final utterances of ``audio`` through a fresh pipeline (no wake word), each with
    the time it was published."""
    got, clock = [], {"t": 0.0}
    pipe = assemble(merged({"wake": {"required": False}, "vad": vad}), nlu, LETTERS, MicGate(),
                    lambda topic, m: got.append((topic, m, clock["t"])))
    for f in frames_of(audio, 0.0):
        clock["t"] = f.t + FRAME_S
        pipe.process([f])
        pipe.tick(f.t + FRAME_S)
    return [(m, t) for topic, m, t in got if topic == "utterance" and m.final]


def in_babble(text: str, room: np.ndarray, snr: float) -> tuple[np.ndarray, float]:
    """``text`` said after LEAD seconds of babble, babble on after it; when the voice ends."""
    x = speak(text)
    clip = np.concatenate([silence(LEAD), x, silence(4.0)])
    return mix(clip, snr, noise=room), LEAD + speech_end(x)


@pytest.mark.slow
@pytest.mark.parametrize("text", ["put the black A on the white B", "give me the black P"])
def test_a_command_in_babble_ends_within_a_second_of_its_last_word(nlu, room, text):
    audio, end = in_babble(text, room, 10.0)
    after = [(m, t) for m, t in heard(nlu, audio) if m.end > LEAD + 0.2]      # the command's
    assert after, "the segment never ended"
    m, t = after[0]
    assert m.start < end < t <= end + 1.0


@pytest.mark.slow
@pytest.mark.parametrize("text", ["pick up the white C", "put the black A on the white B",
                                  "take the black T"])
def test_a_segment_in_babble_opens_before_the_first_word(room, text):
    """The voice must stand out of the babble to open a segment, and the stop at its start
    ("p", "t") is quieter than the vowel after it: the audio before the onset still reaches
    the recogniser."""
    audio, _ = in_babble(text, room, 10.0)
    x = speak(text)
    onset = LEAD + np.argmax(np.abs(x) > 0.02 * np.abs(x).max()) / 16000
    ep, starts = Endpointer(make_vad("silero")), []
    for f in frames_of(audio, 0.0):
        starts += [data[0].t for kind, data in ep(f) if kind == "start"]
    assert [t for t in starts if onset - 0.5 < t <= onset - 0.1], (onset, starts)


@pytest.mark.slow
def test_a_command_in_babble_at_20_db_is_heard_as_said(nlu, room):
    audio, _ = in_babble("pick up the white C", room, 20.0)
    assert [m.text for m, _ in heard(nlu, audio) if m.end > LEAD + 0.2] == ["pick up the white C"]


@pytest.mark.slow
@pytest.mark.parametrize("snr", [None, 10.0])
def test_in_a_quiet_room_or_steady_noise_nothing_changes(nlu, snr):
    """Between commands the VAD hears the pauses of a quiet room or of steady (pink) noise
    as such, so the room's level never decides a segment there."""
    x = speak("put the black A on the white B")
    audio = mix(np.concatenate([silence(2.0), x, silence(1.0), x, silence(1.5)]), snr, seed=3)
    assert [(m.text, m.start, m.end) for m, _ in heard(nlu, audio)] == \
           [(m.text, m.start, m.end) for m, _ in heard(nlu, audio, above_floor=0)]


class Always:
    """A VAD that hears speech in every frame, as in babble."""

    def __call__(self, samples):
        return 1.0

    def reset(self):
        pass


def test_a_talking_room_ends_a_segment_once_the_voice_no_longer_stands_out():
    ep = Endpointer(Always(), EndpointerConfig(above_floor=10.0, floor_hold=0.2))
    rng = np.random.default_rng(0)
    ends, t = [], 0.0
    for k in range(550):                  # 16.5 s: talk behind, twice a voice 20 dB above it
        loud = 250 <= k < 310 or 400 <= k < 450
        x = rng.normal(0, 1000 if loud else 100, 480).astype(np.int16)
        t = k * FRAME_S
        ends += [(t, data) for kind, data in ep(Frame(t, x)) if kind == "end"]
    # each voice ends its segment within a second, far from max_length
    for stop in (310 * FRAME_S, 450 * FRAME_S):
        assert [why for t, why in ends if stop < t <= stop + 1.0] == ["silence"], ends
    assert "max_length" not in [why for _, why in ends]
