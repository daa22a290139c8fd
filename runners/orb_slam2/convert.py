"""ORB-SLAM2 (and ORB-SLAM3 v1.0, variant `orb_slam3`) runner logic: canonical
sequence → settings file, work folder and command line; native trajectory →
poses.txt. Kept apart from `run` so tests exercise it without the algorithm.

Settings: the OpenCV FileStorage YAML the TUM examples of ORB-SLAM2 read
(`Examples/Monocular/TUM1.yaml` keys), filled from calibration.yaml. ORB-SLAM3
reads the same "old" format when `Camera.type: "PinHole"` and the image size
are given. Extractor defaults are those of ORB-SLAM2's own settings: 1000
features below 1000 px width (TUM), 2000 above (KITTI); scale 1.2, 8 levels,
FAST 20/7.

Input quirk: `mono_tum`'s LoadImages skips the first three lines of rgb.txt
(TUM's comment header), and the canonical rgb.txt has none — so the runner
writes its own rgb.txt with a three-line header in a work folder whose `rgb`
(and `depth`) entries link to the read-only sequence. RGB-D takes an
association file "t_rgb rgb/… t_depth depth/…" (TUM associate.py, 20 ms).

Output: both examples save `CameraTrajectory.txt` (every tracked frame) and
`KeyFrameTrajectory.txt` in the working directory (upstream's mono_tum saves
only the keyframes and SaveTrajectoryTUM refuses monocular: the image's patches
dockerfiles/orb_slam2/patches/ORB_SLAM2/0002, 0003 change both); TUM,
camera-to-world, timestamps printed with 6 decimals. poses.txt =
CameraTrajectory when present, else the keyframes (an ORB-SLAM3 v1.0 build, or
a run stopped before the all-frame file was written); keyframes.txt =
KeyFrameTrajectory.

Frame times: both examples time each TrackMonocular / TrackRGBD call (their vTimesTrack) and, with
the image's example patch (dockerfiles/orb_slam2/example-patches), write it per frame to
`FrameTimes.txt` ("timestamp seconds", 6-decimal stamps, flushed per line) → extra/frame_times.txt.
They pace the frames at the sequence's rate (usleep to the next frame's timestamp): `# paced: yes`.

Vocabulary: $ORB_SLAM_VOCABULARY, which the image sets to the ORB vocabulary
evalctl caches on the host (the official ORBvoc.txt, else a trained one). Timestamps are snapped back to the frame
stamps of rgb.txt (docs/runner-api.md: poses carry the frame's timestamp); malformed
lines are skipped and counted.
"""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from evalctl_runner import (  # noqa: E402
    RunnerError, associate, format_tum, parse_frame_times, parse_tum_trajectory, read_frame_list,
    tracking_report,
)

INSTALL = os.environ.get("ORB_SLAM_ROOT", "/opt/orb_slam")
VOCABULARY = os.environ.get("ORB_SLAM_VOCABULARY", os.path.join(INSTALL, "Vocabulary", "ORBvoc.txt"))
# The examples sleep until the next frame's timestamp (mono_tum.cc, rgbd_tum.cc).
PACED = True


def settings_yaml(cal: dict, params: dict, sensor: str, variant: str = "orb_slam2") -> str:
    nf = params.get("n_features", "auto")
    if nf in (None, "auto"):
        nf = 2000 if cal["width"] >= 1000 else 1000
    rgb_order = 1 if cal.get("color", "rgb") == "rgb" else 0
    lines = ["%YAML:1.0", ""]
    if variant == "orb_slam3":
        lines += ['Camera.type: "PinHole"']
    lines += [f"Camera.{k}: {float(cal[k])!r}" for k in ("fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3")]
    lines += [
        f"Camera.width: {int(cal['width'])}",
        f"Camera.height: {int(cal['height'])}",
        f"Camera.fps: {float(cal['fps'])!r}",
        f"Camera.RGB: {rgb_order}",
    ]
    if sensor == "rgbd":
        df = cal.get("depth_factor")
        if not isinstance(df, (int, float)) or df <= 0:
            raise RunnerError("RGB-D needs depth_factor in calibration.yaml")
        # bf = baseline × fx; ORB-SLAM2's TUM RGB-D settings use 40 (8 cm × 500 px): it only
        # sets the close/far depth threshold ThDepth × bf / fx.
        lines += [f"Camera.bf: {float(params.get('bf', 40.0))!r}", f"ThDepth: {float(params.get('th_depth', 40.0))!r}",
                  f"DepthMapFactor: {float(df)!r}"]
    lines += [
        f"ORBextractor.nFeatures: {int(nf)}",
        f"ORBextractor.scaleFactor: {float(params.get('scale_factor', 1.2))!r}",
        f"ORBextractor.nLevels: {int(params.get('n_levels', 8))}",
        f"ORBextractor.iniThFAST: {int(params.get('ini_th_fast', 20))}",
        f"ORBextractor.minThFAST: {int(params.get('min_th_fast', 7))}",
        # Read only when a viewer exists; the images build with the viewer off.
        "Viewer.KeyFrameSize: 0.05", "Viewer.KeyFrameLineWidth: 1", "Viewer.GraphLineWidth: 0.9",
        "Viewer.PointSize: 2", "Viewer.CameraSize: 0.08", "Viewer.CameraLineWidth: 3",
        "Viewer.ViewpointX: 0", "Viewer.ViewpointY: -0.7", "Viewer.ViewpointZ: -1.8", "Viewer.ViewpointF: 500",
    ]
    return "\n".join(lines) + "\n"


