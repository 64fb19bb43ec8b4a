"""How sure the plugin is of an Intent: a logistic model over what the recogniser and the
understanding say, fitted on the benchmark's dev split (``benchmarks/speech_calibrate.py``).

The understanding's own probability says how well the words fit an intent, not whether the
words were heard right: a misheard "give me the black C" is a perfectly good command.  So the
confidence combines the understanding's probability with the recogniser's word posteriors,
whether the words are a sentence of the domain file's templates, and how long the sentence is,
with weights (``confidence.yaml``) fitted so that the confidence is the chance that the intent
and all its entities are right.  WS1 asks "Did you mean ...?" below its ``confirm_below``;
the fit moves its bias until, on dev, at most ``target`` of the commands are wrong at or above
that threshold, so that the threshold keeps what it promises on voices it was not fitted on
(the benchmark reports the test split beside dev).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import yaml

WEIGHTS = Path(__file__).with_name("confidence.yaml")
FEATURES = ("understanding", "recogniser", "templates", "words", "bias")


def features(understanding: float, recogniser: float, templates: bool, words: int) -> list[float]:
    """The model's inputs: the understanding's log odds, the recogniser's mean word posterior,
    1 for a sentence of the templates, the number of words / 10, and 1 (the bias)."""
    p = min(max(understanding, 1e-4), 1 - 1e-4)
    return [math.log(p / (1 - p)), recogniser, float(templates), words / 10, 1.0]


@dataclass(frozen=True)
class Confidence:
    weights: tuple[float, ...]

    @classmethod
    def load(cls, path: Path = WEIGHTS) -> Confidence:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
        return cls(tuple(float(data["weights"][k]) for k in FEATURES))

    def __call__(self, understanding: float, recogniser: float, templates: bool, words: int) -> float:
        z = sum(w * x for w, x in zip(self.weights, features(understanding, recogniser, templates, words)))
        return 1 / (1 + math.exp(-max(min(z, 30.0), -30.0)))
