#!/usr/bin/python3
"""Writes urdf/hrp2_class.urdf, the HRP-2-class humanoid of this package.

Every number is in the tables below, with its source in urdf/README.md. Run it after changing
a number:  scripts/gen_urdf.py > urdf/hrp2_class.urdf
"""
import math

DEG = math.pi / 180.0

# --- dimensions [m] -------------------------------------------------------------------------
HIP_Y = 0.095          # waist centre to hip 0.06 + hip offset 0.035, lumped at the hip centre
THIGH = 0.30
SHANK = 0.30
ANKLE = 0.105          # ankle centre above the sole
SOLE = (0.217, 0.138)  # sole length, width; the ankle is above its centre
CHEST_Z = 0.11         # base_link to the chest yaw/pitch axes
NECK_Z = 0.48          # chest to the head yaw axis
HEAD_PITCH_Z = 0.06    # head yaw to head pitch axis
SHOULDER = (0.0, 0.21, 0.36)  # chest pitch frame to shoulder centre (left side)
UPPER_ARM = 0.25
FOREARM = 0.25
WRIST_TO_GRIPPER = 0.12

# --- joint limits: (lower, upper) [rad] for the RIGHT side; the left mirrors roll and yaw -------
LIMITS = {
    "hip_yaw": (-0.785, 0.524), "hip_roll": (-0.611, 0.349), "hip_pitch": (-2.182, 0.733),
    "knee": (-0.035, 2.618), "ankle_pitch": (-1.309, 0.733), "ankle_roll": (-0.349, 0.611),
    "chest_yaw": (-0.785, 0.785), "chest_pitch": (-0.087, 1.047),
    "head_yaw": (-0.785, 0.785), "head_pitch": (-0.524, 0.785),
    "shoulder_pitch": (-3.142, 1.047), "shoulder_roll": (-1.658, 0.175),
    "shoulder_yaw": (-1.606, 1.606), "elbow": (-2.391, 0.035), "wrist_yaw": (-1.606, 1.606),
    "wrist_pitch": (-1.606, 1.606), "gripper": (-1.0, 1.0),
}
MIRRORED = {"hip_yaw", "hip_roll", "ankle_roll", "shoulder_roll", "shoulder_yaw", "wrist_yaw"}
# (velocity [rad/s], effort [Nm]): plausible values for a 58 kg humanoid, not HRP-2 data.
ACTUATION = {
    "hip_yaw": (3.0, 120), "hip_roll": (3.0, 200), "hip_pitch": (4.0, 200), "knee": (6.0, 300),
    "ankle_pitch": (4.0, 200), "ankle_roll": (3.0, 150), "chest_yaw": (2.0, 100),
    "chest_pitch": (2.0, 150), "head_yaw": (3.0, 20), "head_pitch": (3.0, 20),
    "shoulder_pitch": (3.0, 80), "shoulder_roll": (3.0, 80), "shoulder_yaw": (3.0, 50),
    "elbow": (3.0, 50), "wrist_yaw": (3.0, 20), "wrist_pitch": (3.0, 20), "gripper": (2.0, 10),
}
AXES = {"yaw": "0 0 1", "roll": "1 0 0", "pitch": "0 1 0", "knee": "0 1 0", "elbow": "0 1 0",
        "gripper": "1 0 0"}


# Joints whose half-sitting value is the same on both sides (the facts give +10 deg for both
# grippers): the left one turns about the mirrored axis, so the same value gives the mirror
# image. With one axis for both, the two fingers tilted the same way and the left hand stood
# 4.6 cm further out than the right one.
MIRRORED_AXIS = {"gripper"}


def axis_of(joint, side=None):
    for key, axis in AXES.items():
        if joint.endswith(key):
            if side == "l" and key in MIRRORED_AXIS:
                return " ".join(f"{-float(v):g}" if float(v) else "0" for v in axis.split())
            return axis
    raise KeyError(joint)