def prepare(seq: str, cal: dict, params: dict, work: str) -> dict:
    """Write the work folder; return {"argv": [...], "cwd": work, "stamps": every frame's stamp,
    "fed": the stamps of the frames the example reads (RGB-D: those paired with a depth image)}."""
    sensor = params.get("sensor", "mono")
    variant = params.get("variant", "orb_slam2")
    if sensor not in ("mono", "rgbd"):
        raise RunnerError(f"sensor {sensor!r}: this runner supports mono and rgbd")
    if variant not in ("orb_slam2", "orb_slam3"):
        raise RunnerError(f"variant {variant!r}: expected orb_slam2 or orb_slam3")
    os.makedirs(work, exist_ok=True)
    rgb = read_frame_list(os.path.join(seq, "rgb.txt"))
    if not rgb:
        raise RunnerError(f"{seq}/rgb.txt lists no frames")
    settings = os.path.join(work, "settings.yaml")
    with open(settings, "w", encoding="utf-8") as f:
        f.write(settings_yaml(cal, params, sensor, variant))
    for sub in ("rgb", "depth"):
        src, dst = os.path.join(seq, sub), os.path.join(work, sub)
        if os.path.isdir(src) and not os.path.lexists(dst):
            os.symlink(src, dst)
    examples = os.path.join(INSTALL, "Examples")
    if sensor == "mono":
        with open(os.path.join(work, "rgb.txt"), "w", encoding="utf-8") as f:
            f.write("# color images\n# generated by evalctl from the canonical rgb.txt\n# timestamp filename\n")
            f.writelines(f"{t:.6f} {p}\n" for t, p in rgb)
        argv = [os.path.join(examples, "Monocular", "mono_tum"), VOCABULARY, settings, work]
    else:
        depth = read_frame_list(os.path.join(seq, "depth.txt"))
        pairs = associate(rgb, depth)
        if not pairs:
            raise RunnerError("no rgb/depth pairs within 20 ms (depth.txt)")
        assoc = os.path.join(work, "associations.txt")
        with open(assoc, "w", encoding="utf-8") as f:
            f.writelines(f"{tr:.6f} {pr} {td:.6f} {pd}\n" for (tr, pr), (td, pd) in pairs)
        argv = [os.path.join(examples, "RGB-D", "rgbd_tum"), VOCABULARY, settings, work, assoc]
        # rgbd_tum sees only the colour frames with a depth image within 20 ms.
        return {"argv": argv, "cwd": work, "stamps": [t for t, _ in rgb],
                "fed": [tr for (tr, _), _ in pairs]}
    return {"argv": argv, "cwd": work, "stamps": [t for t, _ in rgb], "fed": [t for t, _ in rgb]}


def parse_trajectory(text: str, stamps: list[float]):
    """Rows of an ORB-SLAM TUM file, snapped to frame stamps (its 6 decimals), and lines skipped."""
    return parse_tum_trajectory(text, stamps)


def convert(work: str, stamps: list[float]) -> dict:
    """{"poses": text, "keyframes": text or None, "skipped": n, "source": name, "tracked": the
    frame stamps poses.txt holds}."""
    def read(name):
        p = os.path.join(work, name)
        if not os.path.isfile(p):
            return None
        with open(p, encoding="utf-8", errors="replace") as f:
            return f.read()

    cam, kf = read("CameraTrajectory.txt"), read("KeyFrameTrajectory.txt")
    out = {"poses": "", "keyframes": None, "skipped": 0, "source": None, "tracked": []}
    if kf is not None:
        rows, sk = parse_trajectory(kf, stamps)
        out["keyframes"] = format_tum(rows)
        out["poses"], out["skipped"], out["source"] = out["keyframes"], sk, "KeyFrameTrajectory.txt"
        out["tracked"] = [r[0] for r in rows]
    if cam is not None:
        rows, sk = parse_trajectory(cam, stamps)
        out["poses"], out["skipped"], out["source"] = format_tum(rows), sk, "CameraTrajectory.txt"
        out["tracked"] = [r[0] for r in rows]
    return out


def tracking(res: dict, stamps: list[float]) -> dict:
    """extra/tracking.json of a converted run: "not initialised" when ORB-SLAM saved no pose
    (monocular ORB-SLAM2 that never initialised writes no CameraTrajectory.txt and an empty
    KeyFrameTrajectory.txt). With keyframes only, gaps between them are not losses."""
    rep = tracking_report(stamps, res["tracked"])
    if res["source"] == "KeyFrameTrajectory.txt" and res["tracked"]:
        for k in ("first_lost_frame", "first_lost_stamp"):
            rep.pop(k, None)
        rep["reason"] = "only the keyframe trajectory was saved"
    return rep


def frame_times(work: str, fed: list[float]):
    """(rows, skipped) of the examples' FrameTimes.txt: (frame stamp, seconds in TrackMonocular /
    TrackRGBD) per frame fed, in feed order; None when the example wrote no such file (an image
    without the example patch, or it died before its first frame)."""
    p = os.path.join(work, "FrameTimes.txt")
    if not os.path.isfile(p):
        return None
    with open(p, encoding="utf-8", errors="replace") as f:
        return parse_frame_times(f.read(), fed)
