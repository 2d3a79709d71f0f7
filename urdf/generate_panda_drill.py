#!/usr/bin/env python3
"""Writes urdf/panda_drill.urdf: the Franka Emika Panda arm with a cordless drill.

Run from the repository root:  python3 urdf/generate_panda_drill.py
The numbers below are transcribed from public sources (see the comments and
urdf/README.md); the bench's test `urdf_model_test` checks the written file
against an independent transcription of the same references.
"""
import math
from pathlib import Path

PI = math.pi

# Joint origins, axes and limits: franka_ros franka_description (commit
# c11f000c), identical to Franka's DH table (Craig). Limits: joint_limits.yaml
# = Franka docs "Limits for Panda".
JOINTS = [
    # name, xyz, rpy, lower, upper, velocity, effort
    ("panda_joint1", (0, 0, 0.333), (0, 0, 0), -2.8973, 2.8973, 2.175, 87.0),
    ("panda_joint2", (0, 0, 0), (-PI / 2, 0, 0), -1.7628, 1.7628, 2.175, 87.0),
    ("panda_joint3", (0, -0.316, 0), (PI / 2, 0, 0), -2.8973, 2.8973, 2.175, 87.0),
    ("panda_joint4", (0.0825, 0, 0), (PI / 2, 0, 0), -3.0718, -0.0698, 2.175, 87.0),
    ("panda_joint5", (-0.0825, 0.384, 0), (-PI / 2, 0, 0), -2.8973, 2.8973, 2.61, 12.0),
    ("panda_joint6", (0, 0, 0), (PI / 2, 0, 0), -0.0175, 3.7525, 2.61, 12.0),
    ("panda_joint7", (0.088, 0, 0), (PI / 2, 0, 0), -2.8973, 2.8973, 2.61, 12.0),
]

# Gaz et al. 2019 (RA-L), supplementary Tables VIII/IX, column p-hat; the same
# numbers as franka_ros inertial.yaml. COM in link frame, inertia about the
# COM with axes parallel to the link frame: ixx iyy izz ixy ixz iyz.
INERTIALS = {
    "panda_link1": (4.970684, (0.003875, 0.002081, -0.04762),
                    (0.70337, 0.70661, 0.009117, -0.000139, 0.006772, 0.019169)),
    "panda_link2": (0.646926, (-0.003141, -0.02872, 0.003495),
                    (0.007962, 0.02811, 0.025995, -0.003925, 0.010254, 0.000704)),
    "panda_link3": (3.228604, (0.027518, 0.039252, -0.066502),
                    (0.037242, 0.036155, 0.01083, -0.004761, -0.011396, -0.012805)),
    "panda_link4": (3.587895, (-0.05317, 0.104419, 0.027454),
                    (0.025853, 0.019552, 0.028323, 0.007796, -0.001332, 0.008641)),
    "panda_link5": (1.225946, (-0.011953, 0.041065, -0.038437),
                    (0.035549, 0.029474, 0.008627, -0.002117, -0.004037, 0.000229)),
    "panda_link6": (1.666555, (0.060149, -0.014117, -0.010517),
                    (0.001964, 0.004354, 0.005433, 0.000109, -0.001158, 0.000341)),
    "panda_link7": (0.735522, (0.010517, -0.004252, 0.061597),
                    (0.012516, 0.010027, 0.004815, -0.000428, -0.001196, -0.000741)),
}

