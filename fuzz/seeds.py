#!/usr/bin/env python3
"""Write the seed corpora of the fuzz targets into fuzz/corpus/<target>/.

Run from anywhere: `python3 fuzz/seeds.py`. The seeds mirror the fixtures the
tests build (tests/archive.rs, tests/datasets.rs, tests/analysis.rs,
tests/demo.rs): small trajectories in each format, a calibration.yaml, a tiny
DBoW2 vocabulary, the repository's own datasets.yaml / algorithms.yaml, and
benign and hostile archives (links through earlier links, folders replaced by
links, hard links, zip in zip). Nothing is copied from ../shared/data.
"""
import bz2
import gzip
import io
import os
import shutil
import struct
import tarfile
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
CORPUS = os.path.join(HERE, "corpus")


def put(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# --- archives -------------------------------------------------------------
# A member: ("d", name) | ("f", name, bytes) | ("l", name, target) | ("h", name, target)


def tar_of(members):
    out = io.BytesIO()
    with tarfile.open(fileobj=out, mode="w", format=tarfile.GNU_FORMAT) as t:
        for m in members:
            ti = tarfile.TarInfo(m[1].rstrip("/"))
            if m[0] == "d":
                ti.type = tarfile.DIRTYPE
                ti.mode = 0o755
                t.addfile(ti)
            elif m[0] == "f":
                ti.size = len(m[2])
                t.addfile(ti, io.BytesIO(m[2]))
            else:
                ti.type = tarfile.SYMTYPE if m[0] == "l" else tarfile.LNKTYPE
                ti.linkname = m[2]
                t.addfile(ti)
    return out.getvalue()


def zip_of(members):
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w") as z:
        for m in members:
            if m[0] == "d":
                zi = zipfile.ZipInfo(m[1].rstrip("/") + "/")
                zi.external_attr = (0o40755 << 16) | 0x10
                z.writestr(zi, b"")
            elif m[0] == "f":
                z.writestr(m[1], m[2])
            elif m[0] == "l":
                zi = zipfile.ZipInfo(m[1])
                zi.create_system = 3
                zi.external_attr = 0o120777 << 16
                z.writestr(zi, m[2])
    return out.getvalue()


UP = [("d", "c1/c2/c3/c4/"), ("l", "c1/c2/c3/c4/up", "../../../..")]
ARCHIVES = {
    "benign": [
        ("d", "seq/rgb/"),
        ("f", "seq/rgb/1.png", b"p"),
        ("l", "seq/latest", "rgb/1.png"),
        ("l", "seq/r", "rgb"),
        ("l", "seq/back", "r/../rgb/1.png"),
        ("f", "seq/notes.txt", b"notes"),
        ("h", "seq/hl", "seq/notes.txt"),
    ],
    "write_through": UP + [
        ("d", "x/"),
        ("l", "x", "c1/c2/c3/c4/up/../../../canary"),
        ("f", "x/PWNED", b"pwned"),
    ],
    "rgb_link": UP + [
        ("d", "rgb/"),
        ("l", "rgb/PWNED", "../c1/c2/c3/c4/up/../../../canary"),
    ],
    "chain": [
        ("d", "q1/q2/q3/"),
        ("l", "q1/q2/q3/up", "../../.."),
        ("l", "q1/q2/q3/up2", "up"),
        ("l", "q1/q2/q3/esc", "up2/../../../canary"),
    ],
    "late": [("l", "l", "p/.."), ("l", "p", ".")],
    "hard": UP + [("d", "x/"), ("f", "x/f", b"f"), ("h", "h", "x/f")],
}


def archives():
    for name, members in ARCHIVES.items():
        t = tar_of(members)
        z = zip_of(members)
        # The target's first byte picks the container (see fuzz_targets/archive.rs).
        put("archive", f"{name}-tar", b"\x00" + t)
        put("archive", f"{name}-targz", b"\x01" + t)
        put("archive", f"{name}-rawtgz", b"\x02" + gzip.compress(t))
        put("archive", f"{name}-zip", b"\x03" + z)
        put("archive", f"{name}-zipinzip", b"\x04" + z)


# --- text readers ---------------------------------------------------------
def texts():
    put("trajectory_tum", "fr1", "# timestamp tx ty tz qx qy qz qw\n"
        "1305031098.6659 1.3563 0.6305 1.6380 0.6132 0.5962 -0.3311 -0.3986\n"
        "1305031098.6758 1.3543 0.6306 1.6360 0.6129 0.5966 -0.3316 -0.3980\n")
    put("trajectory_tum", "icl", "0 0 0 -2.25 0 0 0 1\n1 0.000790207 0.0205082 -2.24628 "
        "-0.000341 0.000905 0.000124 1\n2 0.00157 0.0410 -2.2425 -0.0007 0.0018 0.00025 1\n")
    put("trajectory_tum", "bad", "1305031102.16 1 2 3 0 0 0 1\n1305031102.20 1 2 x 0 0 0 1\n")
    put("trajectory_tum", "ns", "1305031102160407000 1 2 3 0 0 0 1\n1305031102194330000 1 2 3 0 0 0 1\n")
    kitti = ("1 0 0 0 0 1 0 0 0 0 1 0\n"
             "0.9999 0.0001 -0.0105 0.0483 -0.0001 1 0.0008 -0.0231 0.0105 -0.0008 0.9999 0.5021\n")
    put("trajectory_kitti", "poses", kitti)
    put("trajectory_kitti", "times", kitti + "---\n0.0\n0.103\n")
    put("trajectory_kitti", "short_times", kitti + "---\n0.0\n")
    put("trajectory_euroc", "gt", "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], "
        "q_RS_x [], q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], "
        "b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], "
        "b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n"
        "1403636579758555392,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,"
        "-0.027876,0.033207,0.800006,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\n"
        "1403636579763555584,4.688177,-1.786770,0.787350,0.534640,-0.152990,-0.826976,-0.082863,"
        "-0.029272,0.033992,0.804771,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\n")
    put("trajectory_euroc", "eight", "#timestamp [ns],x,y,z,qw,qx,qy,qz\n"
        "1403636579758555392,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152\n")
    put("calibration", "tum", "# evalctl canonical calibration (schema 1)\nschema: 1\n"
        "camera_model: pinhole\nwidth: 640\nheight: 480\nfx: 517.306408\nfy: 516.469215\n"
        "cx: 318.64304\ncy: 255.313989\ndistortion_model: radtan\nk1: 0.262383\nk2: -0.953104\n"
        "p1: -0.005358\np2: 0.002628\nk3: 1.163314\nfps: 30\ndepth_factor: 5000\ncolor: rgb\n")
    put("calibration", "kitti", "schema: 1\ncamera_model: pinhole\nwidth: 1226\nheight: 370\n"
        "fx: 707.0912\nfy: 707.0912\ncx: 601.8873\ncy: 183.1104\ndistortion_model: radtan\n"
        "k1: 0\nk2: 0\np1: 0\np2: 0\nk3: 0\nfps: 10\ndepth_factor: null\ncolor: gray\n")
    # A k = 2, L = 2 vocabulary: 2 inner nodes, 4 leaves.
    desc = " ".join(["0"] * 32)
    lines = ["2 2 0 0"]
    lines += [f"0 0 {desc} 0", f"0 0 {desc} 0"]
    lines += [f"{p} 1 {desc} 0.5" for p in (1, 1, 2, 2)]
    put("vocabulary", "k2l2", "\n".join(lines) + "\n")
    put("vocabulary", "bad_header", "10 6 0\n")
    for name in ("datasets", "algorithms"):
        d = os.path.join(CORPUS, f"{name}_manifest")
        os.makedirs(d, exist_ok=True)
        shutil.copy(os.path.join(REPO, f"{name}.yaml"), os.path.join(d, f"{name}.yaml"))
    # One seed per top-level entry as well (a manifest of one dataset / one
    # algorithm): small inputs keep the per-execution cost low, so the runs
    # reach 10^7 executions; the whole files stay seeds too.
    for name in ("datasets", "algorithms"):
        with open(os.path.join(REPO, f"{name}.yaml")) as f:
            text = f.read()
        section, chunk = None, []
        def flush():
            if section and chunk:
                put(f"{name}_manifest", f"entry_{section}_{flush.n:03}", f"{section}:\n" + "".join(chunk))
                flush.n += 1
        flush.n = 0
        for line in text.splitlines(keepends=True):
            if line and not line[0].isspace() and not line.startswith("#") and line.rstrip().endswith(":"):
                flush(); chunk = []; section = line.rstrip()[:-1]
            elif line.startswith("  ") and not line.startswith("   ") and line.rstrip().endswith(":") and section:
                flush(); chunk = [line]
            elif section:
                chunk.append(line)
        flush()
    put("datasets_manifest", "small", "datasets:\n  blob:\n    kind: tum\n    sequences:\n"
        "      - name: s\n        file_name: blob.bin\n        urls: [\"http://127.0.0.1:1/x\"]\n")


# --- recordings (target `recording`: first byte 0 bag, 1 mcap, 2 db3) ------
def ros1_msg(sec, nsec, frame, p, q):
    f = frame.encode()
    return struct.pack("<III", 0, sec, nsec) + struct.pack("<I", len(f)) + f + struct.pack("<7d", *p, *q)


def ros1_record(fields, data):
    h = b"".join(struct.pack("<I", len(k) + 1 + len(v)) + k + b"=" + v for k, v in fields)
    return struct.pack("<I", len(h)) + h + struct.pack("<I", len(data)) + data


def ros1_bag(compression):
    conn_hdr = b"".join(struct.pack("<I", len(x)) + x for x in
                        (b"topic=/gt", b"type=geometry_msgs/PoseStamped", b"md5sum=d3812c3cbc69362b77dc0b19b345f8f5"))
    conn = ros1_record([(b"op", b"\x07"), (b"conn", struct.pack("<I", 0)), (b"topic", b"/gt")], conn_hdr)
    msgs = b"".join(
        ros1_record([(b"op", b"\x02"), (b"conn", struct.pack("<I", 0)), (b"time", struct.pack("<II", 10 + i, 0))],
                    ros1_msg(10 + i, 0, "world", (i, 0.5, 0.25), (0, 0, 0, 1)))
        for i in range(3))
    inner = conn + msgs
    data = {b"none": inner, b"bz2": bz2.compress(inner)}[compression]
    chunk = ros1_record([(b"op", b"\x05"), (b"compression", compression), (b"size", struct.pack("<I", len(inner)))], data)
    header = ros1_record([(b"op", b"\x03"), (b"index_pos", struct.pack("<Q", 0)),
                          (b"conn_count", struct.pack("<I", 1)), (b"chunk_count", struct.pack("<I", 1))], b" " * 16)
    return b"#ROSBAG V2.0\n" + header + chunk + conn


def mcap_file():
    def s(x):
        x = x.encode()
        return struct.pack("<I", len(x)) + x

    def rec(op, body):
        return bytes([op]) + struct.pack("<Q", len(body)) + body
    out = b"\x89MCAP0\r\n" + rec(1, s("ros2") + s("seeds"))
    out += rec(3, struct.pack("<H", 1) + s("geometry_msgs/msg/PoseStamped") + s("ros2msg") + s(""))
    out += rec(4, struct.pack("<HH", 1, 1) + s("/gt") + s("cdr") + struct.pack("<I", 0))
    for i in range(3):
        cdr = b"\x00\x01\x00\x00" + struct.pack("<iI", 10 + i, 0) + s("world\0") + b"\0" * 6
        cdr += struct.pack("<7d", i, 0.5, 0.25, 0, 0, 0, 1)
        out += rec(5, struct.pack("<HIQQ", 1, i, (10 + i) * 10**9, (10 + i) * 10**9) + cdr)
    out += rec(0x0F, struct.pack("<I", 0)) + rec(2, struct.pack("<QQI", 0, 0, 0)) + b"\x89MCAP0\r\n"
    return out


def db3_file():
    import sqlite3
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, "x.db3")
        db = sqlite3.connect(p)
        db.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT, type TEXT, "
                   "serialization_format TEXT, offered_qos_profiles TEXT)")
        db.execute("CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER, timestamp INTEGER, data BLOB)")
        db.execute("INSERT INTO topics VALUES (1, '/gt', 'geometry_msgs/msg/PoseStamped', 'cdr', '')")
        for i in range(3):
            cdr = b"\x00\x01\x00\x00" + struct.pack("<iI", 10 + i, 0) + struct.pack("<I", 6) + b"world\0" + b"\0" * 6
            cdr += struct.pack("<7d", i, 0.5, 0.25, 0, 0, 0, 1)
            db.execute("INSERT INTO messages VALUES (?, 1, ?, ?)", (i + 1, (10 + i) * 10**9, cdr))
        db.commit()
        db.close()
        with open(p, "rb") as f:
            return f.read()


def recordings():
    put("recording", "bag_none", b"\x00" + ros1_bag(b"none"))
    put("recording", "bag_bz2", b"\x00" + ros1_bag(b"bz2"))
    put("recording", "mcap", b"\x01" + mcap_file())
    put("recording", "db3", b"\x02" + db3_file())


if __name__ == "__main__":
    archives()
    texts()
    recordings()
    for t in sorted(os.listdir(CORPUS)):
        print(t, len(os.listdir(os.path.join(CORPUS, t))))
