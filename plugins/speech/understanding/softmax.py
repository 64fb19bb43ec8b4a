"""Multinomial logistic regression over sparse string features, in numpy.

Used twice by the NLU: once over a sentence's n-grams for the intent, once over each word's
context for its entity tag.  Training is mini-batch Adam with L2, seeded, so the same data
gives the same weights on every machine; the weights are saved as float16 (they are small).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np


class SoftmaxModel:
    def __init__(self, features: list[str], labels: list[str], weights: np.ndarray | None = None) -> None:
        self.features = features
        self.index = {f: i for i, f in enumerate(features)}
        self.labels = labels
        self.W = (weights if weights is not None
                  else np.zeros((len(features) + 1, len(labels)), np.float32))  # last row: bias

    def _ids(self, feats: Sequence[str]) -> list[int]:
        ids = [self.index[f] for f in feats if f in self.index]
        ids.append(len(self.features))
        return ids

    def probabilities(self, feats: Sequence[str]) -> np.ndarray:
        z = self.W[self._ids(feats)].astype(np.float32).sum(axis=0)
        z = np.exp(z - z.max())
        return z / z.sum()

    def predict_many(self, rows: Sequence[Sequence[str]]) -> np.ndarray:
        """Probabilities for several feature lists at once: (rows, labels)."""
        ids = [self._ids(r) for r in rows]
        starts = np.cumsum([0] + [len(i) for i in ids[:-1]])
        z = np.add.reduceat(self.W[np.concatenate(ids)].astype(np.float32), starts, axis=0)
        z = np.exp(z - z.max(axis=1, keepdims=True))
        return z / z.sum(axis=1, keepdims=True)

    # -- training -------------------------------------------------------------------
    @classmethod
    def train(cls, rows: Sequence[Sequence[str]], labels: Sequence[str], *, epochs: int = 4,
              batch: int = 256, lr: float = 0.05, l2: float = 1e-6, min_count: int = 2,
              weights: Sequence[float] | None = None, seed: int = 0,
              progress: Callable[[int], None] | None = None) -> SoftmaxModel:
        counts: dict[str, int] = {}
        for r in rows:
            for f in set(r):
                counts[f] = counts.get(f, 0) + 1
        features = sorted(f for f, c in counts.items() if c >= min_count)
        names = sorted(set(labels))
        model = cls(features, names)
        lab = {n: i for i, n in enumerate(names)}
        ids = [np.array(model._ids(r), np.int64) for r in rows]
        y = np.array([lab[x] for x in labels])
        w = np.ones(len(y), np.float32) if weights is None else np.asarray(weights, np.float32)
        rng = np.random.default_rng(seed)
        W = np.zeros_like(model.W)
        m, v = np.zeros_like(W), np.zeros_like(W)
        step = 0
        for _ in range(epochs):
            order = rng.permutation(len(y))
            for k in range(0, len(order), batch):
                sel = order[k:k + batch]
                lens = np.array([len(ids[i]) for i in sel])
                flat = np.concatenate([ids[i] for i in sel])
                starts = np.concatenate([[0], np.cumsum(lens)[:-1]])
                z = np.add.reduceat(W[flat], starts, axis=0)
                z = np.exp(z - z.max(axis=1, keepdims=True))
                p = z / z.sum(axis=1, keepdims=True)
                p[np.arange(len(sel)), y[sel]] -= 1.0
                p *= (w[sel] / w[sel].sum())[:, None]
                g = np.zeros_like(W)
                np.add.at(g, flat, np.repeat(p, lens, axis=0))
                g += l2 * W
                step += 1
                m = 0.9 * m + 0.1 * g
                v = 0.999 * v + 0.001 * g * g
                W -= lr * (m / (1 - 0.9 ** step)) / (np.sqrt(v / (1 - 0.999 ** step)) + 1e-8)
                if progress is not None:
                    progress(len(sel))
        model.W = W
        return model

    # -- storage --------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {"features": self.features, "labels": self.labels,
                "weights": self.W.astype(np.float16)}

    @classmethod
    def from_dict(cls, data: dict) -> SoftmaxModel:
        return cls(list(data["features"]), list(data["labels"]), np.asarray(data["weights"], np.float32))
