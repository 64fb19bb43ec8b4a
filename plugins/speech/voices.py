"""Where each person's voice adaptation (:mod:`.adapt`) is kept, beside the user store that
WS1 and WS2 share: ``$XDG_DATA_HOME/rosa/voices`` (else ``~/.local/share/rosa/voices``)
holds ``user-<id>.means``, ``.var`` and ``.sendump``, the adapted model, and
``user-<id>.sentences.npz``, what it was learnt from."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rosa.engine.paths import data_dir


def default_folder() -> Path:
    return data_dir() / "voices"


def voice_file(folder: Path, user_id: int) -> Path:
    return folder / f"user-{int(user_id)}.means"


def weights_file(means: str | Path) -> Path:
    """Where a voice's mixture weights are kept: beside its means, as ``.sendump``."""
    return Path(means).with_suffix(".sendump")


def variances_file(means: str | Path) -> Path:
    """Where a voice's variances are kept: beside its means, as ``.var``."""
    return Path(means).with_suffix(".var")


def sentences_file(folder: Path, user_id: int) -> Path:
    """The sentences a voice was learnt from (features, no audio), to learn on from."""
    return folder / f"user-{int(user_id)}.sentences.npz"


def learn(enrolment: Any, folder: Path, user_id: int, tau: float | None = None) -> tuple[Any, Path]:
    """Learn this user's voice from ``enrolment`` (an :class:`.adapt.Enrolment`), keep it and
    what it was learnt from; the voice and the file the recogniser loads.  ``tau``: the MAP
    prior, None for :data:`.adapt.TAU`."""
    voice = enrolment.adapt() if tau is None else enrolment.adapt(tau=tau)
    path = voice.write(voice_file(folder, user_id))
    enrolment.save(sentences_file(folder, user_id))
    return voice, path


def learn_on(enrolment: Any, folder: Path, user_id: int) -> bool:
    """Add what this user's voice was learnt from before, if anything; False if there was
    nothing.  A broken file is a SpeechError naming it."""
    saved = sentences_file(folder, user_id)
    if not saved.is_file():
        return False
    enrolment.load(saved)
    return True
