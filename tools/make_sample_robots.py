#!/usr/bin/env python3
"""Writes gaitlab's sample URDF robots and the URDF files of the import tests.

    tools/make_sample_robots.py [--check]

configs/robots/quadruped.urdf    a 12.6 kg quadruped: hips about x, thighs and knees about y,
                                 the thigh's range -0.5..4.2 rad (its mid-range is no stance)
configs/robots/hexapod_sideways.urdf
                                 a hexapod whose legs extend along +-y, femur and tibia
                                 turning about x (the PhantomX layout), no overlay
configs/robots/zoo_octopod.urdf  the robot zoo's fifth of seed 1 (tools/make_zoo_robots.py): 8
                                 spread legs, 22.8 kg, joint frames turned at random
tests/robots/*.urdf              small robots for the import tests: good ones and one per
                                 refusal of the importer
tests/robots/meshes/             the meshes tests/robots/biped_mesh.urdf,
                                 quadruped_visuals.urdf and biped_shank_feet.urdf name

Every number is chosen here (rods and boxes of uniform density); nothing is copied from a
published robot. The reference hexapod's URDF (configs/robots/hexapod.urdf) is not made here:
gaitlab exports it from configs/robots/hexapod.yaml (gaitlab robot export), and a test holds
the committed file to a fresh export.
"""
import math
import random
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import make_zoo_robots  # noqa: E402  (beside this file)


def rod_inertia(mass, length, radius, axis):
    """A solid rod's moments about its centre: (ixx, iyy, izz) for a rod along `axis`."""
    along = mass * radius * radius / 2
    across = mass * (3 * radius * radius + length * length) / 12
    return tuple(along if a == axis else across for a in "xyz")


def box_inertia(mass, x, y, z):
    return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12, mass * (x * x + y * y) / 12)


def fmt(*values):
    return " ".join(f"{v:.12g}" for v in values)


def inertial(mass, com, moments):
    ixx, iyy, izz = moments
    return (f'    <inertial>\n      <origin xyz="{fmt(*com)}"/>\n      <mass value="{fmt(mass)}"/>\n'
            f'      <inertia ixx="{fmt(ixx)}" ixy="0" ixz="0" iyy="{fmt(iyy)}" iyz="0" '
            f'izz="{fmt(izz)}"/>\n    </inertial>\n')


def link(name, body="", collision=""):
    return f'  <link name="{name}">\n{body}{collision}  </link>\n'


def sphere(radius, at=(0, 0, 0)):
    return (f'    <collision>\n      <origin xyz="{fmt(*at)}"/>\n'
            f'      <geometry><sphere radius="{fmt(radius)}"/></geometry>\n    </collision>\n')


def box(size, at=(0, 0, 0)):
    return (f'    <collision>\n      <origin xyz="{fmt(*at)}"/>\n'
            f'      <geometry><box size="{fmt(*size)}"/></geometry>\n    </collision>\n')


def mesh(uri, at=(0, 0, 0), rpy=(0, 0, 0), scale=None, visual=False):
    element = "visual" if visual else "collision"
    scaled = f' scale="{fmt(*scale)}"' if scale else ""
    return (f'    <{element}>\n      <origin xyz="{fmt(*at)}" rpy="{fmt(*rpy)}"/>\n'
            f'      <geometry><mesh filename="{uri}"{scaled}/></geometry>\n    </{element}>\n')


def stl_box(lo, hi):
    """An ASCII STL of the box from corner `lo` to corner `hi` (twelve triangles)."""
    corners = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    lines = ["solid box"]
    for a, b, c, d in faces:
        for tri in ((a, b, c), (a, c, d)):
            lines += ["  facet normal 0 0 0", "    outer loop"]
            lines += [f"      vertex {fmt(*corners[i])}" for i in tri]
            lines += ["    endloop", "  endfacet"]
    return "\n".join(lines + ["endsolid box"]) + "\n"


def joint(name, parent, child, xyz, axis, kind="revolute", lower=None, upper=None, effort=0,
          velocity=0, damping=0.0, rpy=(0, 0, 0), extra=""):
    limit = ""
    if kind in ("revolute", "continuous", "prismatic"):
        bounds = f' lower="{fmt(lower)}" upper="{fmt(upper)}"' if lower is not None else ""
        limit = f'    <limit{bounds} effort="{fmt(effort)}" velocity="{fmt(velocity)}"/>\n'
    dyn = f'    <dynamics damping="{fmt(damping)}"/>\n' if damping else ""
    ax = f'    <axis xyz="{fmt(*axis)}"/>\n' if kind != "fixed" else ""
    return (f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n'
            f'    <child link="{child}"/>\n    <origin xyz="{fmt(*xyz)}" rpy="{fmt(*rpy)}"/>\n'
            f'{ax}{limit}{dyn}{extra}  </joint>\n')


