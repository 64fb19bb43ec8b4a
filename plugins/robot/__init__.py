"""The robot module of the RoSA paper (5.2): a queue of RobotActions and its backends.

Backends (``backend.Backend``): ``dryrun`` (instant, exact), ``mujoco`` (a UR5e-class arm
with a two-finger gripper in physics) and ``rtde`` (a real UR through ur-rtde).
"""
