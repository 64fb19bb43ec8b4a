"""Speaker adaptation: the recogniser's Gaussian means moved towards one person's voice, from
sentences they read out (``rosa-engine speech enrol``, or at WS2's registration).

The en-us model in the ``pocketsphinx`` wheel is a phonetically tied model: 42 codebooks, one
per base phone, of 128 Gaussians in three 13-value streams (cepstra, deltas, double deltas),
and mixture weights for each of its 5126 tied states.  From the read sentences:

1. pocketsphinx aligns the known words to the audio (word boundaries and the pronunciation
   used) and logs the cepstra it computed, so that the statistics come from the recogniser's
   own front end;
2. within each word a Viterbi pass assigns each frame to one of its phones' three states, and
   the Gaussians of that state's codebook share the frame by their posteriors;
3. one linear transform per stream moves every mean (``mean' = A mean + b``: maximum
   likelihood linear regression, Leggetter and Woodland 1995), estimated twice, the second
   time aligned with the first's means;
4. each Gaussian's mean then moves on towards the average of the frames it was given, as far
   as its share of them warrants (maximum a posteriori, Gauvain and Lee 1994: ``(tau m +
   sum x) / (tau + n)``), so that well-heard Gaussians fit this voice and the others keep the
   transformed mean;
5. the mixture weights of each tied state heard move the same way towards how this voice
   uses the codebook in it (``(tau_w w + counts) / (tau_w + n)``).  For that, pocketsphinx
   aligns the words a second time, state by state: which of the 5126 tied states (triphone
   states) each frame is.  The Gaussians are shared by all the states of a phone; the weights
   are what tells "B" from "P" or "T" from "C", so they are where the voice's own sounds are
   learnt;
6. with the frames' shares from that alignment, each Gaussian's variance moves towards the
   spread of its frames about its new mean (``(tau_v var + scatter) / (tau_v + n)``).

The result is a means file in the model's own format (:class:`Voice`), and beside it the
weights, as the model's ``sendump``, and the variances; pocketsphinx reads them through its
``mean``, ``sendump`` and ``var`` options, and :meth:`..recognition.stt.PocketsphinxRecognizer.use_voice`
loads them.
"""

from __future__ import annotations

import random
import struct
import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from rosa.engine.private import open_private, private_folder, write_private

from ..domain import LETTERS, Domain
from ..errors import SpeechError
from ..recognition.stt import dithered
from ..recognition.vocab import Vocabulary, model_path
from .voices import variances_file, weights_file

STREAMS = 3
DIM = 13
MIN_FRAMES = 1000               # 10 s of speech: less gives a model worse than none
TAU = 1.0                       # frames' worth of trust in the transformed mean (MAP prior)
TAU_WEIGHTS = 100.0             # frames' worth of trust in a state's mixture weights
TAU_VARIANCES = 20.0            # ... in a Gaussian's variance
VARIANCE_FLOOR = 1e-4           # pocketsphinx's varfloor
KEEP = 300                      # the most recent sentences a voice is learnt from
_SKIP = {"SIL", "+NSN+", "+SPN+"}
_MAGIC = 0x11223344
SHAPE = (42, 128, STREAMS * DIM)    # the bundled model's means: codebooks, densities, values
_LOG_STEP = 1024 * np.log(1.0001)   # a sendump value is -log(weight) in these steps


