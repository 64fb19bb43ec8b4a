"""The robot plugin's panel in the live view: what the arm does now and what is queued."""

from __future__ import annotations

from typing import Any

from rich.text import Text

STYLES = {"ready": "green", "busy": "yellow", "error": "bold red"}


def robot_panel(backend: str, state: Any, detail: str = "") -> Text:
    """``mujoco busy pick (10,6,2), then give``, and the phase of the current action
    (``moving above the cube``) on a second line."""
    if state is None:
        return Text(f"{backend} not started", "dim")
    text = Text.assemble(f"{backend} ", (state.state, STYLES.get(state.state, "")),
                         no_wrap=True, overflow="ellipsis")
    if state.current is not None:
        pos = state.current.position
        where = "" if pos is None else " (" + ",".join(f"{v:g}" for v in pos) + ")"
        text.append(f" {state.current.mode}{where}")
    if state.queue:
        text.append(", then " + ", ".join(a.mode for a in state.queue), "dim")
    if state.message:
        text.append(f"  {state.message}", "red" if state.state == "error" else "dim")
    if state.current is not None and detail:
        text.append(f"\n  {detail}", "dim")
    return text