def robot(name, parts, comment):
    return (f'<?xml version="1.0"?>\n<!-- {comment} Written by tools/make_sample_robots.py. -->\n'
            f'<robot name="{name}">\n' + "".join(parts) + "</robot>\n")


def visual(geometry, at=(0, 0, 0), rpy=(0, 0, 0)):
    return (f'    <visual>\n      <origin xyz="{fmt(*at)}" rpy="{fmt(*rpy)}"/>\n'
            f'      <geometry>{geometry}</geometry>\n    </visual>\n')


def quadruped(visuals=False):
    """The sample quadruped; with `visuals`, <visual> elements for the replay page: the trunk as
    a mesh in millimetres (meshes/trunk_mm.stl beside the file), thighs as cylinders along x,
    calves as boxes."""
    body = (0.48, 0.26, 0.11)
    trunk_look = visual('<mesh filename="meshes/trunk_mm.stl" scale="0.001 0.001 0.001"/>',
                        at=tuple(-d / 2 for d in body)) if visuals else ""
    parts = [link("trunk", inertial(6.4, (0, 0, 0), box_inertia(6.4, *body)) + trunk_look,
                  box(body))]
    for leg, x, y in (("FL", 0.2, 1), ("FR", 0.2, -1), ("HL", -0.2, 1), ("HR", -0.2, -1)):
        # hip about x; its link reaches out sideways to the thigh joint
        parts.append(link(f"{leg}_hip", inertial(0.5, (0, 0.05 * y, 0),
                                                 rod_inertia(0.5, 0.1, 0.04, "y"))))
        parts.append(joint(f"{leg}_hip_joint", "trunk", f"{leg}_hip", (x, 0.1 * y, 0), (1, 0, 0),
                           lower=-0.7, upper=0.7, effort=25, velocity=12, damping=0.1))
        # thigh about y: zero points forward, pi/2 straight down
        thigh_look = visual('<cylinder radius="0.025" length="0.22"/>', at=(0.11, 0, 0),
                            rpy=(0, 1.5707963267948966, 0)) if visuals else ""
        parts.append(link(f"{leg}_thigh", inertial(0.8, (0.11, 0, 0),
                                                   rod_inertia(0.8, 0.22, 0.025, "x"))
                          + thigh_look))
        parts.append(joint(f"{leg}_thigh_joint", f"{leg}_hip", f"{leg}_thigh", (0, 0.1 * y, 0),
                           (0, 1, 0), lower=-0.5, upper=4.2, effort=25, velocity=12, damping=0.1))
        # knee about y: bends one way only
        calf_look = visual('<box size="0.22 0.03 0.03"/>', at=(0.11, 0, 0)) if visuals else ""
        parts.append(link(f"{leg}_calf", inertial(0.2, (0.1, 0, 0),
                                                  rod_inertia(0.2, 0.22, 0.015, "x"))
                          + calf_look))
        parts.append(joint(f"{leg}_knee_joint", f"{leg}_thigh", f"{leg}_calf", (0.22, 0, 0),
                           (0, 1, 0), lower=0.4, upper=2.7, effort=35, velocity=12, damping=0.1))
        # the foot: a fixed leaf link with the contact sphere
        parts.append(link(f"{leg}_foot", inertial(0.05, (0, 0, 0), (2e-5, 2e-5, 2e-5)),
                          sphere(0.025)))
        parts.append(joint(f"{leg}_foot_fixed", f"{leg}_calf", f"{leg}_foot", (0.22, 0, 0), (0, 0, 1),
                           kind="fixed"))
    return robot("sample_quadruped", parts,
                 "A 12.6 kg quadruped: hips about x, thighs and knees about y.")


