"""The cube module of the RoSA paper (5.3): the virtual cubes and the rules that move them.

``logic`` resolves partial ``CubeMessage``s against the scene and turns a ``CubeAction`` into
one or two ``RobotAction``s, or a refusal with a reason; ``plugin`` puts it on the bus.
"""
