#!/usr/bin/env python3
"""Writes a zoo of legged URDF robots, seeded: robots gaitlab has never seen, spanning what
real robot files do, for the tests and the `zoo` bench.

    tools/make_zoo_robots.py --out DIR [--seed S] [--count N] [--com-offset SHARE]
                             [--joint-speeds LO,HI]

Writes DIR/zoo_S_K.urdf for K = 0 .. N-1 (a `.overlay.yaml` beside the robots that walk
along their own +y, saying `forward: +y`, the one key a user must give such a robot; the
shank meshes of those whose feet are meshes in DIR/meshes/), and DIR/zoo.yaml, a line per
robot: its file, legs, mass, leg length, layout, forward axis and feet. The same seed writes
the same files, byte for byte.

What varies, each drawn from the seed:
- 4, 6 or 8 legs; total mass 0.5 to 60 kg, log-uniform; the leg's length follows the mass
  (a robot's size grows as its mass to the third), times 0.7 to 1.4, so 0.05 to 0.6 m;
- the layout: legs hanging under the hips (hip about the forward axis, thigh and knee about
  the lateral one, as on most quadrupeds) or legs spread sideways (coxa about the vertical,
  femur and tibia about the horizontal across the leg, as on most hexapods), fanned or not;
- the body's long axis along x or along y;
- each joint's frame turned by a random rotation, its axis and its child link written in the
  turned frame (the same robot, differently written, as CAD exporters do);
- the zero posture: a thigh straight down or pointing forward, knee ranges that exclude the
  straight leg and bend forward or backward (front and hind may differ);
- the feet: a sphere on a massless, inertia-less cap on a fixed joint (half the robots), or no
  sphere, the shank's own collision (a pointed mesh in millimetres, or a cylinder) reaching
  past its end, as CAD exports have; an IMU link whose inertia is 1e-6 on every
  entry (products too), a camera whose inertia breaks the triangle inequality, a root link
  without an inertial, or a base whose own inertia is 1e-6 everywhere;
- the joints: a quarter of the robots with hanging legs have two a leg (no hip abduction),
  an eighth of all have continuous joints without limits;
- efforts from hobby servos to 80 N m (what the stance needs times 1.5 to 4, and sometimes an
  arbitrary 30 N m on a small robot), velocities from what a walk needs (sqrt(g / l) for a
  leg of length l) times 1.5 to 4, small damping and friction.

Links are rods and boxes of uniform density; nothing is copied from a published robot.
The trunk's centre of mass is its box's centre, unless `--com-offset SHARE` moves it (a probe
of how the derivation takes what batteries and heads do to real bodies, not yet the zoo the
tests hold: docs/notes/robot-zoo.md): up to SHARE of the trunk's length ahead or behind, 3/8
of that share of its width to a side, 15/4 of it of its height up or down, from a stream of
its own, so the robots are otherwise the same. `--joint-speeds LO,HI` draws the joints' speeds
from LO to HI times sqrt(g / l) instead of 1.5 to 4 (the same draw: the robots are otherwise
the same), a probe of slower servos.
"""
import argparse
import math
import random
from pathlib import Path

G = 9.80665


# ---- small rotation algebra (3x3 as tuples of rows) -------------------------------------

def matmul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def transpose(a):
    return tuple(tuple(a[j][i] for j in range(3)) for i in range(3))


def apply(a, v):
    return tuple(sum(a[i][k] * v[k] for k in range(3)) for i in range(3))


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return ((1, 0, 0), (0, c, -s), (0, s, c))


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return ((c, 0, s), (0, 1, 0), (-s, 0, c))


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return ((c, -s, 0), (s, c, 0), (0, 0, 1))


IDENTITY = ((1, 0, 0), (0, 1, 0), (0, 0, 1))


def rpy_of(r):
    """URDF's roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix."""
    pitch = math.asin(max(-1.0, min(1.0, -r[2][0])))
    if abs(math.cos(pitch)) > 1e-9:
        roll = math.atan2(r[2][1], r[2][2])
        yaw = math.atan2(r[1][0], r[0][0])
    else:  # gimbal lock: put it all in yaw
        roll = 0.0
        yaw = math.atan2(-r[0][1], r[1][1])
    return roll, pitch, yaw


