#!/usr/bin/env python3
"""Patch LSD-SLAM's dataset_slam (main_on_images.cpp) at image build time:

1. a `_trace:=FILE` parameter: after every frame, append
   `i tx ty tz qx qy qz qw` of SlamSystem::getCurrentPoseEstimate()
   (camera-to-world) with i the index of the file in the input list — the
   pose trace runners/lsd_slam turns into poses.txt. LSD-SLAM has no
   trajectory output of its own.
2. nothing else: the viewer is a separate node we never start; the depth-map
   window is turned off in settings.cpp by the Dockerfile.

Edits by exact anchors and fails loudly if the upstream file moved, rather
than producing an image that silently writes nothing.
"""

import sys

path = sys.argv[1]
src = open(path).read()

anchors = {
    '#include "opencv2/opencv.hpp"\n':
        '#include "opencv2/opencv.hpp"\n#include <iomanip>\n',
    '\tros::Rate r(hz);\n':
        '\tros::Rate r(hz);\n'
        '\tstd::string traceFile;\n'
        '\tstd::ofstream trace;\n'
        '\tif(ros::param::get("~trace", traceFile)) { trace.open(traceFile.c_str()); ros::param::del("~trace"); }\n',
    '\t\trunningIDX++;\n':
        '\t\trunningIDX++;\n'
        '\t\tif(trace.is_open())\n'
        '\t\t{\n'
        '\t\t\tSE3 camToWorld = system->getCurrentPoseEstimate();\n'
        '\t\t\tEigen::Quaterniond q = camToWorld.unit_quaternion();\n'
        '\t\t\tEigen::Vector3d t = camToWorld.translation();\n'
        '\t\t\ttrace << i << " " << std::setprecision(9) << t[0] << " " << t[1] << " " << t[2] << " "\n'
        '\t\t\t      << q.x() << " " << q.y() << " " << q.z() << " " << q.w() << std::endl;\n'
        '\t\t}\n',
}
for old, new in anchors.items():
    if src.count(old) != 1:
        sys.exit(f"patch_main.py: anchor {old!r} found {src.count(old)} times in {path}; upstream changed")
    src = src.replace(old, new)
open(path, "w").write(src)
print(f"patched {path}")