@dataclass(frozen=True)
class Voice:
    """One person's adapted Gaussian means and variances, (codebook, density, 39), and
    mixture weights as natural logs, (stream, density, tied state); None: the model's own."""

    means: np.ndarray
    frames: int = 0             # speech frames they were estimated from
    sentences: int = 0
    weights: np.ndarray | None = None
    variances: np.ndarray | None = None

    def write(self, path: str | Path) -> Path:
        """Sphinx-3 parameter files, as the model's own ``means`` and ``variances``, and the
        weights as its ``sendump`` (:func:`.voices.weights_file`, :func:`.voices.variances_file`);
        the path of the means."""
        path = Path(path)
        private_folder(path.parent)
        # the means last: a recogniser loads the files beside them once they are there
        if self.weights is None:
            weights_file(path).unlink(missing_ok=True)
        else:
            _write_sendump(weights_file(path), self.weights)
        if self.variances is None:
            variances_file(path).unlink(missing_ok=True)
        else:
            self._write_gaussians(variances_file(path), self.variances)
        return self._write_gaussians(path, self.means)

    def _write_gaussians(self, path: Path, values: np.ndarray) -> Path:
        n_cb, n_den, _ = values.shape
        body = values.reshape(n_cb, n_den, STREAMS, DIM).transpose(0, 2, 1, 3).astype("<f4")
        header = (f"s3\nversion 1.0\nsentences {self.sentences}\nframes {self.frames}\n"
                  "endhdr\n").encode("ascii")
        counts = struct.pack("<I3i3ii", _MAGIC, n_cb, STREAMS, n_den, DIM, DIM, DIM, body.size)
        tmp = path.with_name(path.name + ".tmp")
        write_private(tmp, header + counts + body.tobytes())
        tmp.replace(path)
        return path

    @classmethod
    def read(cls, path: str | Path, like: tuple[int, ...] = SHAPE) -> Voice:
        """A file :meth:`write` wrote, for a model of means shaped ``like``, or a SpeechError
        naming the file."""
        path = Path(path)
        try:
            means, header = _s3(path)
        except OSError as exc:
            raise SpeechError(f"{path}: cannot read the voice: {exc}") from None
        if means.shape != like:
            raise SpeechError(f"{path}: a voice of shape {means.shape}, the model needs {like}")
        if not np.all(np.isfinite(means)):
            raise SpeechError(f"{path}: the voice holds values that are not numbers")
        counts = {k: header.get(k, "0").strip() for k in ("frames", "sentences")}
        if not all(v.isdigit() for v in counts.values()):
            raise SpeechError(f"{path}: the header's frames and sentences are not counts")
        weights = variances = None
        if weights_file(path).is_file():
            weights = _sendump(weights_file(path), like[1])
        if variances_file(path).is_file():
            where = variances_file(path)
            try:
                variances = _s3(where)[0]
            except OSError as exc:
                raise SpeechError(f"{where}: cannot read the variances: {exc}") from None
            if variances.shape != like or not np.all(variances > 0):
                raise SpeechError(f"{where}: not variances for a model of means shaped {like}")
        return cls(means, int(counts["frames"]), int(counts["sentences"]), weights, variances)


def prompts(domain: Domain, n: int = 40, seed: int = 7, letters: list[str] = LETTERS) -> list[str]:
    """``n`` commands of the domain, every intent in turn, for a person to read out; letters
    are capitals (the letter names, not the article).  Every wording is as likely as the
    others, whatever the domain file's weights: rare words are sounds to learn too."""
    rng = random.Random(seed)
    names = [k for k, v in domain.intents.items() if not v.unknown]
    return [" ".join(w for w, _ in domain.sample(names[i % len(names)], rng, letters, weighted=False))
            for i in range(n)]


# -- the acoustic model's files -----------------------------------------------------------
def _s3(path: Path) -> tuple[np.ndarray, dict[str, str]]:
    """A Sphinx-3 Gaussian parameter file (means or variances) as (codebook, density, 39), and
    its header; a SpeechError names the file if it is not one."""
    data = path.read_bytes()
    try:
        end = data.index(b"endhdr\n") + 7
        header = dict(line.split(" ", 1) for line in data[:end].decode("ascii").splitlines()[1:-1]
                      if " " in line)
        order = "<" if struct.unpack("<I", data[end:end + 4])[0] == _MAGIC else ">"
        p = end + 4
        n_cb, n_feat, n_den = struct.unpack(order + "3i", data[p:p + 12])
        veclen = struct.unpack(order + f"{n_feat}i", data[p + 12:p + 12 + 4 * n_feat])
        p += 12 + 4 * n_feat + 4
        size = n_cb * n_den * n_feat * DIM
        if min(n_cb, n_den) <= 0 or n_feat != STREAMS or set(veclen) != {DIM} or len(data) < p + 4 * size:
            raise ValueError(f"expected {STREAMS} streams of {DIM} values")
    except (ValueError, struct.error, UnicodeError) as exc:
        raise SpeechError(f"{path}: not a Gaussian parameter file ({exc})") from None
    flat = np.frombuffer(data[p:p + 4 * size], order + "f4")
    # stored codebook by codebook, stream by stream, density by density
    return flat.reshape(n_cb, STREAMS, n_den, DIM).transpose(0, 2, 1, 3).reshape(n_cb, n_den, -1) \
        .astype(np.float64), header


