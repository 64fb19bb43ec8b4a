"""The interaction primitives as an engine plugin.

It watches ``body``, ``attention`` and ``selection`` to know who is there, and offers
functions for guards and arguments:

- people: ``body_of(face)`` (the body whose box overlaps the face most), ``attentive(id)``,
  ``attentive_count()``, ``from_session(message)`` (an intent's speaker or a selection's
  body is the signed-in person), ``unattributed(message)`` (untagged, and others are
  attentive: nobody can tell who spoke), ``addressed(message)`` (the signed-in person's, or
  untagged while they are attentive and the robot listens to them alone);
- pointing: ``selection_near(t, before, after)`` (the latest selection of the session's
  person in that window around time t, as ``[x, y]``), ``selections_after(t)``;
- commands (see ``fusion``): ``command_from(intent)``, ``is_cube_op``, ``needs_spot``,
  ``unspecified``, ``fill``, ``put``, ``answer``, ``low_confidence``, ``cube_action``,
  ``describe``, ``which``, ``slot_of``.

Selections are only recorded from the signed-in person (blackboard ``session_body``), timed by
their own timestamps, and not while ``gesture_paused`` is true (the robot is moving, paper
5.8.1); one that does not say whose pointing it is, or is someone else's, is logged and
ignored.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from rosa.engine import PluginContext, Subscriber, hookimpl
from rosa.engine.messages import Selection

from . import fusion
from .people import People


class InteractionPlugin:
    def __init__(self) -> None:
        self.people = People()
        self.context: PluginContext = None  # type: ignore[assignment]  # set in rosa_configure

    @hookimpl
    def rosa_config_schema(self) -> dict:
        return {"type": "object", "additionalProperties": False,
                "properties": {"forget_after": {"type": "number", "exclusiveMinimum": 0,
                                                "description": "seconds a body stays tracked"},
                               "min_iou": {"type": "number", "minimum": 0, "maximum": 1}}}

    @hookimpl
    def rosa_configure(self, config: dict, context: PluginContext) -> None:
        self.context = context
        self.people = People(forget_after=config.get("forget_after", 2.0),
                             min_iou=config.get("min_iou", 0.05))

    @hookimpl
    def rosa_subscriptions(self) -> dict[str, Subscriber]:
        return {"body": lambda m: self.people.see_body(m, self._now()),
                "attention": lambda m: self.people.see_attention(m, self._now()),
                "selection": self.on_selection}

    def on_selection(self, message: Selection) -> None:
        bb = self.context.blackboard
        session = self._session()
        where = tuple(message.cell)
        if bb.get("gesture_paused"):
            self.context.log(f"selection at {where} ignored: the robot is moving")
        elif message.body_id < 0:
            self.context.log(f"selection at {where} ignored: it does not say whose pointing "
                             "it is (a Selection carries the body it came from)")
        elif session < 0:
            self.context.log(f"selection at {where} by body {message.body_id} ignored: "
                             "nobody is signed in")
        elif message.body_id != session:
            self.context.log(f"selection by body {message.body_id} ignored: not the "
                             f"signed-in person (body {session}); it was at {where}")
        else:
            # timed by when the pointing was made, not by the tick it arrives on
            self.people.see_selection(message, message.timestamp or self._now())

    def _now(self) -> float:
        return self.context.clock.now()

    def _session(self) -> int:
        session = self.context.blackboard.get("session_body", -1)
        return session if isinstance(session, int) else -1

    def _near(self, t: Any, before: float, after: float) -> list | None:
        if t is None:
            return None
        sel = self.people.selection_between(t - before, t + after, self._session())
        return list(sel.cell) if sel else None

    def _after(self, t: Any) -> list:
        if t is None:
            return []
        return [list(s.cell) for s in self.people.selections_after(t, self._session())]

    def _vocabulary(self) -> Mapping[str, Any]:
        """The intents the loaded plugins declare (``rosa_intents``), read, never copied."""
        return self.context.intents

    def _command(self, intent: Any) -> dict | None:
        utterance = self.context.blackboard.get("utterance")
        end = utterance.end if utterance is not None and utterance.final and utterance.end else None
        return fusion.command_from(intent, end if end is not None else self._now(),
                                   self._vocabulary())

    def _is_command(self, intent: Any) -> bool:
        return fusion.is_cube_op(intent, self._vocabulary())

    @hookimpl
    def rosa_intent_fields(self) -> list[str]:
        return ["pending.op"]           # a command keeps the intent's name as its op

    @hookimpl
    def rosa_reads(self) -> dict[str, bool]:
        # whose pointing and speech count; pointing is ignored while the robot moves
        return {"session_body": True, "gesture_paused": False}

    def _speaker(self, message: Any) -> int:
        who = getattr(message, "speaker", getattr(message, "body_id", -1))
        return who if isinstance(who, int) else -1

    def _from_session(self, message: Any) -> bool:
        """Said (or pointed) by the signed-in person, or by someone untagged while only the
        signed-in person is attentive."""
        who, session = self._speaker(message), self._session()
        if who < 0:
            others = [p for p in self.people.attentive_people(self._now()) if p != session]
            return session >= 0 and not others
        return who == session

    def _unattributed(self, message: Any) -> bool:
        """Untagged, and not the signed-in person's for sure: someone else is attentive too
        (or they are not), so nobody can tell who said it."""
        return self._speaker(message) < 0 and not self._from_session(message)

    def _addressed(self, message: Any) -> bool:
        """Said by the signed-in person, or untagged while they are attentive (or nobody else
        is): for the states
        in which the robot listens to them alone (after their wake word, while it asks them a
        question), where an untagged answer is taken to be theirs."""
        who, session = self._speaker(message), self._session()
        if who < 0:
            return self._from_session(message) or (
                session >= 0 and self.people.attentive(session, self._now()))
        return who == session

    def _who_said(self, message: Any) -> str:
        """Who a message is from, for the log: 'body 2', 'body 1 (the signed-in person)'."""
        who = self._speaker(message)
        if who < 0:
            return "an untagged speaker"
        return f"body {who}" + (" (the signed-in person)" if who == self._session() else "")

    @hookimpl
    def rosa_conditions(self) -> dict[str, Any]:
        # lambdas read self.people when called: rosa_configure replaces it after this hook
        return {
            "body_of": lambda face: self.people.body_of(face, self._now()),
            "attentive": lambda person: self.people.attentive(person, self._now()),
            "attentive_count": lambda: len(self.people.attentive_people(self._now())),
            "selection_near": self._near,
            "selections_after": self._after,
            "from_session": self._from_session,
            "unattributed": self._unattributed,
            "addressed": self._addressed,
            "who_said": self._who_said,
            "command_from": self._command,
            "is_cube_op": self._is_command,
            "needs_spot": fusion.needs_spot,
            "unspecified": fusion.unspecified,
            "fill": fusion.fill,
            "put": fusion.put,
            "answer": fusion.answer,
            "low_confidence": fusion.low_confidence,
            "cube_action": fusion.cube_action,
            "describe": fusion.describe,
            "which": fusion.which,
            "slot_of": fusion.slot_of,
        }
