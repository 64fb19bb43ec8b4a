"""Where each person's voice adaptation (:mod:`.adapt`) is kept, beside the user store that
WS1 and WS2 share: ``$XDG_DATA_HOME/rosa/voices`` (else ``~/.local/share/rosa/voices``)
holds ``user-<id>.means``, the adapted model, and ``user-<id>.sentences.npz``, what it was
learnt from."""

from __future__ import annotations

import os
from pathlib import Path


def default_folder() -> Path:
    data = os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share"
    return Path(data) / "rosa" / "voices"


def voice_file(folder: Path, user_id: int) -> Path:
    return folder / f"user-{int(user_id)}.means"


def sentences_file(folder: Path, user_id: int) -> Path:
    """The sentences a voice was learnt from (features, no audio), to learn on from."""
    return folder / f"user-{int(user_id)}.sentences.npz"
