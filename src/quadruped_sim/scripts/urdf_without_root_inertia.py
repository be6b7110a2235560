#!/usr/bin/env python3
"""Print the URDF given as argument with the root link's <inertial> removed.

KDL (kdl_parser) has no place for the root link's inertia and warns at every load; robot_state_publisher
only needs the kinematics. The simulator and IK keep reading the original robot_description.
"""
import sys
import xml.etree.ElementTree as ET


def main():
    tree = ET.parse(sys.argv[1])
    robot = tree.getroot()
    children = {j.find("child").get("link") for j in robot.findall("joint")}
    roots = [link for link in robot.findall("link") if link.get("name") not in children]
    if len(roots) != 1:
        sys.exit("urdf_without_root_inertia: %d root links in %s" % (len(roots), sys.argv[1]))
    for inertial in roots[0].findall("inertial"):
        roots[0].remove(inertial)
    sys.stdout.write(ET.tostring(robot, encoding="unicode"))


if __name__ == "__main__":
    main()
