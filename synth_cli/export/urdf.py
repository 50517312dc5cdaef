"""URDF of an optimized robot from its stored result.

Tree: `world` -> fixed joint `base_joint` (the base placement) -> `base_link` -> joints
`joint1..n` (revolute or prismatic about local z; origin = the constant part of the MDH
transform) -> links `link1..n` (inertial from delta) -> fixed joint `ee_joint` -> `ee`.
Each link (and `base_link`) carries the bodies on it (`bodies.robot_parts`, from
`synth_cli.bodies.design_bodies`): synth's checked capsules as a cylinder and two end spheres,
the drive housings as cylinders, each as a coloured `<visual>` and a `<collision>` element.
The motor rotor and gear-input inertia reflected to joint i (`design/rotor_inertia`) has no
URDF element; it is written as `<synth:armature value="..."/>` inside the joint (ignored by
URDF parsers; set Pinocchio's `model.armature` from it, see `read_armature`).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from ..chain import JointType
from ..results.record import StructureResult
from ..results.robot import joints_of, rpy
from ..symbolic.inertia import delta_to_barycentric
from .bodies import COLOURS, robot_parts

NS = "https://github.com/synth/urdf"


def _origin(parent: ET.Element, t: np.ndarray) -> None:
    ET.SubElement(parent, "origin", xyz=" ".join(f"{v:.17g}" for v in t[:3, 3]),
                  rpy=" ".join(f"{v:.17g}" for v in rpy(t[:3, :3])))


def _inertial(link: ET.Element, delta_i: np.ndarray) -> None:
    m, c, ic = delta_to_barycentric(delta_i)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=" ".join(f"{x:.17g}" for x in c), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=f"{m:.17g}")
    ET.SubElement(inertial, "inertia", ixx=f"{ic[0, 0]:.17g}", ixy=f"{ic[0, 1]:.17g}",
                  ixz=f"{ic[0, 2]:.17g}", iyy=f"{ic[1, 1]:.17g}", iyz=f"{ic[1, 2]:.17g}",
                  izz=f"{ic[2, 2]:.17g}")


def _bodies(link: ET.Element, parts) -> None:
    for p in parts:
        for tag in ("visual", "collision"):
            el = ET.SubElement(link, tag, name=p.name)
            _origin(el, p.pose)
            geometry = ET.SubElement(el, "geometry")
            if p.shape == "sphere":
                ET.SubElement(geometry, "sphere", radius=f"{p.radius_m:.17g}")
            else:
                ET.SubElement(geometry, "cylinder", radius=f"{p.radius_m:.17g}",
                              length=f"{p.length_m:.17g}")
            if tag == "visual":
                ET.SubElement(el, "material", name=f"synth_{p.kind}")


def to_urdf(result: StructureResult, joint_limits=None, stored=None) -> str:
    """URDF text. joint_limits: per joint (lower, upper, effort, velocity); generous defaults.
    stored: the results file's body settings (a `ResultsReader` or
    `synth_cli.bodies.StoredSettings`; see `design_bodies`)."""
    if result.delta is None or result.rho is None or result.base is None:
        raise ValueError(f"structure {result.name} has no final design to export")
    joints = joints_of(result)
    rho = dict(zip(result.rho_names, np.ravel(result.rho)))
    n = len(joints)
    ET.register_namespace("synth", NS)
    robot = ET.Element("robot", name=result.name)
    parts = robot_parts(result, stored)
    for kind, rgba in COLOURS.items():
        ET.SubElement(ET.SubElement(robot, "material", name=f"synth_{kind}"), "color",
                      rgba=" ".join(f"{v:g}" for v in rgba))
    ET.SubElement(robot, "link", name="world")
    _bodies(ET.SubElement(robot, "link", name="base_link"), [p for p in parts if p.link == 0])
    base = ET.SubElement(robot, "joint", name="base_joint", type="fixed")
    ET.SubElement(base, "parent", link="world")
    ET.SubElement(base, "child", link="base_link")
    _origin(base, np.asarray(result.base))
    parent = "base_link"
    armature = np.zeros(n) if result.rotor_inertia_kgm2 is None else result.rotor_inertia_kgm2
    for i, joint in enumerate(joints):
        link = ET.SubElement(robot, "link", name=f"link{i + 1}")
        _inertial(link, np.asarray(result.delta)[10 * i:10 * i + 10])
        _bodies(link, [p for p in parts if p.link == i + 1])
        kind = "revolute" if joint.type is JointType.R else "prismatic"
        el = ET.SubElement(robot, "joint", name=f"joint{i + 1}", type=kind)
        ET.SubElement(el, "parent", link=parent)
        ET.SubElement(el, "child", link=f"link{i + 1}")
        _origin(el, joint.constant_transform(rho))
        ET.SubElement(el, "axis", xyz="0 0 1")
        lo, hi, effort, vel = (joint_limits[i] if joint_limits is not None else
                               ((-math.pi, math.pi, 1e6, 1e3) if kind == "revolute"
                                else (-10.0, 10.0, 1e6, 1e3)))
        ET.SubElement(el, "limit", lower=f"{lo:.17g}", upper=f"{hi:.17g}",
                      effort=f"{effort:.17g}", velocity=f"{vel:.17g}")
        ET.SubElement(el, f"{{{NS}}}armature", value=f"{float(armature[i]):.17g}")
        parent = f"link{i + 1}"
    ee_link = ET.SubElement(robot, "link", name="ee")
    del ee_link
    ee = ET.SubElement(robot, "joint", name="ee_joint", type="fixed")
    ET.SubElement(ee, "parent", link=parent)
    ET.SubElement(ee, "child", link="ee")
    _origin(ee, np.eye(4) if result.ee is None else np.asarray(result.ee))
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def joint_limits_of(result: StructureResult, task: dict | None = None):
    """Per joint (lower, upper, effort, velocity) from a stored result: the task's joint ranges
    (the optimized chain's offsets put q inside them; widened to the stored q where needed)
    and the selected drives' joint-side peak torque and speed (generous defaults where
    nothing is known)."""
    if result.q is None:
        return None
    types = [j["type"] for j in (result.chain or result.structure)["joints"]]
    limits = (task or {}).get("joint_limits", {})
    out = []
    for i, kind in enumerate(types):
        lo, hi = limits.get("revolute_rad" if kind == "R" else "prismatic_m",
                            (-math.pi, math.pi) if kind == "R" else (-10.0, 10.0))
        lo, hi = min(lo, float(result.q[:, i].min())), max(hi, float(result.q[:, i].max()))
        effort = float(result.limits["peak_torque"][i]) if "peak_torque" in result.limits \
            else 1e6
        speed = float(result.limits["max_speed"][i]) if "max_speed" in result.limits else 1e3
        out.append((lo, hi, effort, speed))
    return out


def read_armature(urdf_text: str) -> dict[str, float]:
    """joint name -> armature (reflected rotor inertia) from a URDF written by `to_urdf`."""
    root = ET.fromstring(urdf_text)
    return {j.get("name"): float(a.get("value")) for j in root.iter("joint")
            for a in j.iter(f"{{{NS}}}armature")}
