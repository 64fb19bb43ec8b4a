"""Speech-to-text with pocketsphinx (its en-us model ships inside the wheel), and the
:class:`Recognizer` interface it shares with the optional Whisper recogniser (:mod:`.whisper`).

Three language models, chosen in the config (``stt.model``):

- ``domain`` (default): a trigram model of sentences generated from the domain file, the
  wake phrase in front of a share of them, over a dictionary of the domain's words only;
- ``grammar``: the domain file's templates as a JSGF grammar (stricter, slower);
- ``general``: pocketsphinx's own general English model and full dictionary, no domain
  knowledge -- the benchmark's baseline.

Each transcript carries the ``nbest`` next best word sequences from the lattice, so that the
pipeline can prefer one that makes a whole command when the best one does not.

With the domain model the decoder searches a flat lexicon frame by frame as the audio comes
(``FLAT_SEARCH``), instead of pocketsphinx's usual tree search followed by a flat pass over
the whole utterance at its end: the domain has a few hundred words, so the flat search keeps
up with the audio, and the full decode at every pause (:meth:`Recognizer.peek`) is cheap
enough to run at every pause.  The ``decoder`` options of the config go on top of these; the
language weight of this search is ``fwdflatlw`` (``lw`` changes only the confidences: the
words' posteriors in the lattice).

With a person's adapted voice the domain search takes the ``adapted`` options as well
(:data:`.config.DEFAULTS`, unless ``decoder`` sets them): a wider word beam (``fwdflatwbeam``),
since the adapted model scores the right words more surely and more of their ends are worth
keeping alive, and a penalty on each phone (``pip``), so that a short consonant model fitted
to this voice does not win a few frames of a vowel's onset ("the E" heard as "the B").  With
the model's own means either makes more errors, so neither is set then.  The benchmark's dev
split chose them (``benchmarks/RESULTS.md``).

A little noise (``dither``) is added to every frame: digital silence, as from a synthesiser
or a muted input, otherwise throws the recogniser's noise and level estimates off.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from .config import DEFAULTS
from .errors import SpeechError
from .vocab import Vocabulary, model_path
from .voices import variances_file, weights_file

FLAT_SEARCH: dict[str, object] = {"fwdtree": False, "fwdflatlw": 10.0}
_BLOCK = 960                                    # bytes: 480 samples, 30 ms
_FILLERS = {"<s>", "</s>", "<sil>", "[NOISE]", "+NOISE+", "[SPEECH]", "+SPEECH+"}


@dataclass(frozen=True)
class Transcript:
    text: str
    confidence: float
    alternatives: tuple[str, ...] = ()      # the next best word sequences, best first


def dithered(samples: np.ndarray, amount: float, rng: np.random.Generator) -> bytes:
    """16-bit PCM of ``samples`` with Gaussian noise of ``amount`` added (see above)."""
    x = samples.astype(np.float32)
    if amount:
        x += rng.normal(0.0, amount, len(x)).astype(np.float32)
    return np.clip(x, -32768, 32767).astype(np.int16).tobytes()


class Recognizer(Protocol):
    """pocketsphinx (:class:`PocketsphinxRecognizer`) or Whisper (:mod:`.whisper`)."""

    adapts: bool                        # whether use_voice changes what it hears
    peeks: bool                         # whether a decode at each pause is cheap (endpointing)

    def start(self) -> None: ...
    def feed(self, samples: np.ndarray) -> None: ...
    def partial(self) -> str: ...
    def peek(self) -> Transcript:
        """The full decode of the audio so far; more audio after it is decoded with it."""
    def finish(self) -> Transcript: ...
    def use_voice(self, voice: Path | None, reload: bool = False) -> None:
        """Decode from the next segment on with this person's adapted model (None: without)."""


