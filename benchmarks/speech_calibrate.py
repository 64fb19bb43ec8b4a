"""Fit the speech plugin's confidence (``plugins/speech/understanding/confidence.yaml``) on the dev
split of the last speech benchmark run, and say how it does on test.

    python benchmarks/speech_calibrate.py [--cache DIR] [--write]

It reads the per-command results that ``benchmarks/speech.py`` keeps in its cache folder
(``results.json``), recomputes the features of :mod:`rosa.plugins.speech.understanding.confidence`
from what was heard, and fits a logistic regression of "intent and every entity right" on
the dev commands (every noise level).  Then it moves the bias down until, on dev, at most
``--target`` of the commands would be wrong and at or above WS1's ``confirm_below``.  Test is
printed beside dev and never used.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from harness import revision  # noqa: E402
from rosa.plugins.speech.domain import load_domain  # noqa: E402
from rosa.plugins.speech.understanding import train as nlu_train  # noqa: E402
from rosa.plugins.speech.understanding.confidence import FEATURES, features  # noqa: E402
from rosa.plugins.speech.understanding.features import shape, tokens  # noqa: E402
from speech_run import confirm_below, wrong  # noqa: E402

WEIGHTS = Path(__file__).resolve().parent.parent / "plugins" / "speech" / "nlu" / "confidence.yaml"


def rows(results: dict, split: str, nlu, domain) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Features, right (1) or wrong (0), and whether it was understood as a cube command."""
    X, y, cube = [], [], []
    for name, items in results.items():
        if not name.startswith(f"{split} plain") or isinstance(items, str):
            continue
        for entry in items:
            item, r = entry["item"], entry["result"]
            if not r["intent"]:
                continue
            u = nlu(r["hyp"])
            words = tokens(r["hyp"])
            accepted = bool(domain.accepts([shape(w) for w in words]))
            X.append(features(u.confidence, r["stt"], accepted, len(words)))
            y.append(0.0 if wrong(item, r) else 1.0)
            cube.append(r["intent"] in domain.intents and bool(domain.intents[r["intent"]].operation))
    return np.array(X), np.array(y), np.array(cube)


def fit(X: np.ndarray, y: np.ndarray, l2: float = 1e-2, steps: int = 50) -> np.ndarray:
    """Logistic regression by Newton's method, a little L2 on all but the bias."""
    w = np.zeros(X.shape[1])
    reg = np.full(X.shape[1], l2)
    reg[-1] = 0.0
    for _ in range(steps):
        p = 1 / (1 + np.exp(-X @ w))
        grad = X.T @ (p - y) + reg * w
        hess = (X * (p * (1 - p))[:, None]).T @ X + np.diag(reg + 1e-9)
        w -= np.linalg.solve(hess, grad)
    return w


def wrong_run(X: np.ndarray, y: np.ndarray, cube: np.ndarray, w: np.ndarray, threshold: float) -> float:
    p = 1 / (1 + np.exp(-X @ w))
    return float(np.mean((y == 0) & cube & (p >= threshold)))


def asked(X: np.ndarray, y: np.ndarray, cube: np.ndarray, w: np.ndarray, threshold: float) -> float:
    """Right cube commands that would be asked about: the price of the threshold."""
    p = 1 / (1 + np.exp(-X @ w))
    return float(np.mean((y == 1) & cube & (p < threshold)) / max(np.mean(cube & (y == 1)), 1e-9))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cache", default=str(Path("/tmp") / "rosa-speech-bench"))
    ap.add_argument("--target", type=float, default=0.01,
                    help="most dev commands wrong and at or above the threshold (default 1 %%)")
    ap.add_argument("--write", action="store_true", help="write plugins/speech/understanding/confidence.yaml")
    args = ap.parse_args(argv)
    results = json.loads((Path(args.cache) / "results.json").read_text(encoding="utf-8"))
    domain = load_domain()
    nlu = nlu_train.load(domain)
    threshold = confirm_below()
    dev, test = rows(results, "dev", nlu, domain), rows(results, "test", nlu, domain)
    w = fit(dev[0], dev[1])
    shift = 0.0
    while wrong_run(*dev, w - shift * np.eye(len(w))[-1], threshold) > args.target and shift < 20:
        shift += 0.05
    w[-1] -= shift
    print(f"fitted on {len(dev[1])} dev commands ({np.mean(dev[1] == 0):.1%} wrong); bias moved by "
          f"{-shift:.2f}")
    for name, part in (("dev", dev), ("test", test)):
        if len(part[1]):
            print(f"{name}: wrong and at or above {threshold:g}: {wrong_run(*part, w, threshold):.1%}; "
                  f"right cube commands asked about: {asked(*part, w, threshold):.1%} "
                  f"({len(part[1])} commands)")
    if args.write:
        run = results.get("revision", revision())
        lines = [f"# Fitted by benchmarks/speech_calibrate.py on {len(dev[1])} dev commands of the speech",
                 f"# benchmark run at git {run} ({time.strftime('%Y-%m-%d')}); refit after a change to",
                 "# the recogniser or the understanding (plugins/speech/understanding/confidence.py).",
                 "weights:"] + [f"  {k}: {v:.4f}" for k, v in zip(FEATURES, w)]
        WEIGHTS.write_text("\n".join(lines) + "\n", encoding="utf-8")
        print(f"wrote {WEIGHTS}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
