"""Messages the speech plugin adds: audio and text injected by scenarios and tests, and the
progress of a voice enrolment."""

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


@dataclass(frozen=True, slots=True)
class VoiceReading(Message):
    """A sentence read aloud for voice enrolment (``speech_read``): the words asked for, the
    words heard, whether the reading could be used, and how much has been read so far."""

    text: str
    heard: str = ""
    accepted: bool = False
    sentences: int = 0
    seconds: float = 0.0


@dataclass(frozen=True, slots=True)
class VoiceAdapted(Message):
    """A person's voice adaptation is made (``speech_adapt``), or why it is not (``error``)."""

    user_id: int
    sentences: int = 0
    seconds: float = 0.0
    error: str = ""