# Collision capsules: Franka's self-collision model (franka_description
# '<link>_sc' links), radius_base without the 3 cm safety distance.
# (link, centre, axis, radius, length between sphere centres, frame yaw)
CAPSULES = [
    ("panda_link0", (-0.075, 0, 0.06), "x", 0.06, 0.03, 0.0),
    ("panda_link1", (0, 0, -0.1915), "z", 0.06, 0.283, 0.0),
    ("panda_link2", (0, 0, 0), "z", 0.06, 0.12, 0.0),
    ("panda_link3", (0, 0, -0.145), "z", 0.06, 0.15, 0.0),
    ("panda_link4", (0, 0, 0), "z", 0.06, 0.12, 0.0),
    ("panda_link5", (0, 0, -0.26), "z", 0.06, 0.1, 0.0),
    ("panda_link5", (0, 0.08, -0.13), "z", 0.025, 0.14, 0.0),
    ("panda_link6", (0, 0, -0.03), "z", 0.05, 0.08, 0.0),
    # link7 capsules are given in panda_link7_sc = link7 rotated by yaw +pi/4.
    ("panda_link7", (0, 0, 0.01), "z", 0.04, 0.14, PI / 4),
    ("panda_link7", (0.06, 0, 0.082), "x", 0.03, 0.01, PI / 4),
]

# The drill, in the flange frame (panda_link8; z along the bit). A generic
# 18 V cordless drill-driver of about 1.5 kg with its battery, on an adapter
# plate. Dimensions and masses are ours (documented in urdf/README.md).
# (name, shape, size, centre, mass): cylinder size = (radius, length along z);
# box size = (x, y, z) full lengths; capsule = cylinder part (radius, length).
DRILL_PARTS = [
    ("adapter_plate", "cylinder", (0.045, 0.015), (0, 0, 0.0075), 0.15),
    ("motor_housing", "cylinder", (0.03, 0.15), (0, 0, 0.09), 0.75),
    ("handle_battery", "box", (0.12, 0.05, 0.06), (0.09, 0, 0.07), 0.50),
    ("chuck", "cylinder", (0.02, 0.04), (0, 0, 0.185), 0.08),
    ("bit", "capsule", (0.0025, 0.045), (0, 0, 0.23), 0.01),
]
FLANGE_Z = 0.107        # link7 -> flange (link8), Franka DH
TCP_Z = 0.255           # flange -> bit tip (end of the bit capsule)


def part_inertia(shape, size, mass):
    """Inertia about the part's own COM (axes = flange axes)."""
    if shape in ("cylinder", "capsule"):
        r, h = size
        ixx = mass * (3 * r * r + h * h) / 12.0
        return (ixx, ixx, mass * r * r / 2.0)
    x, y, z = size
    return (mass * (y * y + z * z) / 12.0, mass * (x * x + z * z) / 12.0,
            mass * (x * x + y * y) / 12.0)


def drill_inertial():
    m = sum(p[4] for p in DRILL_PARTS)
    com = [sum(p[4] * p[3][i] for p in DRILL_PARTS) / m for i in range(3)]
    I = [[0.0] * 3 for _ in range(3)]
    for _, shape, size, c, mp in DRILL_PARTS:
        d = [c[i] - com[i] for i in range(3)]
        own = part_inertia(shape, size, mp)
        d2 = sum(x * x for x in d)
        for i in range(3):
            for j in range(3):
                I[i][j] += (own[i] if i == j else 0.0) + mp * ((d2 if i == j else 0.0) - d[i] * d[j])
    return m, com, I


def f(x):
    s = repr(float(x))
    return "0" if s in ("0.0", "-0.0") else s


def vec(v):
    return " ".join(f(x) for x in v)


def capsule_rpy(axis, yaw):
    # Rotate the cylinder's z axis onto the capsule axis, inside a frame yawed
    # by `yaw` about z. URDF rpy = fixed-axis XYZ.
    if axis == "z":
        return (0.0, 0.0, yaw)
    if axis == "x":
        return (0.0, PI / 2, yaw)
    return (-PI / 2, 0.0, yaw)


def rotz(p, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1], p[2])


