"""Voice adaptation: a person reads sentences, and the recogniser then hears them better."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import numpy as np
import pytest
from helpers import skip_without_speech

skip_without_speech()

from helpers import REPO, engine_for, step, write  # noqa: E402
from rosa.engine.cli import main  # noqa: E402
from rosa.plugins.speech.adapt import SHAPE, AcousticModel, Enrolment, Voice, prompts  # noqa: E402
from rosa.plugins.speech.domain import LETTERS, load_domain  # noqa: E402
from rosa.plugins.speech.errors import SpeechError  # noqa: E402
from rosa.plugins.speech.stt import PocketsphinxRecognizer  # noqa: E402
from rosa.plugins.speech.testaudio import silence, speak, write_wav  # noqa: E402
from rosa.plugins.speech.vocab import build  # noqa: E402
from rosa.plugins.speech.voices import sentences_file, variances_file, voice_file, weights_file  # noqa: E402

VOICE = "en-029"          # the espeak-ng voice the bundled model hears worst
HELD_OUT = ["put the black A on the white B", "give me the white O",
            "move the black S over there", "pick up the black R", "place it next to the white T",
            "stack the white C on top of the black M"]


@pytest.fixture(scope="module")
def vocab():
    return build(load_domain(), LETTERS, "hey rosa")


@pytest.fixture(scope="module")
def enrolled(vocab, tmp_path_factory) -> Path:
    """The voice read 30 commands (none of HELD_OUT); its adapted means, written."""
    e = Enrolment(vocab)
    for j, text in enumerate(t for t in prompts(load_domain(), 36) if t not in HELD_OUT):
        clip = np.concatenate([silence(0.4), speak(text, VOICE, (140, 175, 210)[j % 3]), silence(0.4)])
        assert e.add(clip, text), text
        if len(e.sentences) == 30:
            break
    return e.adapt().write(tmp_path_factory.mktemp("voices") / "user-1.means")


def decode(recognizer: PocketsphinxRecognizer, text: str) -> str:
    recognizer.start()
    x = np.concatenate([silence(0.4), speak(text, VOICE), silence(0.4)])
    for k in range(0, len(x), 160):
        recognizer.feed(x[k:k + 160])
    return recognizer.finish().text


def word_errors(ref: str, hyp: str) -> int:
    import jiwer
    return round(jiwer.wer(ref.lower(), hyp.lower() or "<none>") * len(ref.split()))


@pytest.mark.slow
def test_after_enrolment_the_person_is_heard_with_fewer_errors(vocab, enrolled):
    plain = PocketsphinxRecognizer(vocab)
    adapted = PocketsphinxRecognizer(vocab)
    adapted.use_voice(enrolled)
    before = sum(word_errors(t, decode(plain, t)) for t in HELD_OUT)
    after = [decode(adapted, t) for t in HELD_OUT]
    errors = sum(word_errors(t, h) for t, h in zip(HELD_OUT, after))
    assert errors < before / 2, (before, list(zip(HELD_OUT, after)))
    assert sum(h == t for t, h in zip(HELD_OUT, after)) >= 3, after


@pytest.mark.slow
def test_a_voice_is_written_and_read_back(tmp_path, enrolled):
    voice = Voice.read(enrolled)
    assert voice.means.shape == SHAPE and voice.sentences == 30 and voice.frames > 1000
    again = Voice.read(voice.write(tmp_path / "copy.means"))
    assert np.allclose(again.means, voice.means, atol=1e-5)
    # the mixture weights, beside the means, as the model's sendump (-log in 0.1 steps)
    assert weights_file(tmp_path / "copy.means").is_file() and voice.weights.shape == (3, 128, 5126)
    assert np.allclose(again.weights, voice.weights, atol=0.06)
    own = AcousticModel().logw
    moved = np.abs(voice.weights - own).max(axis=(0, 1)) > 0.2
    assert 300 < moved.sum() < 5126, moved.sum()     # the states the readings were heard in
    # and the variances, beside them too
    assert variances_file(tmp_path / "copy.means").is_file() and voice.variances.shape == SHAPE
    assert np.allclose(again.variances, voice.variances, rtol=1e-5)
    assert np.all(voice.variances > 0.99e-4) and not np.allclose(voice.variances, AcousticModel().var)


def test_a_voice_widens_the_word_beam_and_costs_phones_unless_the_workstation_set_them(tmp_path, vocab):
    own = Voice(AcousticModel().means).write(tmp_path / "user-2.means")
    plain = PocketsphinxRecognizer(vocab)
    default = plain.decoder.config["fwdflatwbeam"]
    assert plain.decoder.config["pip"] == 1.0
    plain.use_voice(own)
    assert plain.decoder.config["mean"] == str(own)
    assert plain.decoder.config["fwdflatwbeam"] < default and plain.decoder.config["pip"] < 1.0
    plain.use_voice(None)                   # signed out: the model's own means and search
    assert plain.decoder.config["fwdflatwbeam"] == default and plain.decoder.config["pip"] == 1.0
    chosen = PocketsphinxRecognizer(vocab, options={"fwdflatwbeam": 1e-30, "pip": 0.5})
    chosen.use_voice(own)
    assert chosen.decoder.config["fwdflatwbeam"] == pytest.approx(1e-30)
    assert chosen.decoder.config["pip"] == pytest.approx(0.5)


def test_the_tied_states_read_are_kept_with_the_sentences(tmp_path, vocab):
    e = Enrolment(vocab)
    for text in ("put the black A on the white B", "give me the white O"):
        assert e.add(np.concatenate([silence(0.3), speak(text, VOICE), silence(0.3)]), text)
    assert all(len(s.states) > 20 for s in e.sentences)
    again = Enrolment(vocab)
    again.load(e.save(tmp_path / "user-4.sentences.npz"))
    assert [s.states for s in again.sentences] == [s.states for s in e.sentences]
    with np.load(tmp_path / "user-4.sentences.npz") as z:     # a file from before the weights
        np.savez(tmp_path / "old.npz", **{k: z[k] for k in z.files if k != "states"})
    old = Enrolment(vocab)
    old.load(tmp_path / "old.npz")
    assert [s.words for s in old.sentences] == [s.words for s in e.sentences]
    assert all(not s.states for s in old.sentences)


def test_a_broken_file_of_read_sentences_is_one_sentence_naming_it(tmp_path, vocab):
    bad = tmp_path / "user-3.sentences.npz"
    bad.write_bytes(b"not numpy")
    with pytest.raises(SpeechError, match="user-3.sentences.npz: not a file of read sentences"):
        Enrolment(vocab).load(bad)


def test_a_broken_voice_file_is_one_sentence_naming_it(tmp_path):
    bad = tmp_path / "user-3.means"
    bad.write_bytes(b"s3\nendhdr\n\x00\x01")
    with pytest.raises(SpeechError, match="user-3.means: not a Gaussian parameter file"):
        Voice.read(bad)


@pytest.mark.slow
def test_broken_weights_or_variances_are_one_sentence_naming_the_file(tmp_path, enrolled):
    means = tmp_path / "user-3.means"
    means.write_bytes(enrolled.read_bytes())
    weights_file(means).write_bytes(weights_file(enrolled).read_bytes()[:5000])
    with pytest.raises(SpeechError, match=r"user-3.sendump: not a file of mixture weights"):
        Voice.read(means)
    weights_file(means).unlink()
    variances_file(means).write_bytes(b"s3\nendhdr\n\x00\x01")
    with pytest.raises(SpeechError, match=r"user-3.var: not a Gaussian parameter file"):
        Voice.read(means)


def test_too_little_speech_is_refused_with_how_much_is_needed(vocab):
    e = Enrolment(vocab)
    e.add(np.concatenate([silence(0.3), speak("yes", VOICE), silence(0.3)]), "yes")
    with pytest.raises(SpeechError, match=r"too little speech to adapt to: .* at least 10 s needed"):
        e.adapt()


def test_a_word_the_recogniser_does_not_know_is_named(vocab):
    with pytest.raises(SpeechError, match="xylophone not in the recogniser's dictionary"):
        Enrolment(vocab).add(speak("pick up the xylophone"), "pick up the xylophone")


def signing_in(tmp_path: Path, settings: dict, people: list[str], states: str):
    """A workstation with a user store of ``people`` and the speech plugin (``settings`` on
    top of hearing WAVs, silently), run by a chart of ``states`` that starts at ``out``."""
    chart = write(tmp_path, "chart.yaml", "statechart: sign_in\ninitial: out\nstates:\n"
                  + textwrap.indent(textwrap.dedent(states).strip("\n"), "  ") + "\n")
    config = {"source": "wav", "tts": {"output": "none"}, **settings}
    seed = json.dumps([{"name": n} for n in people])
    return engine_for(write(tmp_path, "ws.yaml", f"""
        workstation: voice_test
        rate: 30
        plugins:
          - use: users
            config: {{path: ":memory:", seed: {seed}}}
          - use: rosa.plugins.speech.plugin:SpeechPlugin
            name: speech
            config: {json.dumps(config)}
        charts: [{chart.name}]
        """))


@pytest.mark.slow
def test_the_signed_in_person_is_recognised_with_their_voice(tmp_path, enrolled):
    voices = tmp_path / "voices"
    voices.mkdir()
    voice_file(voices, 1).write_bytes(enrolled.read_bytes())
    (voices / "user-2.means").write_text("not a voice")
    engine, recorder, clock = signing_in(tmp_path, {"voices": str(voices)}, ["Alice", "Bob"], """
          out:
            after: {1s: alice}
          alice:
            enter: [{user_signed_in: 1}]
            after: {1s: bob}
          bob:
            enter: [user_signed_out, {user_signed_in: 2}]
        """)
    engine.start()
    stt = engine.host.plugins["speech"].pipeline.stt
    step(engine, clock, 1.5)
    assert stt.voice == voice_file(voices, 1)
    step(engine, clock, 1.0)
    engine.stop()
    logs = [e.data.get("text", "") for e in recorder.events if e.kind == "log"]
    assert any("recognising user 1 with their adapted voice" in m for m in logs)
    assert any("user-2.means: not a Gaussian parameter file" in m and "recognising without it" in m
               for m in logs)
    assert stt.voice is None
    assert engine.host.status["speech"] == "ok"


@pytest.mark.slow
def test_enrol_from_the_command_line(tmp_path, capsys):
    readings = tmp_path / "readings"
    for j, text in enumerate(prompts(load_domain(), 12)):
        write_wav(readings / f"s{j:02d}.wav", speak(text, VOICE))
        (readings / f"s{j:02d}.txt").write_text(text + "\n")
    enrol = ["speech", "enrol", "5", str(readings), "--voices", str(tmp_path / "v")]
    assert main(enrol) == 0
    assert "user 5: adapted from 12 sentences (" in capsys.readouterr().out
    assert Voice.read(tmp_path / "v" / "user-5.means").sentences == 12
    assert main(enrol) == 0                     # more readings add to the voice
    assert "adapted from 24 sentences, 12 of them from before" in capsys.readouterr().out
    assert main([*enrol, "--fresh"]) == 0
    assert "adapted from 12 sentences (" in capsys.readouterr().out
    (readings / "s03.txt").unlink()
    assert main(["speech", "enrol", "5", str(readings)]) == 2
    assert "s03.wav: no s03.txt beside it with the words read" in capsys.readouterr().err


def test_prompts_name_letters_in_capitals(capsys):
    assert main(["speech", "prompts", "30"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 30 and len(set(lines)) > 20
    assert any(w in LETTERS for line in lines for w in line.split())


@pytest.mark.slow
def test_at_ws2_a_new_person_reads_the_screen_aloud_and_the_robot_learns_their_voice(tmp_path):
    from rosa.engine.clock import SimClock
    from rosa.engine.loop import Engine
    from rosa.engine.messages import Attention, Face
    from rosa.engine.workstation import load_workstation
    from rosa.plugins.speech.messages import AudioFile
    from rosa.plugins.users.messages import FormInput

    clock = SimClock()
    voices = tmp_path / "voices"
    loaded = load_workstation(REPO / "workstations/ws2.yaml", clock, overrides={
        "users": {"path": str(tmp_path / "users.sqlite")},
        "speech": {"source": "wav", "voices": str(voices), "tts": {"output": "none"}}})
    engine = Engine(loaded)
    bus = engine.runtime.bus
    screens: list[str] = []
    readings = []
    bus.subscribe("screen", lambda topic, m: screens.append(m.text))
    bus.subscribe("voice_reading", lambda topic, m: readings.append(m))
    engine.start()
    engine.runtime.blackboard.set("voice_sentences", 12)
    embedding = tuple(float(i % 5) / 5 for i in range(128))
    landmarks = ((330, 140), (370, 140), (350, 160), (335, 180), (365, 180))
    head = {"yaw": 0.0}
    said = set()

    def run(seconds):
        for k in range(round(seconds * 30)):
            clock.advance(1 / 30)
            if k % 3 == 0:
                bus.publish("attention", Attention(person_id=1, score=0.9, attentive=True,
                                                   head_yaw=head["yaw"]))
            if k % 6 == 1:
                bus.publish("face", Face(box=(310, 110, 390, 200), identity=-1, embedding=embedding,
                                         landmarks=landmarks))
            shown = screens[-1] if screens else ""
            quiet = engine.runtime.blackboard["speech_state"] != "speaking"
            if shown.startswith("Please read aloud: ") and quiet and (len(screens), shown) not in said:
                said.add((len(screens), shown))       # when the robot is quiet, the person reads
                                                      # what the screen shows
                text = shown.removeprefix("Please read aloud: ")
                wav = write_wav(tmp_path / f"reading{len(said)}.wav", speak(text, VOICE))
                bus.publish("audio_file", AudioFile(str(wav)))
            engine.tick()

    run(3.0)
    bus.publish("form", FormInput(field="name", value="Dana"))
    run(1.0)
    head["yaw"] = 30.0
    run(1.0)
    head["yaw"] = -30.0
    run(1.0)
    assert engine.states() == {"registration": "voice.reading"}
    for _ in range(40):
        run(2.0)
        if engine.states()["registration"] == "signed_in":
            break
    dana = engine.host.plugins["users"].store.by_name("Dana")
    assert engine.states() == {"registration": "signed_in"}
    engine.stop()                      # leaves every state: signs Dana out
    assert sum(r.accepted for r in readings) == 12
    assert Voice.read(voice_file(voices, dana.id)).sentences == 12
    learnt_on = Enrolment(engine.host.plugins["speech"].pipeline.vocab)   # as WS1 will
    learnt_on.load(sentences_file(voices, dana.id))
    assert len(learnt_on.sentences) == 12


@pytest.mark.slow
def test_the_signed_in_person_s_voice_is_learnt_further_from_their_commands(tmp_path, enrolled):
    from rosa.plugins.speech.messages import AudioFile
    commands = ["give me the black C", "put the white O next to the black R", "pick up the black S",
                "stack the white T on the black A", "move the black M over there",
                "place it on top of the white U", "give me the white B"]
    for j, text in enumerate(commands):
        write_wav(tmp_path / f"c{j}.wav", speak(text, VOICE, 140))
    settings = {"voices": str(tmp_path / "voices"), "wake": {"required": False},
                "adapt": {"every": 6, "min_confidence": 0.0}}
    engine, recorder, clock = signing_in(tmp_path, settings, ["Alice"], """
          out:
            after: {0.5s: alice}
          alice:
            enter: [{user_signed_in: 1}]
        """)
    voice_file(tmp_path / "voices", 1).parent.mkdir()
    voice_file(tmp_path / "voices", 1).write_bytes(enrolled.read_bytes())    # enrolled before
    engine.start()
    step(engine, clock, 1.0)
    stt = engine.host.plugins["speech"].pipeline.stt
    at_sign_in = stt.decoder
    for j in range(len(commands)):
        engine.runtime.bus.publish("audio_file", AudioFile(str(tmp_path / f"c{j}.wav")))
        step(engine, clock, 5.0)
    engine.stop()
    logs = [e.data.get("text", "") for e in recorder.events if e.kind == "log"]
    assert any("learnt the voice of user 1 from 6 sentences" in m for m in logs), logs
    assert stt.voice == voice_file(tmp_path / "voices", 1)
    assert stt.decoder is not at_sign_in                # the voice learnt anew is in use
    assert sentences_file(tmp_path / "voices", 1).is_file()


@pytest.mark.slow
def test_one_person_s_readings_never_count_for_the_next(tmp_path):
    from rosa.plugins.speech.messages import AudioFile
    write_wav(tmp_path / "reading.wav", speak("give me the black C", VOICE))
    engine, recorder, clock = signing_in(tmp_path, {"voices": str(tmp_path / "voices")}, [], """
          out:
            after: {0.5s: first}
          first:
            enter: [{speech_read: {text: "give me the black C", user_id: 1}}]
            after: {4s: second}
          second:
            enter: [{speech_read: {text: "give me the black C", user_id: 2}}, {speech_adapt: 2}]
        """)
    got = []
    engine.runtime.bus.subscribe("voice_reading", lambda topic, m: got.append(m))
    engine.runtime.bus.subscribe("voice_adapted", lambda topic, m: got.append(m))
    engine.start()
    step(engine, clock, 1.0)
    engine.runtime.bus.publish("audio_file", AudioFile(str(tmp_path / "reading.wav")))
    step(engine, clock, 4.0)
    engine.stop()
    assert [type(m).__name__ for m in got] == ["VoiceReading", "VoiceAdapted"]
    assert got[0].accepted and got[0].sentences == 1
    assert got[1].user_id == 2 and "too little speech to adapt to: 0.0 s in 0 sentences" in got[1].error
    assert not (tmp_path / "voices").exists() or not list((tmp_path / "voices").iterdir())