def hexapod_sideways():
    body = (0.30, 0.14, 0.05)
    parts = [link("base", inertial(1.6, (0, 0, 0), box_inertia(1.6, *body)), box(body))]
    for side, y in (("l", 1), ("r", -1)):
        for row, x in (("front", 0.11), ("middle", 0.0), ("rear", -0.11)):
            leg = f"{side}_{row}"
            # Along -y a positive turn about +x lowers the link; along +y it lifts it. The
            # knee bends downward on both sides, so the limits mirror.
            knee = (-2.8, 0.0) if y > 0 else (0.0, 2.8)
            parts.append(link(f"{leg}_coxa", inertial(0.05, (0, 0.0225 * y, 0),
                                                      rod_inertia(0.05, 0.045, 0.01, "y"))))
            parts.append(joint(f"{leg}_coxa_joint", "base", f"{leg}_coxa", (x, 0.07 * y, 0),
                               (0, 0, 1), lower=-0.9, upper=0.9, effort=4, velocity=6,
                               damping=0.01))
            parts.append(link(f"{leg}_femur", inertial(0.08, (0, 0.045 * y, 0),
                                                       rod_inertia(0.08, 0.09, 0.01, "y"))))
            parts.append(joint(f"{leg}_femur_joint", f"{leg}_coxa", f"{leg}_femur",
                               (0, 0.045 * y, 0), (1, 0, 0), lower=-1.6, upper=1.6, effort=4,
                               velocity=6, damping=0.01))
            parts.append(link(f"{leg}_tibia", inertial(0.06, (0, 0.065 * y, 0),
                                                       rod_inertia(0.06, 0.13, 0.008, "y")),
                              sphere(0.012, (0, 0.13 * y, 0))))
            parts.append(joint(f"{leg}_tibia_joint", f"{leg}_femur", f"{leg}_tibia",
                               (0, 0.09 * y, 0), (1, 0, 0), lower=knee[0], upper=knee[1],
                               effort=4, velocity=6, damping=0.01))
    return robot("sample_hexapod_sideways", parts,
                 "A 2.74 kg hexapod whose legs extend along +-y, femur and tibia about x.")


def biped_base(extra_leg_joint=None, leg_parts=None, root_inertia=None, mimic=False,
               prismatic=False, one_joint=False, no_legs=False, nan=False, sphere_feet=True,
               body_collision=None, shank_collision=None):
    """A small two-legged robot for the import tests, with one thing changed per case."""
    inertia = root_inertia or box_inertia(1.0, 0.2, 0.1, 0.05)
    parts = [link("body", inertial(1.0, (0, 0, 0), inertia),
                  body_collision or box((0.2, 0.1, 0.05)))]
    if no_legs:
        parts.append(link("mast", inertial(0.1, (0, 0, 0.05), (1e-4, 1e-4, 1e-5))))
        parts.append(joint("mast_fixed", "body", "mast", (0, 0, 0.03), (0, 0, 1), kind="fixed"))
        return parts
    for leg, y in (("left", 1), ("right", -1)):
        parts.append(link(f"{leg}_thigh", inertial(0.1, (0, 0, -0.05),
                                                   rod_inertia(0.1, 0.1, 0.01, "z"))))
        hip_kind = "prismatic" if prismatic and leg == "left" else "revolute"
        parts.append(joint(f"{leg}_hip", "body", f"{leg}_thigh", (0, 0.06 * y, -0.02), (0, 1, 0),
                           kind=hip_kind, lower=-1, upper=1, effort=5, velocity=5,
                           extra=("    <mimic joint=\"right_hip\"/>\n"
                                  if mimic and leg == "left" else "")))
        if one_joint and leg == "left":
            parts.append(link(f"{leg}_foot", sphere(0.02)))
            parts.append(joint(f"{leg}_foot_fixed", f"{leg}_thigh", f"{leg}_foot", (0, 0, -0.1),
                               (0, 0, 1), kind="fixed"))
            continue
        parts.append(link(f"{leg}_shank", inertial(0.08, (0, 0, -0.05),
                                                   rod_inertia(0.08, 0.1, 0.008, "z")),
                          (shank_collision or {}).get(leg, sphere(0.02, (0, 0, -0.1))
                                                        if sphere_feet else "")))
        knee_xyz = ("nan", 0, -0.1) if nan and leg == "left" else (0, 0, -0.1)
        parts.append(joint(f"{leg}_knee", f"{leg}_thigh", f"{leg}_shank", (0, 0, -0.1), (0, 1, 0),
                           lower=0, upper=2, effort=5, velocity=5).replace(
                               f'xyz="{fmt(0, 0, -0.1)}"',
                               f'xyz="{" ".join(str(v) for v in knee_xyz)}"', 1))
    return parts