def _sendump_header(data: bytes) -> int:
    """Where the header of a sendump file ends: strings, until one of length 0."""
    p = 0
    while True:
        n = struct.unpack("<i", data[p:p + 4])[0]
        if not 0 <= n < 1000:
            raise ValueError("no header")
        p += 4 + n
        if n == 0:
            return p


def _sendump(path: Path, n_den: int) -> np.ndarray:
    """The mixture weights as natural-log values, (stream, density, senone); a SpeechError
    names the file if it is not one."""
    data = path.read_bytes()
    try:
        p = _sendump_header(data)
        rows, senones = struct.unpack("<2i", data[p:p + 8])
        if len(data) != p + 8 + STREAMS * rows * senones:
            raise ValueError(f"{len(data)} bytes for {rows} weights of {senones} states")
    except (ValueError, struct.error) as exc:
        raise SpeechError(f"{path}: not a file of mixture weights ({exc})") from None
    if rows != n_den:
        raise SpeechError(f"{path}: {rows} mixture weights a state, the means have {n_den}")
    w = np.frombuffer(data[p + 8:], np.uint8)
    # each value is -log(p) in units of 1024 log-base-1.0001 steps
    return -_LOG_STEP * w.reshape(STREAMS, rows, senones).astype(np.float64)


def _write_sendump(path: Path, logw: np.ndarray) -> None:
    """Mixture weights (natural logs, (stream, density, senone)) as a sendump file, with the
    bundled model's header."""
    model = (model_path("en-us/en-us") / "sendump").read_bytes()
    head = model[:_sendump_header(model)]
    q = np.clip(np.round(-logw / _LOG_STEP), 0, 255).astype(np.uint8)
    tmp = path.with_name(path.name + ".tmp")
    write_private(tmp, head + struct.pack("<2i", *logw.shape[1:]) + q.tobytes())
    tmp.replace(path)


def _ciphones(path: Path) -> list[str]:
    """The base phones of a binary model definition, in codebook order."""
    data = path.read_bytes()
    if data[:4] != b"BMDF":
        raise SpeechError(f"{path}: not a binary model definition")
    skip = struct.unpack("<i", data[8:12])[0]
    p = 12 + skip
    n_ci = struct.unpack("<i", data[p:p + 4])[0]
    p += 40                                    # ten counts, then the names
    names = data[p:].split(b"\0", n_ci)[:n_ci]
    return [n.decode() for n in names]


class AcousticModel:
    """The parts of the bundled en-us model adaptation needs."""

    def __init__(self, folder: Path | None = None) -> None:
        folder = folder or model_path("en-us/en-us")
        self.means = _s3(folder / "means")[0]
        self.var = np.maximum(_s3(folder / "variances")[0], VARIANCE_FLOOR)
        self.logw = _sendump(folder / "sendump", self.means.shape[1])
        self.phones = {p: i for i, p in enumerate(_ciphones(folder / "mdef"))}
        if len(self.phones) != len(self.means):
            raise SpeechError(f"{folder}: {len(self.phones)} phones but {len(self.means)} codebooks")
        self.silent = {self.phones[p] for p in _SKIP if p in self.phones}   # not the voice's

    def gaussians(self, feats: np.ndarray, means: np.ndarray) -> np.ndarray:
        """Log density of every frame under every Gaussian: (stream, frame, codebook, density)."""
        out = []
        for f in range(STREAMS):
            s = slice(DIM * f, DIM * f + DIM)
            x, mu, iv = feats[:, s], means[:, :, s], 1.0 / self.var[:, :, s]
            quad = (x ** 2) @ iv.reshape(-1, DIM).T - 2 * x @ (mu * iv).reshape(-1, DIM).T \
                + (mu ** 2 * iv).sum(-1).reshape(-1)
            const = -0.5 * np.log(self.var[:, :, s]).sum(-1).reshape(-1)
            out.append((-0.5 * quad + const).reshape(len(x), *mu.shape[:2]))
        return np.stack(out)

    def state_scores(self, g: np.ndarray) -> np.ndarray:
        """(frame, CI state): the log likelihood of each context-free state (phone ``k``'s
        states are ``3k .. 3k+2``), from ``gaussians``' output."""
        n_states = 3 * len(self.phones)
        cb = np.arange(n_states) // 3
        out = np.zeros((g.shape[1], n_states))
        for f in range(STREAMS):
            out += _logsumexp(g[f][:, cb, :] + self.logw[f, :, :n_states].T[None], axis=2)
        return out


