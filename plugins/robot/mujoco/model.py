"""The MJCF model of WS1, built in code from a scene file: table, UR5e-class arm, gripper, cubes.

Frames and units: metres, kilograms, seconds, radians.  The MuJoCo world frame *is* the table
frame of :mod:`rosa.plugins.scene.grid` (origin at grid point (0, 0), z up, the table top at
z = 0).  The arm's base stands on the table top at the scene's ``robot_base`` pose; its six
bodies follow the UR5e's published DH parameters (:mod:`.kinematics`), one body per DH frame,
so MuJoCo's joint angles *are* the DH angles and the analytic IK needs no offsets.

The gripper stands in for an OnRobot RG6: a housing on the flange and two fingers on slide
joints (0-80 mm each, so 0-160 mm opening), coupled by an equality and driven by one
force-limited position actuator on their mean, so a closing grasp centres the cube and holds it
by friction.  The TCP (site ``tcp``) lies :data:`TOOL_LENGTH` below the flange, between the
finger pads.  Cubes are free bodies ``cube<id>_<colour>_<letter>`` (PLA, 40 g; the id is the
cube's number in the scene file, so two black O are two bodies) with their letter
on every face, :data:`CUBE_GAP` under 5 cm as printed cubes are: two cubes side by side (grid
points 2 apart) then stand 0.6 mm apart, so setting one down beside another does not shove the
other (with exactly 5 cm it moves 1-1.5 mm).  The hand-over tray is a painted square (visual
only) at ``HANDOVER``.

Collision groups: the table and cubes collide with each other and with the gripper; the arm's
links (capsules) collide with cubes only; nothing of the arm collides with itself.

Solver: 2 ms steps, ``implicitfast`` (the actuators' damping is integrated implicitly),
elliptic friction cones with ``impratio`` 10 (stiffer friction for grasps), the Newton solver
with its default iterations: cutting its line search short (``ls_iterations`` 10) made cubes
gain energy and fly off the table; noslip iterations did not reduce the creep of a held cube
(the planner measures and corrects it instead) and cost speed, so there are none.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from rosa.engine.messages import CubeMessage
from rosa.plugins.robot.backend import HANDOVER
from rosa.plugins.scene.scenefile import SceneFile

from . import kinematics as kin
from ._mj import mujoco
from .textures import cube_face, grid_image, png

TOOL_LENGTH = 0.20        # flange -> TCP, metres (RG6 with its coupling)
FINGER_TRAVEL = 0.08      # each finger: 0..80 mm from the centre line -> 0..160 mm stroke
PAD_HALF = (0.012, 0.004, 0.016)    # finger pad half sizes (x along the pad, y thickness, z)
GRIP_FORCE = 40.0         # N per finger pad (the RG6 does 25-120 N)
CUBE_MASS = 0.040         # kg
CUBE_GAP = 0.0006         # m: printed cubes are this much under 5 cm, so neighbours are not shoved
TIMESTEP = 0.002
LINK_MASS = (3.761, 8.058, 2.846, 1.37, 1.3, 0.365)     # UR5e links (ur_description)
KP = (3000.0, 3000.0, 2000.0, 500.0, 500.0, 300.0)      # joint position gains, N m / rad
TORQUE = (150.0, 150.0, 150.0, 28.0, 28.0, 28.0)        # UR5e joint torque limits, N m
LINK_RADIUS = (0.06, 0.055, 0.045, 0.04, 0.04, 0.035)


@dataclass(frozen=True)
class Built:
    """A compiled model and what the backend needs to know about it."""

    model: mujoco.MjModel
    cubes: dict[int, str]                       # cube id -> body (and free joint) name
    table_extent: tuple[float, float, float, float]   # xmin, xmax, ymin, ymax (metres)


def cube_name(cube: CubeMessage) -> str:
    return f"cube{cube.id}_{cube.color}_{cube.letter}"


def _f(*v: float) -> str:
    return " ".join(f"{x:.6g}" for x in v)


def _xyaxes(pos: np.ndarray, target: np.ndarray) -> str:
    """Camera axes looking from ``pos`` at ``target`` with the image's up towards world z."""
    fwd = (target - pos) / np.linalg.norm(target - pos)
    x = np.cross(fwd, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(x, fwd)
    return _f(*x, *y)


def _arm(base_xyz: tuple[float, float, float], base_yaw: float) -> str:
    """The arm's bodies, one per DH frame (link i carries joint i), and the gripper."""
    blue, grey = "0.32 0.52 0.72 1", "0.78 0.80 0.82 1"
    out = [f'<body name="robot_base" pos="{_f(*base_xyz)}" euler="0 0 {math.radians(base_yaw):.6g}">',
           f'<geom type="cylinder" size="0.075 0.045" pos="0 0 0.045" rgba="{grey}" class="arm"/>']
    for i in range(6):
        d, a, r = kin.D[i], kin.A[i], LINK_RADIUS[i]
        pos = (0.0, 0.0, 0.0) if i == 0 else (kin.A[i - 1], 0.0, kin.D[i - 1])
        roll = 0.0 if i == 0 else kin.ALPHA[i - 1]
        inertia = LINK_MASS[i] * (r ** 2 + (abs(a) + d) ** 2 / 12)
        out += [
            f'<body name="link{i + 1}" pos="{_f(*pos)}" euler="{roll:.6g} 0 0" gravcomp="1">',
            f'<inertial pos="{_f(a / 2, 0, d / 2)}" mass="{LINK_MASS[i]}" '
            f'diaginertia="{_f(inertia, inertia, LINK_MASS[i] * r * r)}"/>',
            f'<joint name="joint{i + 1}" axis="0 0 1" range="{-kin.LIMIT:.6f} {kin.LIMIT:.6f}" '
            f'armature="{0.2 if i < 3 else 0.05}" damping="{2.0 if i < 3 else 0.5}"/>',
            f'<geom type="cylinder" size="{_f(r + 0.005, r + 0.01)}" rgba="{blue}" class="arm"/>',
        ]
        if d > 0:
            out.append(f'<geom type="capsule" fromto="0 0 0 0 0 {d}" size="{r * 0.85:.4f}" '
                       f'rgba="{grey}" class="arm"/>')
        if a != 0:
            out.append(f'<geom type="capsule" fromto="0 0 {d} {a} 0 {d}" size="{r * 0.85:.4f}" '
                       f'rgba="{grey}" class="arm"/>')
    out += [f'<body name="flange" pos="0 0 {kin.D[5]}" gravcomp="1">', _gripper(), "</body>"]
    return "\n".join(out) + "</body>" * 7


def _gripper() -> str:
    """RG6-like gripper in the flange frame (tool z out of the flange, fingers along tool y)."""
    dark, pad = "0.22 0.22 0.24 1", "0.1 0.1 0.1 1"
    parts = [
        '<inertial pos="0 0 0.08" mass="1.05" diaginertia="0.004 0.004 0.002"/>',
        f'<geom type="cylinder" size="0.038 0.01" pos="0 0 0.01" rgba="{dark}" class="arm"/>',
        f'<geom type="box" size="0.03 0.045 0.05" pos="0 0 0.07" rgba="{dark}" class="arm"/>',
        f'<geom type="box" size="0.018 0.095 0.012" pos="0 0 0.128" rgba="{dark}" class="arm"/>',
        f'<site name="tcp" pos="0 0 {TOOL_LENGTH}" size="0.004" rgba="1 0 0 0"/>',
    ]
    for side, sign in (("left", 1), ("right", -1)):
        px, py, pz = PAD_HALF
        parts += [
            f'<body name="finger_{side}" gravcomp="1">',
            '<inertial pos="0 0 0.17" mass="0.1" diaginertia="0.0001 0.0001 0.00002"/>',
            f'<joint name="finger_{side}" type="slide" axis="0 {sign} 0" range="0 {FINGER_TRAVEL}" '
            'armature="0.05" damping="5"/>',
            # the plate stands behind the pad, 8 mm back from the cube face: only pads touch
            f'<geom type="box" size="0.011 0.005 0.0375" pos="0 {sign * (2 * py + 0.005)} 0.1625" '
            f'rgba="{dark}" class="finger"/>',
            f'<geom name="pad_{side}" type="box" size="{_f(px, py, pz)}" '
            f'pos="0 {sign * py} {TOOL_LENGTH}" rgba="{pad}" class="pad"/>',
            "</body>",
        ]
    return "\n".join(parts)


def table_extent(scene: SceneFile) -> tuple[float, float, float, float]:
    """The table top (xmin, xmax, ymin, ymax): the grid, the robot's base and the tray on it."""
    g, base = scene.grid, scene.robot_base
    gx, gy = g.columns * g.cell, g.rows * g.cell
    return (min(-0.06, HANDOVER[0] - 0.1), max(gx + 0.06, base.x + 0.12),
            min(-0.06, HANDOVER[1] - 0.1), max(gy + 0.06, base.y + 0.12))


def _table(scene: SceneFile) -> str:
    """Light, cameras, the table with its grid, legs and the hand-over tray."""
    g = scene.grid
    gx, gy = g.columns * g.cell, g.rows * g.cell
    xmin, xmax, ymin, ymax = table_extent(scene)
    cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
    top = _xyaxes(np.array([cx, cy, 1.6]), np.array([cx, cy + 1e-3, 0.0]))
    ov_pos, ov_at = np.array([gx / 2 + 0.35, ymin - 0.6, 1.1]), np.array([gx / 2, gy * 0.7, 0.15])
    hx, hy = HANDOVER
    legs = "".join(f'<geom type="box" size="0.03 0.03 0.35" pos="{_f(lx, ly, -0.39)}" '
                   'rgba="0.3 0.3 0.32 1" class="visual"/>'
                   for lx in (xmin + 0.05, xmax - 0.05) for ly in (ymin + 0.05, ymax - 0.05))
    return f"""
<light pos="{_f(cx, cy - 0.3, 2.5)}" dir="0.1 0.3 -1" directional="true" diffuse="0.45 0.45 0.45"
       specular="0.1 0.1 0.1" castshadow="true"/>
<camera name="table_top" pos="{_f(cx, cy, 1.6)}" xyaxes="{top}" fovy="45"/>
<camera name="overview" pos="{_f(*ov_pos)}" xyaxes="{_xyaxes(ov_pos, ov_at)}" fovy="45"/>
<geom name="table" type="box" size="{_f((xmax - xmin) / 2, (ymax - ymin) / 2, 0.02)}"
      pos="{_f(cx, cy, -0.02)}" rgba="0.55 0.57 0.6 1" contype="1" conaffinity="1"
      friction="0.4 0.005 0.0001"/>
<geom name="grid" type="plane" size="{_f(gx / 2, gy / 2, 0.01)}" pos="{_f(gx / 2, gy / 2, 0.0002)}"
      material="grid" class="visual"/>
<geom name="handover_tray" type="box" size="0.06 0.06 0.0002" pos="{_f(hx, hy, 0.0002)}"
      rgba="0.25 0.65 0.35 1" class="visual"/>
<geom name="handover_inner" type="box" size="0.05 0.05 0.0003" pos="{_f(hx, hy, 0.0003)}"
      rgba="0.55 0.8 0.6 1" class="visual"/>
{legs}"""


def _cubes(scene: SceneFile, assets: dict[str, bytes]) -> tuple[str, str]:
    """The cubes' bodies and their textures (the face PNGs go into ``assets``)."""
    g = scene.grid
    half = (g.cube - CUBE_GAP) / 2
    bodies, textures = [], []
    for cube in scene.cubes:
        name = cube_name(cube)
        assets[f"{name}.png"] = png(cube_face(cube.letter, cube.color))
        textures.append(f'<texture name="{name}" type="cube" file="{name}.png"/>'
                        f'<material name="{name}" texture="{name}" specular="0.15" shininess="0.2"/>')
        x, y, _ = g.to_table(*cube.position)
        z = (cube.position[2] - 0.5) * (g.cube - CUBE_GAP)      # resting on the one below
        bodies.append(f'<body name="{name}" pos="{_f(x, y, z)}"><freejoint name="{name}"/>'
                      f'<geom name="{name}" type="box" size="{_f(half, half, half)}" '
                      f'mass="{CUBE_MASS}" material="{name}" class="cube"/></body>')
    return "\n".join(bodies), "\n".join(textures)


def _actuators() -> str:
    arm = "\n".join(f'<position name="joint{i + 1}" joint="joint{i + 1}" kp="{KP[i]}" dampratio="1" '
                    f'ctrlrange="{-kin.LIMIT} {kin.LIMIT}" forcerange="{-TORQUE[i]} {TORQUE[i]}"/>'
                    for i in range(6))
    return f"""{arm}
<position name="gripper" tendon="grip" kp="4000" dampratio="1" ctrlrange="0 {FINGER_TRAVEL}"
          forcerange="{-2 * GRIP_FORCE} {2 * GRIP_FORCE}"/>"""


def build_xml(scene: SceneFile) -> tuple[str, dict[str, bytes]]:
    """The MJCF text of ``scene`` and the PNG images it names, by file name."""
    assets = {"grid.png": png(grid_image(scene.grid))}
    cubes, textures = _cubes(scene, assets)
    base = scene.robot_base
    xml = f"""<mujoco model="{scene.name}">
<compiler angle="radian" autolimits="true"/>
<option timestep="{TIMESTEP}" integrator="implicitfast" cone="elliptic" impratio="10"/>
<visual><global offwidth="1600" offheight="1200"/><quality shadowsize="4096"/>
<headlight ambient="0.3 0.3 0.3" diffuse="0.3 0.3 0.3" specular="0.05 0.05 0.05"/></visual>
<default>
  <geom solref="0.01 1" solimp="0.95 0.99 0.001"/>
  <default class="arm"><geom contype="2" conaffinity="0" density="0" group="1"/></default>
  <default class="finger"><geom contype="2" conaffinity="1" friction="0.6 0.01 0.0001" density="0"/></default>
  <default class="pad"><geom contype="2" conaffinity="1" condim="4" friction="1.2 0.02 0.0001"
    density="0"/></default>
  <default class="cube"><geom contype="1" conaffinity="3" condim="3" friction="0.45 0.005 0.0001"/></default>
  <default class="visual"><geom contype="0" conaffinity="0" group="2"/></default>
</default>
<asset>
<texture name="sky" type="skybox" builtin="gradient" rgb1="0.85 0.88 0.92" rgb2="0.55 0.6 0.66"
         width="64" height="64"/>
<texture name="grid" type="2d" file="grid.png"/>
<material name="grid" texture="grid" texrepeat="1 1" specular="0.1"/>
{textures}
</asset>
<worldbody>{_table(scene)}
{_arm((base.x, base.y, 0.0), base.yaw)}
{cubes}
</worldbody>
<tendon><fixed name="grip"><joint joint="finger_left" coef="0.5"/><joint joint="finger_right" coef="0.5"/>
</fixed></tendon>
<equality><joint joint1="finger_left" joint2="finger_right" solref="0.005 1"/></equality>
<actuator>
{_actuators()}
</actuator>
</mujoco>"""
    return xml, assets


def build_model(scene: SceneFile) -> Built:
    """Compile the model of ``scene`` (nothing is read from disk or the network)."""
    xml, assets = build_xml(scene)
    model = mujoco.MjModel.from_xml_string(xml, assets)
    cubes = {c.id: cube_name(c) for c in scene.cubes}
    return Built(model, cubes, table_extent(scene))


def initial_state(built: Built) -> mujoco.MjData:
    """Data at time 0: arm at home, gripper open 80 mm, cubes where the scene puts them."""
    m = built.model
    data = mujoco.MjData(m)
    for i in range(6):
        data.qpos[m.jnt_qposadr[m.joint(f"joint{i + 1}").id]] = kin.HOME[i]
    for side in ("left", "right"):
        data.qpos[m.jnt_qposadr[m.joint(f"finger_{side}").id]] = 0.04
    data.ctrl[:6] = kin.HOME
    data.ctrl[6] = 0.04
    mujoco.mj_forward(m, data)
    return data