# --- links: name -> (mass [kg], collision/visual shape or None) ------------------------------
# shape: ("box", (sx, sy, sz), (ox, oy, oz)) | ("cylinder", (r, length), origin) | ("sphere", r, origin)
def leg_links(s):
    return [
        (f"{s}_hip_yaw_link", 0.6, None),
        (f"{s}_hip_roll_link", 0.6, None),
        (f"{s}_thigh", 3.4, ("cylinder", (0.065, 0.26), (0, 0, -0.15))),
        (f"{s}_shank", 2.0, ("cylinder", (0.055, 0.26), (0, 0, -0.15))),
        (f"{s}_ankle_pitch_link", 0.3, None),
        (f"{s}_ankle", 1.0, ("box", (SOLE[0], SOLE[1], 0.10), (0, 0, -(ANKLE - 0.05)))),
    ]


def arm_links(s):
    return [
        (f"{s}_shoulder_pitch_link", 0.6, None),
        (f"{s}_shoulder_roll_link", 0.6, None),
        (f"{s}_upper_arm", 1.6, ("cylinder", (0.045, 0.22), (0, 0, -0.125))),
        (f"{s}_forearm", 1.0, ("cylinder", (0.04, 0.20), (0, 0, -0.125))),
        (f"{s}_wrist_yaw_link", 0.3, None),
        (f"{s}_wrist", 0.4, ("box", (0.08, 0.06, 0.08), (0, 0, -0.04))),
        (f"{s}_gripper_finger", 0.2, ("box", (0.02, 0.04, 0.06), (0.03, 0, -0.11))),
    ]


BODY_LINKS = [
    ("base_link", 8.0, ("box", (0.20, 0.26, 0.14), (0, 0, 0.02))),
    ("chest_yaw_link", 1.0, None),
    ("torso", 21.1, ("box", (0.24, 0.30, 0.42), (0, 0, 0.25))),
    ("head_yaw_link", 0.3, None),
    ("head", 2.4, ("box", (0.20, 0.17, 0.24), (0.01, 0, 0.12))),
]


def inertia(mass, shape):
    if shape is None:  # small motor housing: a 3 cm sphere
        i = 0.4 * mass * 0.03 ** 2
        return (i, i, i)
    kind, dims, _ = shape
    if kind == "box":
        x, y, z = dims
        return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12, mass * (x * x + y * y) / 12)
    if kind == "cylinder":
        r, h = dims
        i = mass * (3 * r * r + h * h) / 12
        return (i, i, mass * r * r / 2)
    r = dims
    i = 0.4 * mass * r * r
    return (i, i, i)


def geometry(shape):
    kind, dims, origin = shape
    xyz = " ".join(f"{v:g}" for v in origin)
    if kind == "box":
        g = f'<box size="{" ".join(f"{v:g}" for v in dims)}"/>'
    elif kind == "cylinder":
        g = f'<cylinder radius="{dims[0]:g}" length="{dims[1]:g}"/>'
    else:
        g = f'<sphere radius="{dims:g}"/>'
    return xyz, g


def inertial_xml(mass, shape):
    com = shape[2] if shape else (0, 0, 0)
    ixx, iyy, izz = inertia(mass, shape)
    return ['    <inertial>',
            f'      <origin xyz="{" ".join(f"{v:g}" for v in com)}" rpy="0 0 0"/>',
            f'      <mass value="{mass:g}"/>',
            f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>',
            '    </inertial>']


def link_xml(name, mass, shape, material="grey", with_inertial=True):
    out = [f'  <link name="{name}">'] + (inertial_xml(mass, shape) if with_inertial else [])
    if shape:
        xyz, g = geometry(shape)
        out += ['    <visual>', f'      <origin xyz="{xyz}" rpy="0 0 0"/>',
                f'      <geometry>{g}</geometry>', f'      <material name="{material}"/>',
                '    </visual>',
                '    <collision>', f'      <origin xyz="{xyz}" rpy="0 0 0"/>',
                f'      <geometry>{g}</geometry>', '    </collision>']
    out.append('  </link>')
    return "\n".join(out)


def frame_xml(name):
    return f'  <link name="{name}"/>'


