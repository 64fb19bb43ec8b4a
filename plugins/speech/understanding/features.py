"""Words to features: normalising text, then n-grams for intents and contexts for tags.

The recogniser writes letters as one capital (``put the black A there``); typed or injected
text may write ``the black a``, ``letter b`` or ``bee``.  :func:`tokens` lowers everything
but such capitals; the features replace a capital by ``<L>`` so that the models learn where a
letter stands, not which one it is, and work for any letter set.  A word the domain never
uses reaches the models as ``<oov>``; training puts such words into its sentences, so that
"hang on stop" is a stop and not an unknown sentence.
"""

from __future__ import annotations

import re

_SPLIT = re.compile(r"[^\w']+")
OOV = "<oov>"          # any word the domain never uses: the models learn to look past it
_WINDOW = 2


def tokens(text: str) -> list[str]:
    """Words of ``text``: lower case, except single capital letters (spoken letter names)."""
    out = []
    for w in _SPLIT.split(text.strip()):
        if not w:
            continue
        out.append(w if len(w) == 1 and w.isalpha() and w.isupper() else w.lower())
    return out


def shape(word: str) -> str:
    return "<L>" if len(word) == 1 and word.isupper() else word


def sentence_features(words: list[str]) -> list[str]:
    """Unigrams and bigrams with sentence boundaries, and the sentence's length bucket."""
    w = ["<s>"] + [shape(x) for x in words] + ["</s>"]
    feats = [f"u={x}" for x in w[1:-1]]
    feats += [f"b={a}_{b}" for a, b in zip(w, w[1:])]
    feats += [f"t={a}_{b}_{c}" for a, b, c in zip(w, w[1:], w[2:])]
    feats.append(f"len={min(len(words), 12) // 3}")
    return feats


def token_features(words: list[str]) -> list[list[str]]:
    """For each word: itself, its neighbours, and every word before and after it."""
    s = [shape(x) for x in words]
    pad = ["<s>"] * _WINDOW + s + ["</s>"] * _WINDOW
    rows = []
    for i, word in enumerate(s):
        j = i + _WINDOW
        f = [f"w={word}", f"p1={pad[j - 1]}", f"p2={pad[j - 2]}", f"n1={pad[j + 1]}",
             f"n2={pad[j + 2]}", f"p1w={pad[j - 1]}_{word}", f"wn1={word}_{pad[j + 1]}",
             f"p2p1={pad[j - 2]}_{pad[j - 1]}", f"n1n2={pad[j + 1]}_{pad[j + 2]}",
             f"pos={min(i, 8)}", f"rpos={min(len(s) - 1 - i, 8)}"]
        f += [f"after={x}" for x in sorted(set(s[:i]))]     # sorted: one order in every process
        f += [f"before={x}" for x in sorted(set(s[i + 1:]))]
        rows.append(f)
    return rows