def _logsumexp(a: np.ndarray, axis: int) -> np.ndarray:
    m = a.max(axis=axis, keepdims=True)
    return (m + np.log(np.exp(a - m).sum(axis=axis, keepdims=True))).squeeze(axis)


def _viterbi(scores: np.ndarray) -> np.ndarray:
    """Left-to-right path through ``n`` states over ``T`` frames (scores ``(T, n)``), from the
    first state to the last; the state index of each frame."""
    T, n = scores.shape
    if T < n:                                  # too short to visit every state: spread evenly
        return np.arange(T) * n // T
    best = np.full(n, -np.inf)
    best[0] = scores[0, 0]
    moved = np.zeros((T, n), bool)
    for t in range(1, T):
        step = np.concatenate([[-np.inf], best[:-1]])
        moved[t] = step > best
        best = np.maximum(best, step) + scores[t]
    path = np.empty(T, int)
    path[-1] = n - 1
    for t in range(T - 1, 0, -1):
        path[t - 1] = path[t] - moved[t, path[t]]
    return path


def cepstra(path: Path) -> np.ndarray:
    """A cepstra file pocketsphinx logged (``mfclogdir``): (frames, 13)."""
    data = path.read_bytes()
    for order in (">", "<"):
        n = struct.unpack(order + "i", data[:4])[0]
        if 4 + 4 * n == len(data):
            return np.frombuffer(data[4:], order + "f4").astype(np.float64).reshape(-1, DIM)
    raise SpeechError(f"{path}: not a cepstra file")


def features(cep: np.ndarray) -> np.ndarray:
    """The model's 39 features from 13 cepstra: mean-normalised cepstra, deltas over +-2
    frames, double deltas over +-3 (pocketsphinx's ``1s_c_d_dd``)."""
    c = cep - cep.mean(axis=0)
    pad = np.concatenate([c[:1].repeat(3, 0), c, c[-1:].repeat(3, 0)])
    t = np.arange(len(c)) + 3
    d = pad[t + 2] - pad[t - 2]
    dd = (pad[t + 3] - pad[t - 1]) - (pad[t + 1] - pad[t - 3])
    return np.concatenate([c, d, dd], axis=1)


@dataclass
class _Sentence:
    feats: np.ndarray
    words: list[tuple[list[int], int, int]]    # phone codebooks, first frame, end frame
    # tied state, its codebook, first frame, end frame: the voice's frames, no silence
    states: list[tuple[int, int, int, int]] = field(default_factory=list)


def _frames(sentences: list[_Sentence]) -> int:
    """The speech frames of ``sentences`` (their words, not the silence around them)."""
    return sum(end - first for s in sentences for _, first, end in s.words)


