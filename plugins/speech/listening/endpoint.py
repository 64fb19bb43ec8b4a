"""When a command is over: the end-of-command policy, one object with one set of settings.

The endpointer (:mod:`.vad`) hears when the voice pauses; this policy says whether the words
heard so far are a whole command and how long the pause must be to end it:

- words that cannot be a whole command ("put the", "place it on", a cube named for an
  operation that still lacks its place) wait the endpointer's long ``silence``;
- a whole command ends after ``pause`` of the speaker's time per word, from the endpointer's
  ``quick_silence`` to ``pause_max``, so that a slow speaker's pause between two words does
  not cut it, and "yes" is answered at once;
- a pick or take may go on with where the cube goes ("take my cube ... and put it on the B"):
  it waits ``go_on`` of a word, from the ``hangover`` to ``go_on_max``, unless its last word
  never comes before "and" in the domain;
- an answer (no cube operation) whose last word ends none of its sentences is not taken as
  whole: the understanding tolerates misheard words, so "good up" passes for a greeting, but
  it was "pick up the cube ...", cut at its first pause;
- words that are likely whole but not surely -- they name a known intent and do not look
  like the start of a longer command, but the understanding is unsure or an answer ends as
  none of its sentences do -- end after ``doubt``: longer than a pause between two words, so
  a command that goes on is not cut, shorter than the ``silence`` that words which look like
  the start of a longer command ("put the", "place it on") wait.  Words that look like such a
  start wait the silence even when one of the recogniser's next best guesses is a whole
  command: "put the black A" nearly always has one ("put to the black A"), and it goes on.

Which words end which commands, and which come before "and", are read from the domain file's
templates, never listed here.  The settings are the ``vad`` section of the plugin config; their
defaults are in :data:`..config.DEFAULTS` alone.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..understanding.understand import UNKNOWN, Understanding, Understood


@dataclass(frozen=True)
class Pauses:
    """The policy's settings, in seconds or in words of the speaker's pace (see the module)."""

    go_on: float
    go_on_max: float
    pause: float
    pause_max: float
    hangover: float
    quick_silence: float
    doubt: float                    # the pause that ends words likely, not surely, whole
    complete_confidence: float      # the understanding's least probability for a whole command

    @classmethod
    def of(cls, vad: dict[str, Any]) -> Pauses:
        """From the merged ``vad`` config section."""
        return cls(**{k: float(vad[k]) for k in cls.__dataclass_fields__})


class CommandEnd:
    def __init__(self, understand: Understanding, pauses: Pauses) -> None:
        self.nlu, self.p = understand, pauses
        domain = understand.domain
        self.final_words = domain.final_words()
        # per intent: the words its commands have inside but never at the end ("on" in place)
        self.inner = {k: domain.words(k) - domain.final_words(k) for k, v in domain.intents.items()
                      if not v.unknown}
        # the words a command can have right before "and" ("take it from me ‖ and put it ...")
        self.joins = domain.words_before("and")
        # per answer (yes, greet, stop ...: no cube operation): the words its sentences end with
        self.answer_ends = {k: domain.final_words(k) for k, v in domain.intents.items()
                            if not v.unknown and not v.operation}

    def wait(self, text: str, per_word: float) -> float:
        """The pause that ends the whole command ``text``, said at ``per_word`` seconds a word."""
        return self.go_on_pause(per_word) if self.may_go_on(text) else self.end_pause(per_word)

    def go_on_pause(self, per_word: float) -> float:
        """The pause after which a pick or take that may go on is over."""
        return min(self.p.go_on_max, max(self.p.hangover, self.p.go_on * per_word))

    def end_pause(self, per_word: float) -> float:
        """The pause after which any other whole command is over."""
        return min(self.p.pause_max, max(self.p.quick_silence, self.p.pause * per_word))

    def may_go_on(self, text: str) -> bool:
        """Whether a whole command only puts a cube into the gripper (pick, take) and its last
        word can come before "and"."""
        sides = self._sides(self.nlu(text).name)
        return last_word(text) in self.joins and sides.get("destination") == "gripper"

    def looks_whole(self, text: str) -> bool:
        """Whether words that are no whole command still look like one rather than the start
        of a longer one: they name a known intent and do not look like its start
        (:meth:`may_continue`), so they end after ``doubt``, not the long silence."""
        return self.nlu(text).name != UNKNOWN and not self.may_continue(text)

    def may_continue(self, text: str) -> bool:
        """Whether the words look like the start of a longer command: they end in a word no
        command of their intent ends with, or name a cube for an operation that still lacks
        its place."""
        last = last_word(text)
        if last not in self.final_words:
            return True
        u = self.nlu(text)
        if last in self.inner.get(u.name, ()):
            return True
        return bool(u.entities) and any(u.entities["source"].values()) and self._lacks(u)[1]

    def is_complete(self, text: str) -> bool:
        """Whether the words so far make a whole command that cannot be going on."""
        last = last_word(text)
        if last not in self.final_words:
            return False
        u = self.nlu(text)
        if u.name == UNKNOWN or u.confidence < self.p.complete_confidence:
            return False
        if last in self.inner.get(u.name, ()):
            return False
        return not u.entities or not any(self._lacks(u))

    def ends_as_said(self, text: str) -> bool:
        """Whether words understood as an answer end as one of its sentences does (a cube
        command: always, since it has many wordings and may end misheard)."""
        ends = self.answer_ends.get(self.nlu(text).name)
        return ends is None or last_word(text) in ends

    def _lacks(self, u: Understood) -> tuple[bool, bool]:
        """Whether a cube command still lacks the cube it takes from the table, and the place
        on the table it puts to."""
        sides = self._sides(u.name)
        src, dst = u.entities["source"], u.entities["destination"]
        return (sides["source"] == "table" and not any(src.values()),
                sides["destination"] == "table" and not any(dst.values()) and "relation" not in u.entities)

    def _sides(self, intent: str) -> dict[str, str]:
        op = self.nlu.domain.intents[intent].operation
        return self.nlu.domain.operations[op] if op else {}


def last_word(text: str) -> str:
    """The last word, a letter as ``"<letter>"`` (as the domain's word sets write it)."""
    last = text.split()[-1]
    return "<letter>" if len(last) == 1 and last.isupper() else last