def random_rotation(rng):
    """A uniformly random rotation (a random unit quaternion)."""
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    a, b = math.sqrt(1 - u1), math.sqrt(u1)
    w, x, y, z = (a * math.sin(2 * math.pi * u2), a * math.cos(2 * math.pi * u2),
                  b * math.sin(2 * math.pi * u3), b * math.cos(2 * math.pi * u3))
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
            (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
            (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)))


# ---- URDF text ---------------------------------------------------------------------------

def fmt(*values):
    return " ".join(f"{0.0 if abs(v) < 1e-15 else v:.12g}" for v in values)


def rod_moments(mass, length, radius):
    """A rod along its own x: moments about its centre."""
    return (mass * radius * radius / 2, mass * (3 * radius * radius + length * length) / 12,
            mass * (3 * radius * radius + length * length) / 12)


def box_moments(mass, x, y, z):
    return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12, mass * (x * x + y * y) / 12)


def inertial(mass, com, tensor):
    (ixx, ixy, ixz), (_, iyy, iyz), (_, _, izz) = tensor
    return (f'    <inertial>\n      <origin xyz="{fmt(*com)}"/>\n      <mass value="{fmt(mass)}"/>\n'
            f'      <inertia ixx="{fmt(ixx)}" ixy="{fmt(ixy)}" ixz="{fmt(ixz)}" iyy="{fmt(iyy)}" '
            f'iyz="{fmt(iyz)}" izz="{fmt(izz)}"/>\n    </inertial>\n')


def rod_tensor(mass, length, radius, direction):
    """The tensor of a rod along the unit `direction`, in the frame `direction` is given in."""
    frame = rod_frame(direction)  # columns: the rod's axes
    m = rod_moments(mass, length, radius)
    diag = ((m[0], 0, 0), (0, m[1], 0), (0, 0, m[2]))
    return matmul(matmul(frame, diag), transpose(frame))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def scaled(v, s):
    return tuple(c * s for c in v)


def sphere(radius, at):
    return (f'    <collision>\n      <origin xyz="{fmt(*at)}"/>\n'
            f'      <geometry><sphere radius="{fmt(radius)}"/></geometry>\n    </collision>\n')


def box_collision(size, at=(0, 0, 0), rotation=IDENTITY):
    return (f'    <collision>\n      <origin xyz="{fmt(*at)}" rpy="{fmt(*rpy_of(rotation))}"/>\n'
            f'      <geometry><box size="{fmt(*size)}"/></geometry>\n    </collision>\n')


def cylinder_collision(radius, length, at, rotation):
    return (f'    <collision>\n      <origin xyz="{fmt(*at)}" rpy="{fmt(*rpy_of(rotation))}"/>\n'
            f'      <geometry><cylinder radius="{fmt(radius)}" length="{fmt(length)}"/></geometry>\n'
            f'    </collision>\n')


def mesh_collision(filename, rotation, scale):
    return (f'    <collision>\n      <origin xyz="0 0 0" rpy="{fmt(*rpy_of(rotation))}"/>\n'
            f'      <geometry><mesh filename="{filename}" scale="{fmt(scale, scale, scale)}"/>'
            f'</geometry>\n    </collision>\n')


def stl_pointed_rod(length, half_width, tip):
    """An ASCII STL of a square rod along +x from 0 to `length`, `half_width` each side,
    closed at x = 0 and ending in a point at x = `tip` (a CAD tibia's pointed end)."""
    w = half_width
    near = [(0, -w, -w), (0, w, -w), (0, w, w), (0, -w, w)]
    far = [(length, y, z) for _, y, z in near]
    apex = (tip, 0, 0)
    triangles = [(near[0], near[2], near[1]), (near[0], near[3], near[2])]
    for k in range(4):
        a, b = k, (k + 1) % 4
        triangles += [(near[a], near[b], far[b]), (near[a], far[b], far[a]),
                      (far[a], far[b], apex)]
    lines = ["solid shank"]
    for tri in triangles:
        lines += ["  facet normal 0 0 0", "    outer loop"]
        lines += [f"      vertex {fmt(*v)}" for v in tri]
        lines += ["    endloop", "  endfacet"]
    return "\n".join(lines + ["endsolid shank"]) + "\n"


