"""Generating the training sentences from the domain file and training the NLU on them.

``rosa-engine speech train [DOMAIN.yaml]`` writes ``DOMAIN.nlu.npz`` beside the domain file
(seeded: the same file gives the same model).  The sentences are the templates expanded with
every letter A-Z; a share of them is roughened the way a recogniser or a hurried user
roughens a sentence (a word dropped, swapped or added, a letter written out, a word the domain
does not know put in) so that the model does not need the exact template wording.
"""

from __future__ import annotations

import random
from pathlib import Path

import numpy as np

from ..domain import LETTERS, Domain
from ..errors import SpeechError
from .features import OOV, sentence_features, token_features
from .softmax import SoftmaxModel
from .understand import Understanding

Tagged = list[tuple[str, str]]
SENTENCES = 60_000
FORMAT = 4
_FILLERS = ["um", "uh", "the", "a", "and", "so", "okay", "robot", "please", "to", "it"]


def generate(domain: Domain, n: int = SENTENCES, seed: int = 1) -> list[tuple[str, Tagged]]:
    """At least ``n`` distinct cube-command sentences, plus every dialogue sentence, tagged."""
    rng = random.Random(seed)
    commands = domain.commands
    seen: set[str] = set()
    out: list[tuple[str, Tagged]] = []
    per = -(-n // len(commands))
    for name in commands:
        tries = 0
        got = 0
        while got < per and tries < per * 20:
            tries += 1
            s = domain.sample(name, rng, LETTERS, weighted=False)
            key = " ".join(w for w, _ in s)
            if key not in seen:
                seen.add(key)
                out.append((name, s))
                got += 1
    for name, spec in domain.intents.items():
        if spec.operation:
            continue
        for _ in range(300):
            out.append((name, domain.sample(name, rng, LETTERS, weighted=False)))
    return out


def roughen(s: Tagged, rng: random.Random, domain: Domain, vocab: list[str]) -> Tagged:
    """One recogniser-like slip: drop, swap or add a plain word, or write a letter out."""
    s = list(s)
    kind = rng.random()
    plain = [i for i, (_, t) in enumerate(s) if not t]
    if kind < 0.25 and len(plain) > 1:
        del s[rng.choice(plain)]
    elif kind < 0.5 and plain:
        s[rng.choice(plain)] = (rng.choice(vocab) if rng.random() < 0.5 else OOV, "")
    elif kind < 0.75:
        s.insert(rng.randrange(len(s) + 1), (rng.choice(_FILLERS) if rng.random() < 0.5 else OOV, ""))
    else:
        letters = [i for i, (w, t) in enumerate(s) if t.endswith(".letter")]
        if letters:
            i = rng.choice(letters)
            names = domain.letter_names.get(s[i][0], [s[i][0].lower()])
            s[i] = (rng.choice(names), s[i][1])
    return s


_AROUND = (["please", "okay", "um", "well", "oh", "so", "robot", "hey"],
           ["please", "now", "thanks", "thank you", "then", "okay", "right now"])


def dialogue_variant(s: Tagged, other: Tagged, rng: random.Random) -> Tagged:
    """A dialogue sentence said less tidily: with a word before or after, or twice over."""
    kind = rng.random()
    if kind < 0.25:
        return [(w, "") for w in rng.choice(_AROUND[0]).split()] + s
    if kind < 0.5:
        return s + [(w, "") for w in rng.choice(_AROUND[1]).split()]
    if kind < 0.8:                # words the domain does not know, around or among its own
        out = list(s)
        for _ in range(rng.randint(1, 3)):
            out.insert(rng.randrange(len(out) + 1), (OOV, ""))
        return out
    return s + other


def _salad(rng: random.Random, vocab: list[str]) -> Tagged:
    """Words that mean nothing here: domain words, unknown ones, or both."""
    share = rng.choice([0.0, 0.5, 0.8])
    return [(OOV if rng.random() < share else rng.choice(vocab), "") for _ in range(rng.randint(1, 6))]


def train(domain: Domain, out: Path | None = None, n: int = SENTENCES, seed: int = 1,
          sentences_file: Path | None = None, progress: bool = True) -> Path:
    """Generate, train both models and save them; returns the model file."""
    from tqdm import tqdm

    data = generate(domain, n, seed)
    if sentences_file is not None:
        sentences_file.write_text("".join(f"{k}\t{' '.join(w for w, _ in s)}\n" for k, s in data),
                                  encoding="utf-8")
    rng = random.Random(seed)
    vocab = sorted(domain.vocabulary())
    ops = {k for k in domain.intents if domain.intents[k].operation}
    # only commands are roughened: one word swapped in "yes please" may well mean "no"
    rough = [(k, roughen(s, rng, domain, vocab)) for k, s in data
             if k in ops and len(s) >= 4 and rng.random() < 0.35]
    salads = [("unknown", _salad(rng, vocab)) for _ in range(len(data) // 40)]
    talk = {k: [s for j, s in data if j == k] for k in domain.intents if k not in ops and k != "unknown"}
    loose = [(k, dialogue_variant(s, rng.choice(talk[k]), rng)) for k in talk for s in talk[k]]
    rows = data + rough + salads + loose
    counts: dict[str, int] = {}
    for k, _ in rows:
        counts[k] = counts.get(k, 0) + 1
    weight = [1.0 if k in ops else len(rows) / (len(counts) * counts[k]) for k, _ in rows]
    tag_rows = [(k, s) for k, s in rows if k in ops]
    random.Random(seed).shuffle(tag_rows)
    tag_rows = tag_rows[: n // 2]
    tok_feats, tok_labels = [], []
    for _, s in tag_rows:
        tok_feats += token_features([w for w, _ in s])
        tok_labels += [t for _, t in s]
    epochs = 4
    total = epochs * (len(rows) + len(tok_feats))
    bar = tqdm(total=total, desc="training the NLU", unit="ex", disable=not progress, unit_scale=True)
    intent_model = SoftmaxModel.train([sentence_features([w for w, _ in s]) for _, s in rows],
                                      [k for k, _ in rows], weights=weight, epochs=epochs,
                                      seed=seed, min_count=4, progress=bar.update)
    tag_model = SoftmaxModel.train(tok_feats, tok_labels, epochs=epochs, seed=seed, min_count=3,
                                   progress=bar.update)
    bar.close()
    out = out or model_file(domain)
    save(out, domain, intent_model, tag_model, len(data))
    return out


def model_file(domain: Domain) -> Path:
    return domain.file.with_suffix(".nlu.npz")


def save(path: Path, domain: Domain, intents: SoftmaxModel, tags: SoftmaxModel, sentences: int) -> None:
    arrays = {}
    for prefix, model in (("intent", intents), ("tag", tags)):
        d = model.to_dict()
        arrays[f"{prefix}_features"] = np.array(d["features"])
        arrays[f"{prefix}_labels"] = np.array(d["labels"])
        arrays[f"{prefix}_weights"] = d["weights"]
    meta = np.array([str(FORMAT), domain.digest, str(sentences)])
    np.savez_compressed(path, meta=meta, **arrays)


def load(domain: Domain, path: Path | None = None, **options: float) -> Understanding:
    """The trained NLU of ``domain``; a SpeechError says how to train it if it is missing or stale."""
    path = path or model_file(domain)
    how = f"train it with: rosa-engine speech train {domain.file}"
    if not path.is_file():
        raise SpeechError(f"{path}: no NLU model for the domain {domain.file}; {how}")
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = [str(x) for x in z["meta"]]
            parts = {k: z[k] for k in z.files}
    except Exception as exc:
        raise SpeechError(f"{path}: not a readable NLU model ({exc}); {how}") from None
    if meta[0] != str(FORMAT) or meta[1] != domain.digest:
        raise SpeechError(f"{path}: the NLU model was trained on another version of {domain.file}; {how}")
    models = [SoftmaxModel([str(f) for f in parts[f"{p}_features"]], [str(x) for x in parts[f"{p}_labels"]],
                           parts[f"{p}_weights"].astype(np.float32)) for p in ("intent", "tag")]
    return Understanding(domain, models[0], models[1], **options)


def sentence_count(path: Path) -> int:
    with np.load(path, allow_pickle=False) as z:
        return int(z["meta"][2])

