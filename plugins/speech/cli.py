"""``rosa-engine speech``: train the NLU, check a domain, transcribe a WAV file, speak a text.

    rosa-engine speech train [DOMAIN.yaml] [--sentences FILE]
    rosa-engine speech check [DOMAIN.yaml] [--wake "hey rosa"]
    rosa-engine speech understand "put the black A on the white B"
    rosa-engine speech transcribe FILE.wav [--no-wake] [--user ID]
    rosa-engine speech say "Hello Alice" [--voice en-gb] [--wav out.wav]
    rosa-engine speech prompts [N] [--seed S]
    rosa-engine speech enrol USER_ID FOLDER [--voices DIR] [--fresh]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from rosa.engine.errors import RosaError

from .domain import DEFAULT_DOMAIN, LETTERS, load_domain


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="rosa-engine speech", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    t = sub.add_parser("train", help="generate the training sentences and train the NLU")
    t.add_argument("domain", nargs="?", default=str(DEFAULT_DOMAIN))
    t.add_argument("--sentences", help="also write the generated sentences to this file")
    c = sub.add_parser("check", help="check a domain file and its pronunciations")
    c.add_argument("domain", nargs="?", default=str(DEFAULT_DOMAIN))
    c.add_argument("--wake", default="hey rosa")
    u = sub.add_parser("understand", help="print the intent of a sentence")
    u.add_argument("text")
    r = sub.add_parser("transcribe", help="run a WAV file through the whole pipeline")
    r.add_argument("wav")
    r.add_argument("--no-wake", action="store_true", help="do not wait for the wake word")
    r.add_argument("--user", type=int, help="recognise with this user's voice adaptation")
    r.add_argument("--voices", help="where voice adaptations are kept (as for enrol)")
    s = sub.add_parser("say", help="speak a text with espeak-ng")
    s.add_argument("text")
    s.add_argument("--voice", default="en-us")
    s.add_argument("--wav", help="write 16 kHz audio to this file instead of playing it")
    p = sub.add_parser("prompts", help="sentences for a person to read out for enrolment")
    p.add_argument("n", nargs="?", type=int, default=40)
    p.add_argument("--seed", type=int, default=7)
    e = sub.add_parser("enrol", help="adapt the recogniser to a person's voice from WAV files "
                                     "they read out (each NAME.wav with NAME.txt beside it)")
    e.add_argument("user", type=int, help="the person's user id (rosa-engine users list)")
    e.add_argument("folder")
    e.add_argument("--voices", help="where voice adaptations are kept; default: "
                                    "$XDG_DATA_HOME/rosa/voices")
    e.add_argument("--fresh", action="store_true",
                   help="forget what the voice was learnt from before (by default these "
                        "readings are added to it)")
    e.add_argument("--tau", type=float, default=None,
                   help="how many frames of their own a Gaussian needs to move halfway to this "
                        "voice (default 1; more: a more cautious adaptation)")
    e.add_argument("--denoise", type=float, default=None,
                   help="noise suppression as in the workstation's stt.denoise (default 2.5)")
    args = ap.parse_args(argv)
    try:
        return {"train": _train, "check": _check, "understand": _understand,
                "transcribe": _transcribe, "say": _say, "prompts": _prompts,
                "enrol": _enrol}[args.command](args)
    except RosaError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def _train(args: argparse.Namespace) -> int:
    from .understanding.train import train
    domain = load_domain(args.domain)
    out = train(domain, sentences_file=Path(args.sentences) if args.sentences else None)
    print(f"trained {out} ({out.stat().st_size // 1024} KiB)")
    return 0


def _check(args: argparse.Namespace) -> int:
    from .recognition.vocab import build
    from .understanding.train import load, model_file, sentence_count
    domain = load_domain(args.domain)
    voc = build(domain, LETTERS, args.wake, where=args.domain)
    load(domain)                      # says how to train it if it is missing or stale
    print(f"{args.domain}: {len(domain.intents)} intents ({len(domain.commands)} cube operations), "
          f"{len(voc.words)} words, all pronounceable; NLU trained on "
          f"{sentence_count(model_file(domain))} sentences")
    return 0


def _understand(args: argparse.Namespace) -> int:
    from .understanding.train import load
    u = load(load_domain())(args.text)
    print(json.dumps({"name": u.name, "confidence": u.confidence, "entities": u.entities}))
    return 0


def _transcribe(args: argparse.Namespace) -> int:
    from .config import merged
    from .listening.audio import FRAME_S, frames_of, read_wav
    from .pipeline import assemble
    from .tts import MicGate
    from .understanding.train import load
    c = merged({"wake": {"required": not args.no_wake}})
    samples = read_wav(args.wav)
    import numpy as np
    samples = np.concatenate([samples, np.zeros(16000, np.int16)])

    def show(topic: str, m) -> None:
        print(f"{topic}: {json.dumps(m.to_dict())}")

    pipe = assemble(c, load(load_domain()), LETTERS, MicGate(), show)
    if args.user is not None:
        from .adaptation.voices import voice_file
        from .errors import SpeechError
        path = voice_file(_voices(args), args.user)
        if not path.is_file():
            raise SpeechError(f"user {args.user} has no voice adaptation at {path}: "
                              "rosa-engine speech enrol")
        pipe.use_voice(path)
    for f in frames_of(samples, 0.0):
        pipe.process([f])
        pipe.tick(f.t + FRAME_S)
    return 0


def _say(args: argparse.Namespace) -> int:
    from rosa.engine.messages import Say

    from .testaudio import speak, write_wav
    from .tts import Speaker
    if args.wav:
        write_wav(args.wav, speak(args.text, args.voice))
        return 0
    Speaker(args.voice, sync=True).say(Say(text=args.text), 0.0)
    return 0


def _prompts(args: argparse.Namespace) -> int:
    from .adaptation.adapt import prompts
    for line in prompts(load_domain(), args.n, args.seed):
        print(line)
    return 0


def _enrol(args: argparse.Namespace) -> int:
    from .adaptation.adapt import Enrolment
    from .adaptation.voices import learn, learn_on
    from .config import DEFAULTS
    from .errors import SpeechError
    from .listening.audio import read_wav
    from .listening.denoise import suppress
    from .recognition.vocab import build
    folder = Path(args.folder)
    wavs = sorted(folder.glob("*.wav")) if folder.is_dir() else []
    if not wavs:
        raise SpeechError(f"{folder}: no .wav files to enrol from")
    denoise = DEFAULTS["stt"]["denoise"] if args.denoise is None else args.denoise
    enrolment = Enrolment(build(load_domain(), LETTERS, DEFAULTS["wake"]["phrase"]))
    voices = _voices(args)
    before = 0
    if not args.fresh and learn_on(enrolment, voices, args.user):
        before = len(enrolment.sentences)
    for wav in wavs:
        txt = wav.with_suffix(".txt")
        if not txt.is_file():
            raise SpeechError(f"{wav}: no {txt.name} beside it with the words read")
        text = " ".join(txt.read_text(encoding="utf-8").split())
        try:
            ok = enrolment.add(suppress(read_wav(wav), denoise), text)
        except SpeechError as exc:
            raise SpeechError(f"{txt}: {exc}") from None
        if not ok:
            print(f"{wav.name}: the words could not be found in the audio; left out", file=sys.stderr)
    voice, out = learn(enrolment, voices, args.user, args.tau)
    earlier = f", {before} of them from before" if before else ""
    print(f"user {args.user}: adapted from {voice.sentences} sentences{earlier} "
          f"({voice.frames / 100:.0f} s of speech), written to {out}")
    return 0


def _voices(args: argparse.Namespace) -> Path:
    """The folder of voices given with ``--voices``, else the one the plugin uses by default."""
    from .adaptation.voices import default_folder
    return Path(args.voices) if args.voices else default_folder()
