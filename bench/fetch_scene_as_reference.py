#!/usr/bin/env python3
"""Our FetchPush scene as a model the reference backend runs (issue 22, item 4).

The reference backend runs the original Gymnasium-Robotics Fetch models with the Python env's logic
ported to C++ (bench/reference); our tasks run our scene with our task code. To tell which of the
two a difference in learning comes from, this puts our scene under the reference's logic: it takes
the MJCF our MuJoCo backend compiles (goalbench_scene_mjcf FetchPush-v1 ours.xml) and gives its
elements the names that logic looks up (robot0:* joints, the robot0:grip and object0 sites, the
robot0:mocap body, object0:joint), written as DIR/gymnasium-robotics/fetch/push.xml, a folder to
pass as GOALBENCH_REFERENCE_DIR. With --base-slides the base gets the reference's three slide joints
(damping 1e11) at the reference's base position; without, it stays fixed where our scene has it.

  build/bench/goalbench_scene_mjcf FetchPush-v1 /tmp/ours.xml
  /usr/bin/python3 bench/fetch_scene_as_reference.py /tmp/ours.xml DIR [--base-slides]
  GOALBENCH_REFERENCE_DIR=DIR goalbench sweep run configs/suite-backends.yaml --out OUT \\
      --only task=FetchPush-v1,backend=reference,seed=1
"""
import argparse
import pathlib
import re
import sys


def convert(xml, base_slides):
    xml = re.sub(r'<joint name="a0/([a-z_]+)_link" type="(hinge|slide)"',
                 lambda m: f'<joint name="robot0:{m.group(1)}_joint" type="{m.group(2)}"', xml)
    if base_slides:
        base = re.search(r'<body name="a0/base_link" pos="([^"]+)" quat="1 0 0 0">', xml)
        if not base:
            sys.exit("fetch_scene_as_reference: no a0/base_link body at the identity orientation in the input")
        x, y, z = (float(v) for v in base.group(1).split())
        # The reference's base body sits at (0.2869, 0.2641, 0) and its slides hold (0.405, 0.48, 0).
        slides = "".join(f'\n      <joint armature="0.0001" axis="{a}" damping="1e+11" name="robot0:slide{i}" pos="0 0 0" type="slide"/>'
                         for i, a in enumerate(("1 0 0", "0 1 0", "0 0 1")))
        xml = xml.replace(base.group(0), f'<body name="a0/base_link" pos="{x - 0.405:.4f} {y - 0.48:.4f} {z}" quat="1 0 0 0">{slides}', 1)
    xml = xml.replace('"a0/gripper_link"', '"robot0:gripper_link"')
    xml = xml.replace('<body name="a0/grip" pos="0.02 0 0" quat="1 0 0 0">',
                      '<body name="a0/grip" pos="0.02 0 0" quat="1 0 0 0">\n<site name="robot0:grip" pos="0 0 0"/>', 1)
    xml = xml.replace('"weld0/target"', '"robot0:mocap"')
    xml = xml.replace('<joint name="b2/object0" type="free" damping="0.01"/>',
                      '<joint name="object0:joint" type="free" damping="0.01"/>\n<site name="object0" pos="0 0 0"/>', 1)
    for needed in ('name="robot0:grip"', 'name="object0"', '"robot0:mocap"', "robot0:r_gripper_finger_joint",
                   "robot0:l_gripper_finger_joint", '"object0:joint"'):
        if needed not in xml:
            sys.exit(f"fetch_scene_as_reference: the input lacks what becomes {needed} (is it FetchPush-v1's MJCF?)")
    return xml


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mjcf", type=pathlib.Path, help="goalbench_scene_mjcf FetchPush-v1's output")
    parser.add_argument("out", type=pathlib.Path, help="the folder to write gymnasium-robotics/fetch/push.xml in")
    parser.add_argument("--base-slides", action="store_true", help="give the base the reference's slide joints")
    args = parser.parse_args()
    try:
        xml = args.mjcf.read_text()
    except OSError as e:
        sys.exit(f"fetch_scene_as_reference: cannot read {args.mjcf}: {e.strerror}")
    target = args.out / "gymnasium-robotics" / "fetch" / "push.xml"
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(convert(xml, args.base_slides))
    print(target)


if __name__ == "__main__":
    main()
