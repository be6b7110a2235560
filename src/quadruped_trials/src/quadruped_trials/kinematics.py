"""Leg forward kinematics from the URDF with PyKDL (python3-pykdl).

Debian packages no Python URDF parser (urdf_parser_py is not in bookworm), so this reads the few URDF
elements a kinematic chain needs (joint type, parent, child, origin xyz/rpy, axis) with xml.etree and
builds the KDL chain the way kdl_parser does: each segment is the joint's origin frame followed by the joint
rotating about origin.M * axis.
"""
import xml.etree.ElementTree as ET

import numpy as np


def _floats(text, default):
    if text is None:
        return list(default)
    return [float(v) for v in text.split()]


class UrdfError(ValueError):
    pass


def leg_chain(urdf_xml, base, tip):
    """(PyKDL.Chain, [movable joint names in chain order]) from base link to tip link."""
    import PyKDL
    try:
        root = ET.fromstring(urdf_xml)
    except ET.ParseError as e:
        raise UrdfError("robot_description is not valid XML: %s" % e)
    by_child = {}
    for j in root.findall("joint"):
        child, parent = j.find("child"), j.find("parent")
        if child is None or parent is None:
            continue
        by_child[child.get("link")] = j
    joints = []
    link = tip
    while link != base:
        j = by_child.get(link)
        if j is None:
            raise UrdfError("no joint chain from %s to %s in the URDF" % (base, tip))
        joints.append(j)
        link = j.find("parent").get("link")
    joints.reverse()
    chain = PyKDL.Chain()
    names = []
    for j in joints:
        o = j.find("origin")
        xyz = _floats(o.get("xyz") if o is not None else None, (0, 0, 0))
        rpy = _floats(o.get("rpy") if o is not None else None, (0, 0, 0))
        frame = PyKDL.Frame(PyKDL.Rotation.RPY(*rpy), PyKDL.Vector(*xyz))
        jtype = j.get("type")
        if jtype in ("revolute", "continuous", "prismatic"):
            a = j.find("axis")
            axis = PyKDL.Vector(*_floats(a.get("xyz") if a is not None else None, (1, 0, 0)))
            kind = PyKDL.Joint.TransAxis if jtype == "prismatic" else PyKDL.Joint.RotAxis
            kj = PyKDL.Joint(j.get("name"), frame.p, frame.M * axis, kind)
            names.append(j.get("name"))
        else:
            kj = PyKDL.Joint(j.get("name"), PyKDL.Joint.Fixed)
        chain.addSegment(PyKDL.Segment(j.find("child").get("link"), kj, frame))
    return chain, names


def foot_positions(urdf_xml, leg, joint_names, joint_positions, base="base_link", foot_suffix="_foot"):
    """Measured foot of one leg in base_link for every /joint_states row: (N, 3) array (NaN where a joint is
    missing)."""
    import PyKDL
    chain, names = leg_chain(urdf_xml, base, leg + foot_suffix)
    idx = []
    for n in names:
        if n not in joint_names:
            raise UrdfError("joint %s of leg %s is not in /joint_states" % (n, leg))
        idx.append(joint_names.index(n))
    fk = PyKDL.ChainFkSolverPos_recursive(chain)
    q = PyKDL.JntArray(len(names))
    out = np.full((len(joint_positions), 3), np.nan)
    f = PyKDL.Frame()
    for i, row in enumerate(joint_positions):
        vals = row[idx]
        if not np.all(np.isfinite(vals)):
            continue
        for k, v in enumerate(vals):
            q[k] = float(v)
        if fk.JntToCart(q, f) >= 0:
            out[i] = (f.p.x(), f.p.y(), f.p.z())
    return out
