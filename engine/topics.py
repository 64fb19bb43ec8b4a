"""The standard topics of a workstation, one per stream, each with its message type."""

from __future__ import annotations

from . import messages as m

STANDARD_TOPICS: dict[str, type] = {
    # perception
    "body": m.Body,
    "face": m.Face,
    "attention": m.Attention,
    "utterance": m.Utterance,
    "wake_word": m.Utterance,
    "intent": m.Intent,
    "spot": m.Spot,
    "selection": m.Selection,
    # actions and feedback
    "cube_action": m.CubeAction,
    "robot_action": m.RobotAction,
    "robot_state": m.RobotState,
    "say": m.Say,
    "screen": m.Screen,
    "projector": m.ProjectorFrame,
}