def cylinder_visual(radius, length, at, rotation):
    return (f'    <visual>\n      <origin xyz="{fmt(*at)}" rpy="{fmt(*rpy_of(rotation))}"/>\n'
            f'      <geometry><cylinder radius="{fmt(radius)}" length="{fmt(length)}"/></geometry>\n'
            f'    </visual>\n')


def link(name, body=""):
    return f'  <link name="{name}">\n{body}  </link>\n'


def joint(name, parent, child, xyz, rotation, kind="revolute", axis=(0, 0, 1), lower=None,
          upper=None, effort=0.0, velocity=0.0, damping=0.0, friction=0.0):
    text = (f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n'
            f'    <child link="{child}"/>\n'
            f'    <origin xyz="{fmt(*xyz)}" rpy="{fmt(*rpy_of(rotation))}"/>\n')
    if kind != "fixed":
        text += f'    <axis xyz="{fmt(*axis)}"/>\n'
        bounds = f' lower="{fmt(lower)}" upper="{fmt(upper)}"' if lower is not None else ""
        text += f'    <limit{bounds} effort="{fmt(effort)}" velocity="{fmt(velocity)}"/>\n'
        if damping or friction:
            text += f'    <dynamics damping="{fmt(damping)}" friction="{fmt(friction)}"/>\n'
    return text + "  </joint>\n"


# ---- one robot ---------------------------------------------------------------------------

class Writer:
    """Collects links and joints. Every moving joint's frame may be turned by a random
    rotation T: its origin's rotation becomes R T, its axis T^T a, and all its child link
    holds (inertial, collisions, visuals, child joints) is written turned by T^T."""

    def __init__(self, rng, turn_frames, name):
        self.rng = rng
        self.name = name
        self.turn_frames = turn_frames
        self.parts = []

    def turn(self):
        return random_rotation(self.rng) if self.turn_frames else IDENTITY