class Enrolment:
    """Collects the sentences one person read or said (at most ``KEEP``, the latest), then
    learns their voice from them.

    ``samples`` must be what the recogniser hears: 16 kHz int16 after the pipeline's noise
    suppression (:func:`..listening.denoise.suppress`)."""

    def __init__(self, vocab: Vocabulary, model: AcousticModel | None = None,
                 dither: float = 100.0) -> None:
        from pocketsphinx import Decoder
        self.model = model or AcousticModel()
        self.dither = dither
        self.work = tempfile.TemporaryDirectory(prefix="rosa-enrol-")
        self.decoder = Decoder(loglevel="FATAL", hmm=str(model_path("en-us/en-us")),
                               dict=str(vocab.dictionary), lm=str(vocab.lm), mfclogdir=self.work.name)
        # The state by state alignment fails on 4 sentences in 10 after the word alignment of
        # pocketsphinx's best path (a phone of one frame), so it has a decoder of its own.
        self.state_decoder = Decoder(loglevel="FATAL", hmm=str(model_path("en-us/en-us")),
                                     dict=str(vocab.dictionary), lm=str(vocab.lm), bestpath=False)
        self.pron: dict[str, list[str]] = {}
        for line in vocab.dictionary.read_text(encoding="utf-8").splitlines():
            word, _, phones = line.partition(" ")
            self.pron[word] = phones.split()
        self.sentences: list[_Sentence] = []

    def add(self, samples: np.ndarray, text: str) -> bool:
        """Align one read sentence; False if the words cannot be found in the audio."""
        words = text.split()
        unknown = [w for w in words if w not in self.pron]
        if unknown:
            raise SpeechError(f"enrolment sentence {text!r}: {', '.join(unknown)} not in the "
                              "recogniser's dictionary")
        raw = dithered(samples, self.dither, np.random.default_rng(0))
        before = set(Path(self.work.name).iterdir())
        self.decoder.set_align_text(" ".join(words))
        self.decoder.start_utt()
        self.decoder.process_raw(raw, full_utt=True)
        self.decoder.end_utt()
        logged = sorted(set(Path(self.work.name).iterdir()) - before)
        segs = list(self.decoder.seg() or []) if self.decoder.hyp() is not None else []
        feats = features(cepstra(logged[-1])) if logged else None
        for p in logged:
            p.unlink()
        if not segs or feats is None:         # the words could not be found in the audio
            return False
        spans = []
        for s in segs:
            phones = self.pron.get(s.word)
            if not phones or s.word.startswith("<"):
                continue
            first, end = s.start_frame, min(s.end_frame + 1, len(feats))
            if end > first:
                spans.append(([self.model.phones[p] for p in phones], first, end))
        self.sentences.append(_Sentence(feats, spans, self._states(raw, " ".join(words), len(feats))))
        del self.sentences[:-KEEP]
        return True

    def _states(self, raw: bytes, text: str, frames: int) -> list[tuple[int, int, int, int]]:
        """The tied state of each frame of the voice; none if pocketsphinx cannot align it."""
        d = self.state_decoder
        try:
            d.set_align_text(text)
            d.start_utt()
            d.process_raw(raw, full_utt=True)
            d.end_utt()
            if d.hyp() is None:
                return []
            d.set_alignment()
            d.start_utt()
            d.process_raw(raw, full_utt=True)
            d.end_utt()
            alignment = d.get_alignment()
            # the flat lists only: iterating a phone's states crashes pocketsphinx 5.0
            phones = [(p.name, p.start, p.start + p.duration) for p in alignment.phones()]
            states = [(int(s.name), s.start, s.start + s.duration) for s in alignment.states()]
        except RuntimeError:
            return []
        out, k = [], 0
        for senone, first, end in states:
            while k < len(phones) and phones[k][2] <= first:
                k += 1
            cb = self.model.phones.get(phones[k][0]) if k < len(phones) else None
            if cb is not None and cb not in self.model.silent and min(end, frames) > first:
                out.append((senone, cb, first, min(end, frames)))
        return out

    @property
    def frames(self) -> int:
        return _frames(self.sentences)

    def save(self, path: str | Path) -> Path:
        """The aligned sentences (features and word spans, no audio), so that another
        workstation can learn on from them."""
        path = Path(path)
        private_folder(path.parent)
        kept = list(self.sentences)
        spans = [(i, first, end, phones) for i, s in enumerate(kept) for phones, first, end in s.words]
        states = [(i, *st) for i, s in enumerate(kept) for st in s.states]
        tmp = path.with_name(path.name + ".tmp.npz")
        with open_private(tmp) as file:
            np.savez_compressed(
                file, feats=np.concatenate([s.feats for s in kept]).astype(np.float32) if kept else
                np.zeros((0, STREAMS * DIM), np.float32),
                lengths=np.array([len(s.feats) for s in kept], np.int32),
                spans=np.array([(i, a, b, len(p)) for i, a, b, p in spans], np.int32).reshape(-1, 4),
                phones=np.array([x for *_, p in spans for x in p], np.int32),
                states=np.array(states, np.int32).reshape(-1, 5))
        tmp.replace(path)
        return path

    def load(self, path: str | Path) -> None:
        """Add the sentences :meth:`save` wrote; a SpeechError names a file that is not one."""
        try:
            with np.load(path) as z:
                feats, lengths, spans, phones = (z["feats"].astype(np.float64), z["lengths"],
                                                 z["spans"], z["phones"])
                # files from before the weights were learnt have no states
                states = z["states"] if "states" in z.files else np.zeros((0, 5), np.int32)
            starts = np.concatenate([[0], np.cumsum(lengths)])
            sentences = [_Sentence(feats[a:b], []) for a, b in zip(starts[:-1], starts[1:])]
            k = 0
            for i, first, end, n in spans:
                sentences[i].words.append((phones[k:k + n].tolist(), int(first), int(end)))
                k += n
            for i, senone, cb, first, end in states:
                if not (0 <= cb < len(self.model.means) and 0 <= senone < self.model.logw.shape[2]
                        and 0 <= first < end <= len(sentences[i].feats)):
                    raise ValueError(f"a state {(senone, cb, first, end)} the model does not have")
                sentences[i].states.append((int(senone), int(cb), int(first), int(end)))
            if feats.shape[1:] != (STREAMS * DIM,) or int(starts[-1]) != len(feats):
                raise ValueError("the features do not add up")
        except (OSError, KeyError, ValueError, IndexError, TypeError) as exc:
            raise SpeechError(f"{path}: not a file of read sentences ({exc})") from None
        self.sentences = (sentences + self.sentences)[-KEEP:]

    def adapt(self, passes: int = 2, tau: float = TAU, tau_weights: float = TAU_WEIGHTS,
              tau_variances: float = TAU_VARIANCES) -> Voice:
        """This person's means: ``passes`` of the linear transform, then the MAP step; then
        the mixture weights of the states heard and the variances, about those means."""
        if self.frames < MIN_FRAMES:
            raise SpeechError(f"too little speech to adapt to: {self.frames / 100:.1f} s in "
                              f"{len(self.sentences)} sentences, at least {MIN_FRAMES / 100:.0f} s needed")
        m = self.model
        means = m.means
        sentences = list(self.sentences)         # a snapshot: more may arrive meanwhile
        for _ in range(passes):
            A, b = _solve(m, *self._statistics(sentences, means))
            means = np.concatenate([m.means[:, :, DIM * f:DIM * f + DIM] @ A[f].T + b[f]
                                    for f in range(STREAMS)], axis=-1)
        occ, sx = self._statistics(sentences, means)
        out = means.copy()
        for f in range(STREAMS):
            s = slice(DIM * f, DIM * f + DIM)
            out[:, :, s] = (tau * means[:, :, s] + sx[f]) / (tau + occ[f])[..., None]
        voice = Voice(out, _frames(sentences), len(sentences))
        counts, occ, sx, sxx = self._tied(sentences, out)
        if not counts.any():                   # sentences from before states were kept
            return voice
        n = counts.sum(axis=1, keepdims=True)
        weights = np.log(np.maximum((tau_weights * np.exp(m.logw) + counts) / (tau_weights + n), 1e-7))
        variances = m.var.copy()
        for f in range(STREAMS):
            s = slice(DIM * f, DIM * f + DIM)
            mu = out[:, :, s]
            scatter = sxx[f] - 2 * mu * sx[f] + occ[f][..., None] * mu ** 2
            prior = tau_variances * m.var[:, :, s]
            variances[:, :, s] = (prior + scatter) / (tau_variances + occ[f])[..., None]
        return replace(voice, weights=weights, variances=np.maximum(variances, VARIANCE_FLOOR))

    def _tied(self, sentences: list[_Sentence], means: np.ndarray) -> tuple[np.ndarray, ...]:
        """With the frames aligned to tied states: each state's share of each Gaussian of
        its codebook (stream, density, state), and each Gaussian's share of the frames, sum
        and sum of squares, per stream."""
        m = self.model
        counts = np.zeros(m.logw.shape)
        occ = np.zeros((STREAMS,) + means.shape[:2])
        sx = np.zeros((STREAMS,) + means.shape[:2] + (DIM,))
        sxx = np.zeros_like(sx)
        for s in sentences:
            if not s.states:
                continue
            g = m.gaussians(s.feats, means)
            for senone, cb, first, end in s.states:
                for f in range(STREAMS):
                    a = g[f, first:end, cb, :] + m.logw[f][:, senone]
                    post = np.exp(a - _logsumexp(a, axis=1)[:, None])      # (frames, density)
                    x = s.feats[first:end, DIM * f:DIM * f + DIM]
                    counts[f, :, senone] += post.sum(axis=0)
                    occ[f, cb] += post.sum(axis=0)
                    sx[f, cb] += post.T @ x
                    sxx[f, cb] += post.T @ x ** 2
        return counts, occ, sx, sxx

    def _statistics(self, sentences: list[_Sentence], means: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each Gaussian's share of the frames and the sum of its frames, per stream."""
        occ = np.zeros((STREAMS,) + means.shape[:2])
        sx = np.zeros((STREAMS,) + means.shape[:2] + (DIM,))
        for s in sentences:
            self._accumulate(s, means, occ, sx)
        return occ, sx

    def _accumulate(self, s: _Sentence, means: np.ndarray, occ: np.ndarray, sx: np.ndarray) -> None:
        m = self.model
        g = m.gaussians(s.feats, means)                          # (stream, T, codebook, density)
        per_state = m.state_scores(g)
        for phones, first, end in s.words:
            states = np.array([3 * p + j for p in phones for j in range(3)])
            path = states[_viterbi(per_state[first:end, states])]
            keep = np.array([st // 3 not in m.silent for st in path])
            if not keep.any():
                continue
            t, st = first + np.nonzero(keep)[0], path[keep]
            cb = st // 3
            for f in range(STREAMS):
                a = g[f, t, cb, :] + m.logw[f][:, st].T          # (frames, density)
                post = np.exp(a - _logsumexp(a, axis=1)[:, None])
                np.add.at(occ[f], cb, post)
                np.add.at(sx[f], cb, post[:, :, None] * s.feats[t, DIM * f:DIM * f + DIM][:, None, :])



class Learner:
    """The commands understood from one person, kept to learn their voice on from (the
    recognised words stand for what was said, so only confident ones are kept)."""

    def __init__(self, enrolment: Enrolment, every: int = 10, min_confidence: float = 0.8) -> None:
        self.enrolment, self.every, self.min_confidence = enrolment, every, min_confidence
        self.new = 0

    def heard(self, samples: np.ndarray, words: str, confidence: float) -> bool:
        """Keep one command; True when ``every`` new ones call for learning the voice anew."""
        if confidence < self.min_confidence:
            return False
        try:
            if self.enrolment.add(samples, words):
                self.new += 1
        except SpeechError:                # a word the dictionary lacks: not for learning
            return False
        if self.new < self.every or self.enrolment.frames < MIN_FRAMES:
            return False
        self.new = 0
        return True


def _solve(m: AcousticModel, occ: np.ndarray, sx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    A = np.zeros((STREAMS, DIM, DIM))
    b = np.zeros((STREAMS, DIM))
    for f in range(STREAMS):
        s = slice(DIM * f, DIM * f + DIM)
        o = occ[f].reshape(-1)
        mu = m.means[:, :, s].reshape(-1, DIM)
        v = m.var[:, :, s].reshape(-1, DIM)
        x = sx[f].reshape(-1, DIM)
        xi = np.concatenate([mu, np.ones((len(mu), 1))], axis=1)
        for i in range(DIM):
            G = (xi * (o / v[:, i])[:, None]).T @ xi
            k = (xi * (x[:, i] / v[:, i])[:, None]).sum(axis=0)
            w = np.linalg.solve(G + 1e-3 * np.eye(DIM + 1), k)
            A[f, i], b[f, i] = w[:DIM], w[DIM]
    return A, b
