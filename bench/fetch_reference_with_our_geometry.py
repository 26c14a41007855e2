#!/usr/bin/env python3
"""A copy of the reference assets whose Fetch has our URDF's collision geometry (issue 22, item 4).

Why FetchPush learns in fewer steps on the original model than on our scene is looked for by
changing the original model towards ours one way at a time (docs/results.md, "The original model
changed towards ours"). This one replaces every mesh geom of gymnasium-robotics/fetch/robot.xml by
the boxes and cylinders of the same link in assets/robots/fetch/fetch.urdf (the bodies' frames are
the links' frames: tests/robots/fetch_test.cpp); links that have none in the URDF (estop, laser)
lose their geom. Inertias stay the reference's (given explicitly there). The copy is not for the
repository: it holds the reference's files.

  /usr/bin/python3 bench/fetch_reference_with_our_geometry.py ../shared/reference-assets COPY
  GOALBENCH_REFERENCE_DIR=COPY goalbench sweep run configs/suite-backends.yaml \\
      --out results/fetchpush-variants/primitives --only task=FetchPush-v1,backend=reference,seed=1
"""
import math
import os
import re
import shutil
import sys
import xml.etree.ElementTree as ET

URDF = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets", "robots", "fetch", "fetch.urdf")


def quaternion_of_rpy(roll, pitch, yaw):
    """URDF's fixed-axis roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll), as MuJoCo's w x y z."""
    r, p, y = roll / 2, pitch / 2, yaw / 2
    return (math.cos(r) * math.cos(p) * math.cos(y) + math.sin(r) * math.sin(p) * math.sin(y),
            math.sin(r) * math.cos(p) * math.cos(y) - math.cos(r) * math.sin(p) * math.sin(y),
            math.cos(r) * math.sin(p) * math.cos(y) + math.sin(r) * math.cos(p) * math.sin(y),
            math.cos(r) * math.cos(p) * math.sin(y) - math.sin(r) * math.sin(p) * math.cos(y))


def urdf_primitives(path):
    """Per link, its collision shapes as MJCF geom attributes (type, size, pos, quat)."""
    links = {}
    for link in ET.parse(path).getroot().iter("link"):
        shapes = []
        for collision in link.findall("collision"):
            origin = collision.find("origin")
            xyz = (origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split()
            rpy = [float(v) for v in (origin.get("rpy", "0 0 0") if origin is not None else "0 0 0").split()]
            geometry = collision.find("geometry")[0]
            if geometry.tag == "box":
                kind, size = "box", " ".join(repr(float(v) / 2) for v in geometry.get("size").split())
            elif geometry.tag == "cylinder":
                kind, size = "cylinder", f"{geometry.get('radius')} {float(geometry.get('length')) / 2!r}"
            elif geometry.tag == "sphere":
                kind, size = "sphere", geometry.get("radius")
            else:
                raise SystemExit(f"{path}: link {link.get('name')}: no MJCF equivalent here for <{geometry.tag}>")
            quat = " ".join(f"{v:.12f}" for v in quaternion_of_rpy(*rpy))
            shapes.append(f'type="{kind}" size="{size}" pos="{" ".join(xyz)}" quat="{quat}"')
        links[link.get("name")] = shapes
    return links


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    source, copy = sys.argv[1], sys.argv[2]
    robot_xml = os.path.join(copy, "gymnasium-robotics", "fetch", "robot.xml")
    if not os.path.isfile(os.path.join(source, "gymnasium-robotics", "fetch", "robot.xml")):
        raise SystemExit(f"{source}: no gymnasium-robotics/fetch/robot.xml (the reference assets?)")
    if os.path.exists(copy):
        raise SystemExit(f"{copy}: exists already; give a new folder")
    shutil.copytree(source, copy)
    links = urdf_primitives(URDF)

    def swap(match):
        geom = match.group(0)
        link = re.search(r'mesh="robot0:([a-z_]+)"', geom).group(1)
        shapes = links.get(link, [])
        rest = re.sub(r'mesh="[^"]*"\s*', "", geom[len("<geom "):-len("></geom>")])
        print(f"{link}: {len(shapes)} shape(s) from the URDF" if shapes else f"{link}: none in the URDF, geom removed")
        # The first shape keeps the geom's name; all keep its material and class.
        return "".join(f"<geom {shape} {rest if k == 0 else re.sub(r'name=.[^ ]*. ?', '', rest)}></geom>"
                       for k, shape in enumerate(shapes))

    with open(robot_xml) as f:
        text = f.read()
    text, count = re.subn(r'<geom mesh="robot0:[a-z_]+"[^>]*></geom>', swap, text)
    if count == 0:
        raise SystemExit(f"{robot_xml}: no mesh geoms found (not the reference's robot.xml?)")
    with open(robot_xml, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
