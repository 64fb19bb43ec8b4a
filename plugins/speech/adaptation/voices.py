"""Where each person's voice adaptation (:mod:`.adapt`) is kept, beside the user store that
WS1 and WS2 share: ``$XDG_DATA_HOME/rosa/voices`` (else ``~/.local/share/rosa/voices``)
holds ``user-<id>.means``, ``.var`` and ``.sendump``, the adapted model, and
``user-<id>.sentences.npz``, what it was learnt from.

They are personal data: the folder is ``0o700`` and every file ``0o600``, whatever the umask
(:mod:`rosa.engine.private`), and :func:`user_files` names a person's files for
``rosa-engine users forget`` (the hook ``rosa_user_files``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rosa.engine.paths import data_dir
from rosa.engine.private import tighten


def default_folder() -> Path:
    return data_dir() / "voices"


def user_files(folder: Path, user_id: int) -> list[Path]:
    """Every file kept about this user in ``folder``, a temporary one left by a write cut
    short included."""
    return sorted(p for p in Path(folder).glob(f"user-{int(user_id)}.*") if p.is_file())


def protect(folder: Path) -> list[Path]:
    """Tighten a voices folder and the files in it that others may read (an older RoSA made
    them so); what was tightened."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    return [p for p in (folder, *sorted(folder.iterdir())) if tighten(p)]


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