class PocketsphinxRecognizer:
    """One decoder, one segment at a time; cepstral normalisation carries over segments."""

    adapts = True
    peeks = True

    def __init__(self, vocab: Vocabulary | None, model: str = "domain", dither: float = 100.0,
                 options: dict[str, object] | None = None, nbest: int = 20,
                 adapted: dict[str, object] | None = None) -> None:
        try:
            import pocketsphinx  # noqa: F401
        except ImportError:
            raise SpeechError("speech-to-text needs the package pocketsphinx: "
                              "pip install 'rosa-engine[speech]'") from None
        config: dict[str, object] = {"loglevel": "FATAL", "hmm": str(model_path("en-us/en-us"))}
        if model == "general":
            config |= {"lm": str(model_path("en-us/en-us.lm.bin")), "lw": 10.0,
                       "dict": str(model_path("en-us/cmudict-en-us.dict"))}
        elif vocab is None:
            raise SpeechError(f"stt model {model!r} needs the domain vocabulary")
        elif model == "domain":
            config |= {"lm": str(vocab.lm), "dict": str(vocab.dictionary), **FLAT_SEARCH}
        elif model == "grammar":
            config |= {"jsgf": str(vocab.jsgf), "dict": str(vocab.dictionary), "lw": 10.0}
        else:
            raise SpeechError(f"unknown stt model {model!r}; expected domain, grammar or general")
        options = dict(options or {})
        # The first segments are decoded twice: the recogniser's cepstral mean starts from the
        # model's training data and is only right for this microphone after some speech.
        self.warm_up = int(options.pop("warm_up", 2))
        self.nbest = nbest
        self.segments = 0
        config |= options
        self.options = options
        # the search with an adapted voice (see the module); what the workstation set wins
        chosen = DEFAULTS["stt"]["adapted"] if adapted is None else adapted
        self.adapted = {k: v for k, v in chosen.items() if k not in options} if model == "domain" else {}
        self.model = model
        self.config = config
        self.decoder = self._decoder(config)
        self.voice: Path | None = None
        self.dither = dither
        self.audio: list[bytes] = []
        self.rng = np.random.default_rng(0)
        self.active = False
        self.peeked: Transcript | None = None
        self.cmn = self.decoder.get_cmn()       # the cepstral mean the segment began with

    def _decoder(self, config: dict[str, object]) -> Any:
        from pocketsphinx import Decoder
        try:
            return Decoder(**config)
        except Exception as exc:
            raise SpeechError(f"pocketsphinx could not load the {self.model} model: {exc}") from None

    def use_voice(self, voice: Path | None, reload: bool = False) -> None:
        """Decode with a person's adapted means, variances and mixture weights (:mod:`.adapt`),
        or the model's own, from the next segment on; the cepstral mean learnt so far (the
        microphone's) carries over.  ``reload``: read the file again even if it is the one in use."""
        if voice == self.voice and not reload:
            return
        config = dict(self.config)
        if voice is not None:
            if not Path(voice).is_file():
                raise SpeechError(f"no voice at {voice}")
            config["mean"] = str(voice)
            config |= self.adapted
            if weights_file(voice).is_file():
                config["sendump"] = str(weights_file(voice))
            if variances_file(voice).is_file():
                config["var"] = str(variances_file(voice))
        decoder = self._decoder(config)
        if self.segments:
            decoder.set_cmn(self.decoder.get_cmn())
        self.decoder, self.voice = decoder, voice
        self.active = False
        self.peeked = None

    def start(self) -> None:
        self.rng = np.random.default_rng(0)     # the same audio gives the same text
        # Set, not only read: setting the mean also resets its running window, so that a
        # decode anew after a peek starts from exactly the state the first one did.
        self.cmn = self.decoder.get_cmn()
        self.decoder.set_cmn(self.cmn)
        self.decoder.start_utt()
        self.active = True
        self.peeked = None
        self.audio = []

    def feed(self, samples: np.ndarray) -> None:
        raw = dithered(samples, self.dither, self.rng)
        if self.peeked is not None:            # the voice went on after a peek: decode anew,
            self.peeked = None                 # from the mean the segment began with
            self.decoder.set_cmn(self.cmn)
            self.decoder.start_utt()
            self._replay()
            self.active = True
        self.audio.append(raw)
        self._process(raw)

    def partial(self) -> str:
        if self.peeked is not None:
            return self.peeked.text
        hyp = self.decoder.hyp()
        return hyp.hypstr if hyp is not None else ""

    def peek(self) -> Transcript:
        """Close the utterance and decode it in full (the running hypothesis often has the
        last word wrong); if more audio comes, the segment is decoded again from its start,
        which costs about a twentieth of its length."""
        if self.peeked is None:
            self.peeked = self._close() if self.active else Transcript("", 0.0)
        return self.peeked

    def finish(self) -> Transcript:
        out = self.peek()
        self.peeked = None
        self.segments += 1
        return out

    def _close(self) -> Transcript:
        self.decoder.end_utt()
        self.active = False
        if self.segments < self.warm_up:      # again, with the mean of this segment
            self.decoder.start_utt()
            self._replay()
            self.decoder.end_utt()
        hyp = self.decoder.hyp()
        if hyp is None or not hyp.hypstr:
            return Transcript("", 0.0)
        probs = [s.prob for s in self.decoder.seg() if s.word not in _FILLERS]
        conf = float(np.mean(probs)) if probs else 0.0
        text = " ".join(w for w in hyp.hypstr.split() if w not in _FILLERS)
        return Transcript(text, round(min(max(conf, 0.0), 1.0), 3), self._alternatives(text))

    def _replay(self) -> None:
        """Decode the segment's audio again, as it came."""
        for raw in self.audio:
            self._process(raw)

    def _process(self, raw: bytes) -> None:
        """Audio into the decoder in frames of 30 ms at most: pocketsphinx's flat-lexicon
        search crashes on one large block."""
        for i in range(0, len(raw), _BLOCK):
            self.decoder.process_raw(raw[i:i + _BLOCK])

    def _alternatives(self, best: str) -> tuple[str, ...]:
        """Up to ``nbest`` other word sequences from the lattice (many paths differ only in
        fillers or timing, so more are read than kept)."""
        seen, out = {best}, []
        for h in itertools.islice(self.decoder.nbest(), 4 * self.nbest) if self.nbest else ():
            if h is None:                      # the lattice ran out
                break
            text = " ".join(w for w in h.hypstr.split() if w not in _FILLERS)
            if text and text not in seen:
                seen.add(text)
                out.append(text)
                if len(out) == self.nbest:
                    break
        return tuple(out)
