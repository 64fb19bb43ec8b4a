"""``rosa-engine speech``: train the NLU, check a domain, transcribe a WAV file, speak a text.

    rosa-engine speech train [DOMAIN.yaml] [--sentences FILE]
    rosa-engine speech check [DOMAIN.yaml] [--wake "hey rosa"]
    rosa-engine speech understand "put the black A on the white B"
    rosa-engine speech transcribe FILE.wav [--no-wake]
    rosa-engine speech say "Hello Alice" [--voice en-gb] [--wav out.wav]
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
    s = sub.add_parser("say", help="speak a text with espeak-ng")
    s.add_argument("text")
    s.add_argument("--voice", default="en-us")
    s.add_argument("--wav", help="write 16 kHz audio to this file instead of playing it")
    args = ap.parse_args(argv)
    try:
        return {"train": _train, "check": _check, "understand": _understand,
                "transcribe": _transcribe, "say": _say}[args.command](args)
    except RosaError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def _train(args: argparse.Namespace) -> int:
    from .nlu.train import train
    domain = load_domain(args.domain)
    out = train(domain, sentences_file=Path(args.sentences) if args.sentences else None)
    print(f"trained {out} ({out.stat().st_size // 1024} KiB)")
    return 0


def _check(args: argparse.Namespace) -> int:
    from .nlu.train import load, model_file, sentence_count
    from .vocab import build
    domain = load_domain(args.domain)
    voc = build(domain, LETTERS, args.wake, where=args.domain)
    load(domain)                      # says how to train it if it is missing or stale
    print(f"{args.domain}: {len(domain.intents)} intents ({len(domain.commands)} cube operations), "
          f"{len(voc.words)} words, all pronounceable; NLU trained on "
          f"{sentence_count(model_file(domain))} sentences")
    return 0


def _understand(args: argparse.Namespace) -> int:
    from .nlu.train import load
    u = load(load_domain())(args.text)
    print(json.dumps({"name": u.name, "confidence": u.confidence, "entities": u.entities}))
    return 0


def _transcribe(args: argparse.Namespace) -> int:
    from .audio import FRAME_S, frames_of, read_wav
    from .config import merged
    from .nlu.train import load
    from .pipeline import assemble
    from .tts import MicGate
    c = merged({"wake": {"required": not args.no_wake}})
    samples = read_wav(args.wav)
    import numpy as np
    samples = np.concatenate([samples, np.zeros(16000, np.int16)])

    def show(topic: str, m) -> None:
        print(f"{topic}: {json.dumps(m.to_dict())}")

    pipe = assemble(c, load(load_domain()), LETTERS, MicGate(), show)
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
