"""Speech-to-text with Whisper through faster-whisper, from a model folder the user supplies.

An optional second recogniser behind :class:`.stt.Recognizer` (``stt.engine: whisper``): it is
trained on far more speech than pocketsphinx's bundled model, but it knows no grammar, and a
letter name is its weak spot ("the black C" comes out as "the black sea").  So:

- it is told the domain's vocabulary in an ``initial_prompt`` (``whisper.yaml``; hotwords
  were measured to make it list letters instead of transcribing);
- its text is mapped to the domain's words (:class:`DomainWords`): punctuation and case go,
  and a word heard in a letter's place, after a colour, "letter" or "the", that spells a
  letter's name ("sea", "bee") becomes that letter, as data in ``whisper.yaml``;
- what still makes no command is left to the understanding, which refuses it.

Whisper decodes a whole segment at once, with its 30 s encoder window whatever the segment's
length, so a decode at every pause, as the end-of-command policy asks of pocketsphinx, would
queue the audio behind it: with Whisper a segment ends at the long silence (``vad.silence``)
and is decoded once.  :meth:`WhisperRecognizer.peek` decodes all the audio so far and
:meth:`WhisperRecognizer.finish` reuses that decode when no audio came after it.  There is
no running hypothesis, so no partial words appear on the screen while the person speaks.
Decoding is a beam search at temperature 0 only, so the same audio gives the same text.  It
is not adapted to a person's voice.

Nothing is downloaded: ``stt.model_dir`` names a CTranslate2 Whisper model folder
(``model.bin``, ``config.json``, ``tokenizer.json``, ``vocabulary.txt``), and a missing
package or folder is one :class:`WhisperMissing` sentence naming what and where.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..errors import SpeechError
from ..understanding.features import tokens
from .stt import Transcript

WORDS = Path(__file__).with_name("whisper.yaml")
MODEL_FILES = ("model.bin", "config.json", "tokenizer.json")
EXTRA = "pip install 'rosa-engine[whisper]'"


class WhisperMissing(SpeechError):
    """The faster-whisper package or the model folder is not there: the plugin says so and
    recognises with pocketsphinx instead."""


def load_model(model_dir: str | Path | None, threads: int = 0) -> Any:
    """The CTranslate2 Whisper model in ``model_dir``, on the CPU, 8-bit."""
    if not model_dir:
        raise WhisperMissing("stt.engine whisper needs stt.model_dir: the folder of a CTranslate2 "
                             "Whisper model (model.bin, config.json, tokenizer.json)")
    folder = Path(model_dir).expanduser()
    if not folder.is_dir():
        raise WhisperMissing(f"stt.model_dir {folder}: no such folder; it must hold a CTranslate2 "
                             "Whisper model (model.bin, config.json, tokenizer.json)")
    lacking = [f for f in MODEL_FILES if not (folder / f).is_file()]
    if lacking:
        raise WhisperMissing(f"stt.model_dir {folder}: not a CTranslate2 Whisper model, it lacks "
                             f"{', '.join(lacking)}")
    try:
        from faster_whisper import WhisperModel
    except ImportError:
        raise WhisperMissing(f"stt.engine whisper needs the package faster-whisper: {EXTRA}") from None
    try:
        return WhisperModel(str(folder), device="cpu", compute_type="int8", cpu_threads=threads,
                            local_files_only=True)
    except Exception as exc:   # ctranslate2 raises RuntimeError/ValueError with its own words
        raise WhisperMissing(f"stt.model_dir {folder}: faster-whisper could not load it: "
                             f"{str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__}"
                             ) from None


@dataclass(frozen=True)
class DomainWords:
    """Whisper's words to the domain's: the prompt it is given, and the spellings of letter
    names it writes in a letter's place (``whisper.yaml``, chosen on the benchmark's dev split)."""

    prompt: str
    heard_as: dict[str, str]          # a spelling -> its letter ("sea" -> "C")
    after: frozenset[str]             # the words after which a letter's name is a letter
    phrases: tuple[tuple[tuple[str, ...], tuple[str, ...]], ...]   # heard -> meant, word by word

    @classmethod
    def load(cls, domain: Any, path: Path = WORDS) -> DomainWords:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
        heard_as = {w.lower(): x for x, ws in domain.letter_names.items() for w in ws if len(w) > 1}
        heard_as |= {str(w).lower(): x for x, ws in (data.get("letters") or {}).items() for w in ws}
        colours = {p[1] for slot, values in domain.grammar.slots.items()
                   if domain.grammar.entity[slot] == slot
                   for phrases in values.values() for p in phrases if p[0] == "word"}
        phrases = tuple((tuple(k.lower().split()), tuple(str(v).split()))
                        for k, v in (data.get("phrases") or {}).items())
        return cls(str(data["prompt"]).strip(), heard_as, frozenset(set(data["after"]) | colours), phrases)

    def prompt_for(self, letters: list[str]) -> str:
        return self.prompt.format(letters=", ".join(letters))

    def __call__(self, text: str) -> str:
        """``text`` in the domain's words: lower case but for letters, which are one capital."""
        words = tokens(text)
        for heard, meant in self.phrases:
            n, i, out = len(heard), 0, []
            while i < len(words):
                if tuple(w.lower() for w in words[i:i + n]) == heard:
                    out += meant
                    i += n
                else:
                    out.append(words[i])
                    i += 1
            words = out
        for i in range(1, len(words)):
            w = words[i]
            if words[i - 1].lower() in self.after:
                if len(w) == 1 and w.isalpha():
                    words[i] = w.upper()
                elif w in self.heard_as:
                    words[i] = self.heard_as[w]
        return " ".join(words)


class WhisperRecognizer:
    """One segment at a time: its audio is kept, and decoded whole when asked."""

    adapts = False                      # no voice adaptation: use_voice keeps the model
    peeks = False                       # a segment ends at the long silence (vad.silence)

    def __init__(self, model: Any, words: DomainWords, letters: list[str], beam: int = 5) -> None:
        self.model, self.words, self.beam = model, words, beam
        self.prompt = words.prompt_for(letters)
        self.audio: list[np.ndarray] = []
        self.decoded: tuple[int, Transcript] | None = None     # (samples decoded, what)

    def start(self) -> None:
        self.audio, self.decoded = [], None

    def feed(self, samples: np.ndarray) -> None:
        self.audio.append(samples)

    def partial(self) -> str:
        return self.decoded[1].text if self.decoded is not None else ""

    def peek(self) -> Transcript:
        n = sum(len(a) for a in self.audio)
        if self.decoded is None or self.decoded[0] != n:
            self.decoded = (n, self._decode())
        return self.decoded[1]

    def finish(self) -> Transcript:
        out = self.peek() if self.audio else Transcript("", 0.0)
        self.start()
        return out

    def use_voice(self, voice: Path | None, reload: bool = False) -> None:
        """Whisper is not adapted to a voice; a person's adaptation is pocketsphinx's."""

    def _decode(self) -> Transcript:
        if not self.audio:
            return Transcript("", 0.0)
        x = np.concatenate(self.audio).astype(np.float32) / 32768.0
        segments, _ = self.model.transcribe(
            x, language="en", beam_size=self.beam, temperature=0.0, initial_prompt=self.prompt,
            condition_on_previous_text=False, without_timestamps=True, vad_filter=False)
        segments = list(segments)
        text = self.words(" ".join(s.text for s in segments))
        if not text:
            return Transcript("", 0.0)
        conf = math.exp(float(np.mean([s.avg_logprob for s in segments])))
        return Transcript(text, round(min(max(conf, 0.0), 1.0), 3))
