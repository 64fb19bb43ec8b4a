"""Messages the speech plugin adds: audio and text injected by scenarios and tests."""

from __future__ import annotations

from dataclasses import dataclass, field

from rosa.engine.messages import Message


@dataclass(frozen=True, slots=True)
class AudioFile(Message):
    """A WAV file to hear as if spoken into the microphone, from the time it arrives (a
    relative path starts at the workstation file's folder)."""

    path: str = field(metadata={"nonempty": True})


@dataclass(frozen=True, slots=True)
class SpeechText(Message):
    """Text to understand as if heard and recognised (typed input, tests): it is published as
    a final utterance and understood, whether or not the wake word was said."""

    text: str
    confidence: float = field(default=1.0, metadata={"range": (0.0, 1.0)})
