"""The primitives of the interaction module (paper 5.8): who is there, and how a spoken
command and the pointing gesture combine.  The flow itself (Active Session, tutorial,
dialogue repair, fusion) is YAML in ``behaviours/``; this package offers only the
conditions and functions those files call.
"""
