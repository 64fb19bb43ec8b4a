"""Where each person's voice adaptation (:mod:`.adapt`) is kept: one means file per user id,
``$XDG_DATA_HOME/rosa/voices/user-<id>.means`` (else ``~/.local/share/rosa/voices``), beside
the user store that WS1 and WS2 share."""

from __future__ import annotations

import os
from pathlib import Path


def default_folder() -> Path:
    data = os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share"
    return Path(data) / "rosa" / "voices"


def voice_file(folder: Path, user_id: int) -> Path:
    return folder / f"user-{int(user_id)}.means"