def test_robots():
    out = {}
    out["biped.urdf"] = robot("biped", biped_base(), "Two legs of two joints, sphere feet.")
    out["biped_no_spheres.urdf"] = robot("biped_no_spheres", biped_base(sphere_feet=False),
                                         "Two legs whose feet have no sphere collision.")
    out["bad_inertia.urdf"] = robot("bad_inertia", biped_base(root_inertia=(0.001, 0.001, 0.01)),
                                    "The body's moments break the triangle inequality.")
    # What real files are full of, on fixed joints only: a massless end cap on each shank, an
    # IMU whose inertia is 1e-6 on every entry (not positive definite), a camera whose moments
    # break the triangle inequality. Merged into their parents, nothing is wrong.
    sloppy = biped_base()
    sloppy.append(link("imu_link", '    <inertial>\n      <mass value="0.01"/>\n'
                       '      <inertia ixx="1e-6" ixy="1e-6" ixz="1e-6" iyy="1e-6" iyz="1e-6" '
                       'izz="1e-6"/>\n    </inertial>\n'))
    sloppy.append(joint("imu_fixed", "body", "imu_link", (0, 0, 0.02), (0, 0, 1), kind="fixed"))
    sloppy.append(link("camera_link", inertial(0.02, (0, 0, 0), (1e-4, 1e-5, 1e-5))))
    sloppy.append(joint("camera_fixed", "body", "camera_link", (0.1, 0, 0), (0, 0, 1),
                        kind="fixed"))
    for leg in ("left", "right"):
        sloppy.append(link(f"{leg}_cap", '    <inertial>\n      <mass value="0"/>\n'
                           '      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>\n'
                           '    </inertial>\n'))
        sloppy.append(joint(f"{leg}_cap_fixed", f"{leg}_shank", f"{leg}_cap", (0, 0, -0.1),
                            (0, 0, 1), kind="fixed"))
    out["sloppy_fixed_links.urdf"] = robot("sloppy_fixed_links", sloppy,
                                           "Massless caps and sensors with placeholder inertias "
                                           "on fixed joints.")
    out["placeholder_body_inertia.urdf"] = robot(
        "placeholder_body_inertia", biped_base(root_inertia=(1e-6, 1e-6, 1e-6)),
        "The body's own inertia a placeholder, far too small for a 0.2 m, 1 kg body.")
    out["floating_root.urdf"] = robot(
        "floating_root", [link("world"), joint("world_to_body", "world", "body", (0, 0, 0),
                                              (0, 0, 1), kind="floating")] + biped_base(),
        "The biped under a massless `world` root, joined to it by a floating joint.")
    out["mimic.urdf"] = robot("mimic", biped_base(mimic=True), "A mimic joint.")
    out["prismatic.urdf"] = robot("prismatic", biped_base(prismatic=True),
                                  "A prismatic joint inside a leg.")
    out["one_joint_leg.urdf"] = robot("one_joint_leg", biped_base(one_joint=True),
                                      "A leg of one joint.")
    out["no_legs.urdf"] = robot("no_legs", biped_base(no_legs=True), "No legs at all.")
    out["nan.urdf"] = robot("nan", biped_base(nan=True), "A NaN in a joint's origin.")
    # The body's box as a mesh in millimetres, corner at the origin, turned a quarter about z
    # and shifted by the collision's origin so that its centre is the body's origin. Beside it
    # an unreadable mesh, and a visual mesh that is not there.
    out["biped_mesh.urdf"] = robot("biped_mesh", biped_base(body_collision=(
        mesh("package://gaitlab_test_meshes/body_mm.stl", at=(0.05, -0.1, -0.025),
             rpy=(0, 0, 1.5707963267948966), scale=(0.001, 0.001, 0.001))
        + mesh("package://gaitlab_test_meshes/not_a_mesh.stl")
        + mesh("package://gaitlab_test_meshes/missing.dae", visual=True))),
        "The body's collision as a mesh (in mm), an unreadable mesh and a missing visual.")
    out["meshes/body_mm.stl"] = stl_box((0, 0, 0), (200, 100, 50))
    # Shanks whose collision reaches 2 cm past the knee-to-ankle 0.1 m, and no sphere: the
    # left a mesh in millimetres along x, 8 mm each side, pointed at 120 mm, turned to hang
    # down (a quarter about y); the right a cylinder of radius 1 cm down to -0.12 m.
    out["biped_shank_feet.urdf"] = robot("biped_shank_feet", biped_base(shank_collision={
        "left": mesh("meshes/shank_mm.stl", rpy=(0, math.pi / 2, 0), scale=(0.001,) * 3),
        "right": ('    <collision>\n      <origin xyz="0 0 -0.06"/>\n'
                  '      <geometry><cylinder radius="0.01" length="0.12"/></geometry>\n'
                  '    </collision>\n')}),
        "Feet without spheres: the shanks' mesh and cylinder collisions reach past them.")
    out["meshes/shank_mm.stl"] = make_zoo_robots.stl_pointed_rod(100, 8, 120)
    # Spheres that are not feet and are: the left shank's only sphere is a bumper at the knee
    # (radius 1.5 cm), its cylinder going on to -0.12 m; the right's sphere foot at -0.1 m
    # beside a cylinder that ends where the sphere's centre is.
    shank = ('    <collision>\n      <origin xyz="0 0 {z}"/>\n'
             '      <geometry><cylinder radius="0.01" length="{l}"/></geometry>\n'
             '    </collision>\n')
    out["knee_bumper.urdf"] = robot("knee_bumper", biped_base(shank_collision={
        "left": sphere(0.015) + shank.format(z=-0.06, l=0.12),
        "right": sphere(0.02, (0, 0, -0.1)) + shank.format(z=-0.05, l=0.1)}),
        "A sphere at the knee is not a foot; a sphere at the shank's end is.")
    # The same with the left shank's <inertial> left out: its mass is water filling its mesh.
    feet = out["biped_shank_feet.urdf"]
    start = feet.index("<inertial>", feet.index('<link name="left_shank">'))
    end = feet.index("</inertial>", start) + len("</inertial>\n    ")
    out["massless_shank.urdf"] = (feet[:start] + feet[end:]).replace(
        "Feet without spheres: the shanks' mesh and cylinder collisions reach past them.",
        "The left shank without an <inertial>; feet without spheres.").replace(
        'name="biped_shank_feet"', 'name="massless_shank"')
    out["quadruped_visuals.urdf"] = quadruped(visuals=True).replace(
        "A 12.6 kg quadruped", "The sample quadruped with visuals (a mesh trunk, cylinder "
        "thighs, box calves) for the replay page; a 12.6 kg quadruped")
    out["meshes/trunk_mm.stl"] = stl_box((0, 0, 0), (480, 260, 110))
    out["meshes/not_a_mesh.stl"] = "this is not a mesh\n"
    whole = out["biped.urdf"]
    out["truncated.urdf"] = whole[: len(whole) // 2]
    out["not_xml.urdf"] = "this is not XML: a robot file went wrong\n"
    out["too_deep.urdf"] = '<robot name="deep">' + "<a>" * 200 + "</a>" * 200 + "</robot>\n"
    out["xacro.urdf"] = whole.replace(
        '<robot name="biped">',
        '<robot name="biped" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '  <xacro:property name="len" value="0.1"/>')
    out["xacro_namespace_only.urdf"] = whole.replace(
        '<robot name="biped">', '<robot name="biped" xmlns:xacro="http://www.ros.org/wiki/xacro">')
    # A revolute knee whose <limit> gives no range (liburdfdom reads lower = upper = 0).
    out["no_range.urdf"] = whole.replace(
        '<limit lower="0" upper="2" effort="5" velocity="5"/>', '<limit effort="5" velocity="5"/>',
        1)
    out["self_joint.urdf"] = whole.replace(
        '<parent link="left_thigh"/>\n    <child link="left_shank"/>',
        '<parent link="left_shank"/>\n    <child link="left_shank"/>')
    out["loop.urdf"] = whole.replace(
        "</robot>",
        joint("loop_closure", "right_shank", "body", (0, 0.06, 0.1), (0, 1, 0), lower=-1,
              upper=1, effort=5, velocity=5) + "</robot>")
    return out


def zoo_octopod():
    """A robot of the zoo (tools/make_zoo_robots.py, seed 1, its fifth): eight spread legs,
    joint frames turned at random, massless foot caps, sensors with placeholder inertias.
    The plugin test kit offers it, so a plugin meets a robot unlike the samples."""
    rng = random.Random(1)
    for index in range(5):
        name, text, _, _ = make_zoo_robots.make_robot(rng, index, 1, feet="spheres")
    return text


def files():
    """Every file this script writes, {path under the repository: text}."""
    out = {"configs/robots/quadruped.urdf": quadruped(),
           "configs/robots/hexapod_sideways.urdf": hexapod_sideways(),
           "configs/robots/zoo_octopod.urdf": zoo_octopod()}
    for name, text in test_robots().items():
        out[f"tests/robots/{name}"] = text
    return out


def main():
    import argparse
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 naming every committed file that differs "
                             "from what the script writes (a test runs it so)")
    args = parser.parse_args()
    wanted = files()
    if args.check:
        stale = [path for path, text in wanted.items()
                 if not (ROOT / path).exists() or (ROOT / path).read_text() != text]
        for path in stale:
            print(f"{path}: differs from what tools/make_sample_robots.py writes; run it")
        sys.exit(1 if stale else 0)
    for path, text in wanted.items():
        (ROOT / path).parent.mkdir(parents=True, exist_ok=True)
        (ROOT / path).write_text(text)
    print(f"wrote {len(wanted)} files: configs/robots/{{quadruped,hexapod_sideways,zoo_octopod}}"
          f".urdf and tests/robots/")


if __name__ == "__main__":
    main()