def main():
    out = []
    w = out.append
    w('<?xml version="1.0"?>')
    w("<!-- GENERATED by urdf/generate_panda_drill.py; edit the script, not this file. -->")
    w('<robot name="panda_drill">')
    links = ["panda_link0"] + [f"panda_link{i}" for i in range(1, 8)]
    for link in links:
        w(f'  <link name="{link}">')
        if link in INERTIALS:
            m, com, (ixx, iyy, izz, ixy, ixz, iyz) = INERTIALS[link]
            w("    <inertial>")
            w(f'      <origin xyz="{vec(com)}" rpy="0 0 0"/>')
            w(f'      <mass value="{f(m)}"/>')
            w(f'      <inertia ixx="{f(ixx)}" ixy="{f(ixy)}" ixz="{f(ixz)}" '
              f'iyy="{f(iyy)}" iyz="{f(iyz)}" izz="{f(izz)}"/>')
            w("    </inertial>")
        for k, (cl, centre, axis, r, length, yaw) in enumerate(c for c in CAPSULES if c[0] == link):
            w(f'    <collision name="capsule_{link}_{k}">')
            w(f'      <origin xyz="{vec(rotz(centre, yaw))}" rpy="{vec(capsule_rpy(axis, yaw))}"/>')
            w(f'      <geometry><cylinder radius="{f(r)}" length="{f(length)}"/></geometry>')
            w("    </collision>")
        w("  </link>")
    for i, (name, xyz, rpy, lo, hi, vel, eff) in enumerate(JOINTS):
        w(f'  <joint name="{name}" type="revolute">')
        w(f'    <parent link="panda_link{i}"/>')
        w(f'    <child link="panda_link{i + 1}"/>')
        w(f'    <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>')
        w('    <axis xyz="0 0 1"/>')
        w(f'    <limit lower="{f(lo)}" upper="{f(hi)}" velocity="{f(vel)}" effort="{f(eff)}"/>')
        w("  </joint>")
    # Flange.
    w('  <link name="panda_link8"/>')
    w('  <joint name="panda_joint8" type="fixed">')
    w('    <parent link="panda_link7"/>')
    w('    <child link="panda_link8"/>')
    w(f'    <origin xyz="0 0 {f(FLANGE_Z)}" rpy="0 0 0"/>')
    w("  </joint>")
    # Drill as its own rigid body.
    m, com, I = drill_inertial()
    w('  <link name="drill">')
    w("    <inertial>")
    w(f'      <origin xyz="{vec(com)}" rpy="0 0 0"/>')
    w(f'      <mass value="{f(m)}"/>')
    w(f'      <inertia ixx="{f(I[0][0])}" ixy="{f(I[0][1])}" ixz="{f(I[0][2])}" '
      f'iyy="{f(I[1][1])}" iyz="{f(I[1][2])}" izz="{f(I[2][2])}"/>')
    w("    </inertial>")
    for name, shape, size, c, _ in DRILL_PARTS:
        tag = "capsule_" if shape == "capsule" else ""
        w(f'    <collision name="{tag}drill_{name}">')
        w(f'      <origin xyz="{vec(c)}" rpy="0 0 0"/>')
        if shape == "box":
            w(f'      <geometry><box size="{vec(size)}"/></geometry>')
        else:
            w(f'      <geometry><cylinder radius="{f(size[0])}" length="{f(size[1])}"/></geometry>')
        w("    </collision>")
    w("  </link>")
    w('  <joint name="drill_mount" type="fixed">')
    w('    <parent link="panda_link8"/>')
    w('    <child link="drill"/>')
    w('    <origin xyz="0 0 0" rpy="0 0 0"/>')
    w("  </joint>")
    w('  <link name="tcp"/>')
    w('  <joint name="drill_tcp" type="fixed">')
    w('    <parent link="drill"/>')
    w('    <child link="tcp"/>')
    w(f'    <origin xyz="0 0 {f(TCP_Z)}" rpy="0 0 0"/>')
    w("  </joint>")
    w("</robot>")
    path = Path(__file__).resolve().parent / "panda_drill.urdf"
    path.write_text("\n".join(out) + "\n")
    print(f"wrote {path}: drill mass {m:.4f} kg, COM {[round(x, 5) for x in com]}")


if __name__ == "__main__":
    main()
