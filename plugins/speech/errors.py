"""The one error type of the speech plugin: a sentence naming what is wrong and where."""

from __future__ import annotations

from rosa.engine.errors import PluginError


class SpeechError(PluginError):
    """A missing device or package, a bad WAV file, an unknown voice, a bad domain file."""