def make_robot(rng, index, seed, feet="drawn", com_offset=0.0, joint_speeds=(1.5, 4.0)):
    """The robot `index` of the zoo of `seed`, drawn from `rng`: its name, its URDF's text,
    its facts (zoo.yaml's line) and the files it refers to ({path beside the URDF: text}).
    Its feet are drawn from a stream of their own (so a robot is the same robot whatever its
    feet): a sphere on a fixed cap on half of them, else the shank's own mesh or cylinder
    collision; feet="spheres" gives every robot caps."""
    foot_kind = "cap" if feet == "spheres" else random.Random(f"zoo feet {seed} {index}").choice(
        ("cap", "cap", "mesh", "cylinder"))
    # The joints' kind, from a stream of its own too: a quarter of the robots with hanging legs
    # have no hip abduction (two joints a leg, thigh and knee in the leg's plane, as hobby
    # quadrupeds have), an eighth of all robots continuous joints without limits (as some
    # published files give every joint).
    joint_draw = random.Random(f"zoo joints {seed} {index}")
    two_joint_legs = joint_draw.random() < 0.25
    continuous = joint_draw.random() < 0.125
    # The trunk's centre of mass off its box's centre (com_offset > 0), from a stream of its
    # own: batteries, heads and arms put real bodies' centres of mass several per cent of their
    # length ahead of or behind the middle of the hips, less to a side, and above or below the
    # trunk's frame. Drawn as shares of the trunk's length, width and height.
    com_draw = random.Random(f"zoo com {seed} {index}")
    com_share = tuple(com_offset * scale * com_draw.uniform(-1, 1) for scale in (1, 3 / 8, 15 / 4))
    files = {}
    legs = rng.choice((4, 4, 4, 6, 6, 8))
    mass = math.exp(rng.uniform(math.log(0.5), math.log(60)))
    leg_length = 0.25 * (mass / 10) ** (1 / 3) * rng.uniform(0.7, 1.4)
    layout = "spread" if (legs > 4 and rng.random() < 0.75) or (legs == 4 and rng.random() < 0.25) \
        else "hanging"
    along_y = rng.random() < 0.3
    turn_frames = rng.random() < 0.5
    name = f"zoo_{seed}_{index}"
    writer = Writer(rng, turn_frames, name)
    parts = []
    two_joint_legs = two_joint_legs and layout == "hanging"
    facts = {"file": f"{name}.urdf", "legs": legs, "layout": layout,
             "forward": "+y" if along_y else "+x", "turned_frames": turn_frames,
             "feet": foot_kind, "leg_joints": 2 if two_joint_legs else 3,
             "limits": "none" if continuous else "ranged"}

    # Mass shares: legs carry a quarter to a half of the robot.
    leg_share = rng.uniform(0.25, 0.5)
    body_mass = mass * (1 - leg_share)
    leg_mass = mass * leg_share / legs
    thigh_len = leg_length * rng.uniform(0.4, 0.55)
    shank_len = leg_length - thigh_len
    hip_len = leg_length * rng.uniform(0.1, 0.3) if layout == "spread" else leg_length * rng.uniform(0.05, 0.2)
    per_side = legs // 2
    spacing = leg_length * rng.uniform(0.7, 1.3) if layout == "hanging" else leg_length * rng.uniform(0.45, 0.7)
    body_len = spacing * (per_side - 1) + leg_length * rng.uniform(0.3, 0.6)
    body_wid = leg_length * rng.uniform(0.35, 0.8)
    body_hgt = leg_length * rng.uniform(0.15, 0.3)
    radius = leg_length * rng.uniform(0.03, 0.06)
    foot_radius = leg_length * rng.uniform(0.05, 0.1)

    # The whole robot is built facing +x; along_y turns it a quarter about z.
    facing = rot_z(math.pi / 2) if along_y else IDENTITY
    # The stance holds the body: each leg carries its share of the weight (half the legs down)
    # at a lever of about half the leg (spread) or a third (hanging); the actuators hold 1.5 to 4 times that.
    need = mass * G / (legs / 2) * (0.5 if layout == "spread" else 0.3) * leg_length
    effort = need * rng.uniform(1.5, 4)
    if mass < 4 and rng.random() < 0.3:
        effort = max(effort, 30.0)  # an arbitrary datasheet figure, as real files have
    # The joints' speed from what a walk needs, as the effort is from what the stance needs: a
    # leg of length l swings in about its pendulum time sqrt(l / g), so its joints turn at
    # some sqrt(g / l) rad/s; the actuators reach `joint_speeds` times that, 1.5 to 4 unless
    # given (17-44 rad/s on legs of 0.08 m, 6-16 rad/s on 0.6 m). Hobby servos are slower (some
    # 6 rad/s on legs of 0.1 to 0.15 m: 0.6 to 0.8 times), a big robot's drives at 2 to 4 times
    # (7.5 rad/s on legs of 0.6 m, 21 rad/s on 0.4 m).
    velocity = math.sqrt(G / leg_length) * rng.uniform(*joint_speeds)
    damping = rng.choice((0.0, 0.0, 0.002, 0.01)) * effort
    friction = rng.choice((0.0, 0.0, 0.01)) * effort
    facts.update(mass=round(mass, 3), leg_length=round(leg_length, 3), effort=round(effort, 3))
    if com_offset > 0:
        facts["com_ahead"] = round(com_share[0], 3)

    # The root: a massless base_link fixed to the trunk, a trunk whose own inertia is 1e-6 on
    # every entry, or a plain trunk.
    root_kind = rng.choice(("massless_root", "sloppy_trunk", "plain"))
    body_tensor_local = box_moments(body_mass, body_len, body_wid, body_hgt)
    body_tensor = matmul(matmul(facing, ((body_tensor_local[0], 0, 0), (0, body_tensor_local[1], 0),
                                         (0, 0, body_tensor_local[2]))), transpose(facing))
    trunk_size = (body_len, body_wid, body_hgt)
    body_com = apply(facing, tuple(share * size for share, size in zip(com_share, trunk_size)))
    trunk_box = box_collision(trunk_size, rotation=facing)
    if root_kind == "sloppy_trunk":
        sloppy = ((1e-6, 1e-6, 1e-6), (1e-6, 1e-6, 1e-6), (1e-6, 1e-6, 1e-6))
        parts.append(link("trunk", inertial(body_mass * 0.9, body_com, sloppy) + trunk_box))
        # The rest of the body's mass, a battery box: the merged body is still a rigid body's.
        battery = box_moments(body_mass * 0.1, body_len * 0.5, body_wid * 0.5, body_hgt * 0.5)
        parts.append(link("battery", inertial(body_mass * 0.1, (0, 0, 0),
                                              ((battery[0], 0, 0), (0, battery[1], 0),
                                               (0, 0, battery[2])))))
        parts.append(joint("battery_fixed", "trunk", "battery", (0, 0, -body_hgt * 0.25), IDENTITY,
                           kind="fixed"))
        root = "trunk"
    elif root_kind == "massless_root":
        parts.append(link("base_link"))
        parts.append(link("trunk", inertial(body_mass, body_com, body_tensor) + trunk_box))
        parts.append(joint("base_fixed", "base_link", "trunk", (0, 0, 0), IDENTITY, kind="fixed"))
        root = "trunk"
    else:
        parts.append(link("trunk", inertial(body_mass, body_com, body_tensor) + trunk_box))
        root = "trunk"
    # Sensors: an IMU with a placeholder inertia, a camera a CAD exporter got wrong.
    parts.append(link("imu_link", inertial(0.01 * min(mass, 1), (0, 0, 0),
                                           ((1e-6, 1e-6, 1e-6), (1e-6, 1e-6, 1e-6),
                                            (1e-6, 1e-6, 1e-6)))))
    parts.append(joint("imu_fixed", root, "imu_link", (0, 0, body_hgt * 0.3), IDENTITY, kind="fixed"))
    if rng.random() < 0.6:
        cam_mass = 0.02 * min(mass, 2)
        parts.append(link("camera_link", inertial(cam_mass, (0.01, 0, 0),
                                                  ((3e-4 * cam_mass, 0, 0), (0, 5e-5 * cam_mass, 0),
                                                   (0, 0, 5e-5 * cam_mass)))))
        parts.append(joint("camera_fixed", root, "camera_link",
                           apply(facing, (body_len / 2, 0, 0)), facing, kind="fixed"))

    # Knee bend: backward (+1: the foot swings back as the knee bends) or forward, and the
    # hind legs of a hanging quadruped may bend the other way.
    knee_front = rng.choice((1, -1))
    knee_hind = knee_front if rng.random() < 0.6 else -knee_front
    thigh_zero = rng.choice(("down", "down", "forward"))
    facts["knees"] = "same" if knee_front == knee_hind else "opposite"
    mount_z = rng.uniform(-0.5, 0.3) * body_hgt

    for side_name, side in (("l", 1), ("r", -1)):
        for row in range(per_side):
            x = (per_side - 1) / 2 * spacing - row * spacing
            front = row < per_side / 2
            leg = f"{side_name}{row}"
            mount = (x, side * body_wid / 2, mount_z)
            if layout == "spread":
                fan = 0.0 if rng.random() < 0.5 or per_side == 1 else (
                    0.6 * (1 - 2 * row / (per_side - 1)))
                yaw = side * (math.pi / 2 - fan)
            else:
                yaw = 0.0
            mount_rot = matmul(facing, rot_z(yaw))
            knee_sign = knee_front if front else knee_hind
            add_leg(writer, parts, leg, root, apply(facing, mount), mount_rot, layout, side,
                    hip_len, thigh_len, shank_len, radius, foot_radius, leg_mass, effort,
                    velocity, damping, friction, knee_sign, thigh_zero, rng, foot_kind, files,
                    two_joint_legs, continuous)

    header = (f'<?xml version="1.0"?>\n<!-- {name}: {legs} legs, {mass:.3g} kg, legs '
              f'{leg_length:.3g} m, {layout}. Written by tools/make_zoo_robots.py. -->\n')
    return name, header + f'<robot name="{name}">\n' + "".join(parts) + "</robot>\n", facts, files