def joint_xml(name, parent, child, xyz, kind="revolute", side=None):
    xyz_s = " ".join(f"{v:g}" for v in xyz)
    if kind == "fixed":
        return (f'  <joint name="{name}" type="fixed">\n    <parent link="{parent}"/>\n'
                f'    <child link="{child}"/>\n    <origin xyz="{xyz_s}" rpy="0 0 0"/>\n  </joint>')
    base = name[2:] if name[:2] in ("l_", "r_") else name
    base = base[: -len("_joint")]
    lo, hi = LIMITS[base]
    if side == "l" and base in MIRRORED:
        lo, hi = -hi, -lo
    vel, eff = ACTUATION[base]
    return (f'  <joint name="{name}" type="revolute">\n    <parent link="{parent}"/>\n'
            f'    <child link="{child}"/>\n    <origin xyz="{xyz_s}" rpy="0 0 0"/>\n'
            f'    <axis xyz="{axis_of(base, side)}"/>\n'
            f'    <limit lower="{lo:g}" upper="{hi:g}" velocity="{vel:g}" effort="{eff:g}"/>\n'
            '  </joint>')


def leg(s):
    sign = 1 if s == "l" else -1
    names = ["hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"]
    offsets = [(0, sign * HIP_Y, 0), (0, 0, 0), (0, 0, 0), (0, 0, -THIGH), (0, 0, -SHANK), (0, 0, 0)]
    links = leg_links(s)
    parent, out = "base_link", []
    for n, off, (lname, mass, shape) in zip(names, offsets, links):
        out.append(link_xml(lname, mass, shape, "dark"))
        out.append(joint_xml(f"{s}_{n}_joint", parent, lname, off, side=s))
        parent = lname
    out.append(frame_xml(f"{s}_sole"))
    out.append(joint_xml(f"{s}_sole_fixed", f"{s}_ankle", f"{s}_sole", (0, 0, -ANKLE), "fixed"))
    return out


def arm(s):
    sign = 1 if s == "l" else -1
    names = ["shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_yaw",
             "wrist_pitch", "gripper"]
    offsets = [(SHOULDER[0], sign * SHOULDER[1], SHOULDER[2]), (0, 0, 0), (0, 0, 0),
               (0, 0, -UPPER_ARM), (0, 0, -FOREARM), (0, 0, 0), (0, 0, -0.08)]
    links = arm_links(s)
    parent, out = "torso", []
    for n, off, (lname, mass, shape) in zip(names, offsets, links):
        out.append(link_xml(lname, mass, shape))
        out.append(joint_xml(f"{s}_{n}_joint", parent, lname, off, side=s))
        parent = lname
    out.append(frame_xml(f"{s}_gripper"))
    out.append(joint_xml(f"{s}_gripper_fixed", f"{s}_wrist", f"{s}_gripper",
                         (0, 0, -WRIST_TO_GRIPPER), "fixed"))
    return out


def main():
    base, chest_yaw, torso, head_yaw, head = BODY_LINKS
    parts = ['<?xml version="1.0"?>',
             '<!-- Generated by scripts/gen_urdf.py; numbers and sources: urdf/README.md -->',
             '<robot name="hrp2_class">',
             '  <material name="grey"><color rgba="0.75 0.75 0.78 1"/></material>',
             '  <material name="dark"><color rgba="0.35 0.38 0.45 1"/></material>',
             # KDL (robot_state_publisher) cannot hold an inertia on the root link: the pelvis
             # mass sits on base_inertia, fixed to base_link at its origin (same mass and CoM).
             link_xml(*base, with_inertial=False),
             f'  <link name="base_inertia">\n' + "\n".join(inertial_xml(base[1], base[2])) +
             '\n  </link>',
             joint_xml("base_inertia_fixed", "base_link", "base_inertia", (0, 0, 0), "fixed")]
    parts += leg("r") + leg("l")
    parts += [link_xml(*chest_yaw), joint_xml("chest_yaw_joint", "base_link", "chest_yaw_link",
                                              (0, 0, CHEST_Z)),
              link_xml(*torso), joint_xml("chest_pitch_joint", "chest_yaw_link", "torso", (0, 0, 0)),
              link_xml(*head_yaw), joint_xml("head_yaw_joint", "torso", "head_yaw_link",
                                             (0, 0, NECK_Z)),
              link_xml(*head), joint_xml("head_pitch_joint", "head_yaw_link", "head",
                                         (0, 0, HEAD_PITCH_Z)),
              frame_xml("gaze"), joint_xml("gaze_fixed", "head", "gaze", (0.09, 0, 0.12), "fixed")]
    parts += arm("r") + arm("l")
    parts.append("</robot>")
    print("\n".join(parts))


if __name__ == "__main__":
    main()
