"""Modality plugins for the RoSA engine (face, speech, gesture, robot, ...).

Each subpackage holds one modality and reaches the engine only through the hooks in
``rosa.engine.hookspecs``; the engine never imports anything from here.
"""