def add_leg(writer, parts, leg, root, mount, mount_rot, layout, side, hip_len, thigh_len,
            shank_len, radius, foot_radius, leg_mass, effort, velocity, damping, friction,
            knee_sign, thigh_zero, rng, feet="cap", files=None, two_joints=False,
            continuous=False):
    """One leg of three revolute joints and its foot (`two_joints`: the hip joint fixed, a
    bracket; `continuous`: continuous joints, no limits). Directions are first chosen in the
    leg's nominal frames (x along the leg for a spread leg; x forward, z up for a hanging
    one), then each joint's frame is turned (Writer.turn). The foot (`feet`): a sphere on a
    massless fixed end cap ("cap"), or no sphere at all, the shank's collision reaching
    foot_radius past its end: a pointed mesh in millimetres ("mesh", written into `files`)
    or a cylinder ("cylinder")."""
    masses = (leg_mass * 0.25, leg_mass * 0.45, leg_mass * 0.3)
    common = dict(effort=effort, velocity=velocity, damping=damping, friction=friction)
    if layout == "spread":
        # Coxa about z, then femur and tibia about the frame's y, each link along x. Positive
        # about -y lifts a link; the femur's zero is level, the tibia's zero straight out.
        hip_axis = (0, 0, 1)
        pitch_axis = (0, -1, 0)
        hip_dir = (1, 0, 0)
        thigh_dir = (1, 0, 0)
        shank_dir = (1, 0, 0)
        hip_range = (-0.8, 0.8)
        thigh_range = (-1.4, 1.5)
        # The tibia bends down only: its range excludes the straight leg.
        shank_range = (-2.6, -0.3)
    else:
        # Hanging: hip about x (abduction), thigh and knee about y; the side's hip link
        # reaches out sideways. Positive about y swings the foot back... (z down, x forward:
        # a turn about +y takes -z towards -x).
        hip_axis = (1, 0, 0)
        pitch_axis = (0, 1, 0)
        hip_dir = (0, side, 0)
        if thigh_zero == "down":
            thigh_dir = (0, 0, -1)
            thigh_range = (-1.5, 2.0) if knee_sign > 0 else (-2.0, 1.5)
        else:  # zero points forward: the thigh's range is shifted by a quarter turn
            thigh_dir = (1, 0, 0)
            thigh_range = (0.2, 3.5) if knee_sign > 0 else (-0.4, 2.9)
        shank_dir = (0, 0, -1) if thigh_zero == "down" else (1, 0, 0)
        hip_range = (-0.7, 0.7)
        # The knee bends one way only (knee_sign > 0: the foot swings forward of the knee,
        # i.e. the knee points back), its range excluding the straight leg.
        shank_range = (-2.7, -0.5) if knee_sign > 0 else (0.5, 2.7)
    lengths = (hip_len, thigh_len, shank_len)
    dirs = (hip_dir, thigh_dir, shank_dir)
    axes = (hip_axis, pitch_axis, pitch_axis)
    ranges = (hip_range, thigh_range, shank_range)
    names = ("hip", "thigh", "knee")

    parent = root
    parent_turn = IDENTITY  # the turn of the parent link's frame (its contents are in it)
    origin = mount
    origin_rot = mount_rot
    for i in range(3):
        t = writer.turn()
        child = f"{leg}_{names[i]}_link"
        # The joint frame's rotation in the parent link's (turned) frame.
        rot = matmul(transpose(parent_turn), matmul(origin_rot, t))
        pos = apply(transpose(parent_turn), origin)
        axis = apply(transpose(t), axes[i])
        d = apply(transpose(t), dirs[i])
        com = scaled(d, lengths[i] / 2)
        tensor = rod_tensor(masses[i], lengths[i], radius, d)
        body = inertial(masses[i], com, tensor)
        body += cylinder_visual(radius, lengths[i], com,
                                matmul(rod_frame(d), rot_y(math.pi / 2)))
        if i == 2 and feet == "mesh":
            mesh_file = f"meshes/{writer.name}_{leg}_shank.stl"
            files[mesh_file] = stl_pointed_rod(lengths[i] * 1000, radius * 1000,
                                               (lengths[i] + foot_radius) * 1000)
            body += mesh_collision(mesh_file, rod_frame(d), scale=0.001)
        elif i == 2 and feet == "cylinder":
            reach = lengths[i] + foot_radius
            body += cylinder_collision(radius, reach, scaled(d, reach / 2),
                                       matmul(rod_frame(d), rot_y(math.pi / 2)))
        parts.append(link(child, body))
        lo, hi = ranges[i]
        if i == 0 and two_joints:
            parts.append(joint(f"{leg}_{names[i]}_fixed", parent, child, pos, rot, kind="fixed"))
        elif continuous:
            parts.append(joint(f"{leg}_{names[i]}_joint", parent, child, pos, rot,
                               kind="continuous", axis=axis, **common))
        else:
            parts.append(joint(f"{leg}_{names[i]}_joint", parent, child, pos, rot, axis=axis,
                               lower=lo, upper=hi, **common))
        parent = child
        parent_turn = t
        origin = scaled(dirs[i], lengths[i])
        origin_rot = IDENTITY
    # The foot: a sphere on a fixed end cap without mass (no inertial, or zeros), as real
    # files have.
    cap = f"{leg}_foot"
    cap_inertial = "" if rng.random() < 0.5 else inertial(0.0, (0, 0, 0), ((0, 0, 0),) * 3)
    # (drawn whatever the feet, so that the rest of the robot's draws stay the same)
    if feet != "cap":
        return
    parts.append(link(cap, cap_inertial + sphere(foot_radius, (0, 0, 0))))
    parts.append(joint(f"{leg}_foot_fixed", parent, cap, apply(transpose(parent_turn), origin),
                       transpose(parent_turn), kind="fixed"))


def rod_frame(direction):
    """A rotation whose x is `direction`."""
    ex = direction
    helper = (0, 0, 1) if abs(ex[2]) < 0.9 else (1, 0, 0)
    ey = cross(helper, ex)
    n = math.sqrt(sum(c * c for c in ey))
    ey = tuple(c / n for c in ey)
    ez = cross(ex, ey)
    return transpose((ex, ey, ez))


def offset_share(text):
    """--com-offset's SHARE: a finite number, 0 or more."""
    try:
        share = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number")
    if not (math.isfinite(share) and share >= 0):
        raise argparse.ArgumentTypeError(f"'{text}': need a finite number, 0 or more")
    return share


def speed_range(text):
    """--joint-speeds' LO,HI: two finite numbers, 0 < LO <= HI."""
    try:
        lo, hi = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not LO,HI (two numbers, e.g. 0.5,4)")
    if not (0 < lo <= hi and math.isfinite(hi)):
        raise argparse.ArgumentTypeError(f"'{text}': need finite numbers, 0 < LO <= HI")
    return lo, hi


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--count", type=int, default=20)
    parser.add_argument("--com-offset", type=offset_share, default=0.0,
                        help="the trunk's centre of mass up to this share of its length off its "
                             "middle (default 0: at its middle)")
    parser.add_argument("--joint-speeds", default="1.5,4", type=speed_range,
                        help="LO,HI: the joints' speeds, in units of sqrt(g / l) (default 1.5,4)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rng = random.Random(args.seed)
    index_lines = []
    for k in range(args.count):
        name, text, facts, files = make_robot(rng, k, args.seed, com_offset=args.com_offset,
                                              joint_speeds=args.joint_speeds)
        (args.out / f"{name}.urdf").write_text(text)
        for path, content in files.items():
            (args.out / path).parent.mkdir(parents=True, exist_ok=True)
            (args.out / path).write_text(content)
        overlay = args.out / f"{name}.overlay.yaml"
        if facts["forward"] == "+y":
            overlay.write_text("# The robot walks along its own +y.\nforward: +y\n")
        elif overlay.exists():
            overlay.unlink()
        index_lines.append("- {" + ", ".join(f"{k}: {v}" for k, v in facts.items()) + "}")
    (args.out / "zoo.yaml").write_text(
        f"# tools/make_zoo_robots.py --seed {args.seed} --count {args.count}\n"
        + "\n".join(index_lines) + "\n")


if __name__ == "__main__":
    main()
