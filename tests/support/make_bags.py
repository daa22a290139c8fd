"""Write the recordings tests/bags.rs reads, from two TUM tracks.

Usage: make_bags.py GT.txt EST.txt OUT_DIR

Run in the test venv (.ci/setup.d/60-bags.sh: rosbags, mcap, mcap-ros2-support,
evo, pinned). Writes into OUT_DIR:
  ros1.bag            /gt, /est PoseStamped, /est_odom Odometry, /est_cov
                      PoseWithCovarianceStamped, /est_tfs TransformStamped,
                      /chatter std_msgs/String (uncompressed chunks)
  ros1_bz2.bag, ros1_lz4.bag   /gt, /est with bz2 / lz4 chunks
  tf.bag              /tf: odom->base_link (moving), /tf_static: world->odom, such that
                      world->base_link is the ground truth; /gt as reference
  ros2_sqlite/        ROS 2 bag (sqlite3 storage): the topics of ros1.bag and tf.bag
  ros2_mcap/          ROS 2 bag (mcap storage): /gt, /est
  standalone.mcap     mcap-ros2-support writer (zstd chunks): /gt, /est PoseStamped
  standalone_lz4.mcap the same with lz4 chunks
Header stamps are the TUM stamps split exactly into sec/nanosec (decimal text, no
float rounding); the record time is the header stamp + 2.5 ms.
"""

import sys
from decimal import Decimal
from pathlib import Path

import numpy as np
from mcap.writer import CompressionType
from mcap_ros2.writer import Writer as McapWriter
from rosbags.rosbag1 import Writer as Bag1Writer
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Bag2Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

RECORD_DELAY_NS = 2_500_000


def read_tum(path):
    rows = []
    for line in Path(path).read_text().splitlines():
        t = line.strip()
        if not t or t.startswith("#"):
            continue
        f = t.replace(",", " ").split()
        stamp = Decimal(f[0])
        sec = int(stamp)
        nsec = int((stamp - sec) * 1_000_000_000)
        rows.append((sec, nsec, [float(x) for x in f[1:4]], [float(x) for x in f[4:8]]))
    return rows


def stamp_ns(row):
    return row[0] * 1_000_000_000 + row[1] + RECORD_DELAY_NS


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]


def quat_rot(q, v):
    x, y, z, w = q
    r = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    return list(r @ np.array(v))


# world -> odom, static: a yaw of 30 degrees and an offset.
STATIC_T = [0.5, -1.25, 0.3]
STATIC_Q = [0.0, 0.0, float(np.sin(np.pi / 12)), float(np.cos(np.pi / 12))]


def odom_to_base(row):
    """odom->base_link such that world->odom * odom->base_link = the GT pose."""
    inv_q = [-STATIC_Q[0], -STATIC_Q[1], -STATIC_Q[2], STATIC_Q[3]]
    p = [row[2][i] - STATIC_T[i] for i in range(3)]
    return quat_rot(inv_q, p), quat_mul(inv_q, row[3])


class Msgs:
    def __init__(self, ts):
        self.ts = ts
        self.T = ts.types

    def header(self, row, frame="world"):
        header = self.T["std_msgs/msg/Header"]
        stamp = self.T["builtin_interfaces/msg/Time"](sec=row[0], nanosec=row[1])
        if "seq" in header.__dataclass_fields__:  # ROS 1
            return header(seq=0, stamp=stamp, frame_id=frame)
        return header(stamp=stamp, frame_id=frame)

    def pose(self, p, q):
        T = self.T
        return T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=p[0], y=p[1], z=p[2]),
            orientation=T["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3]),
        )

    def transform(self, row, parent, child, p, q):
        T = self.T
        return T["geometry_msgs/msg/TransformStamped"](
            header=self.header(row, parent),
            child_frame_id=child,
            transform=T["geometry_msgs/msg/Transform"](
                translation=T["geometry_msgs/msg/Vector3"](x=p[0], y=p[1], z=p[2]),
                rotation=T["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3]),
            ),
        )

    def make(self, kind, row):
        T = self.T
        cov = np.zeros(36, dtype=np.float64)
        if kind == "geometry_msgs/msg/PoseStamped":
            return T[kind](header=self.header(row), pose=self.pose(row[2], row[3]))
        if kind == "geometry_msgs/msg/PoseWithCovarianceStamped":
            return T[kind](
                header=self.header(row),
                pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=self.pose(row[2], row[3]), covariance=cov),
            )
        if kind == "nav_msgs/msg/Odometry":
            z = T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
            return T[kind](
                header=self.header(row),
                child_frame_id="base_link",
                pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=self.pose(row[2], row[3]), covariance=cov),
                twist=T["geometry_msgs/msg/TwistWithCovariance"](
                    twist=T["geometry_msgs/msg/Twist"](linear=z, angular=z), covariance=cov
                ),
            )
        if kind == "geometry_msgs/msg/TransformStamped":
            return self.transform(row, "world", "camera", row[2], row[3])
        raise ValueError(kind)

    def tf(self, transforms):
        return self.T["tf2_msgs/msg/TFMessage"](transforms=transforms)


POSE_TOPICS = [
    ("/gt", "geometry_msgs/msg/PoseStamped", "gt"),
    ("/est", "geometry_msgs/msg/PoseStamped", "est"),
    ("/est_odom", "nav_msgs/msg/Odometry", "est"),
    ("/est_cov", "geometry_msgs/msg/PoseWithCovarianceStamped", "est"),
    ("/est_tfs", "geometry_msgs/msg/TransformStamped", "est"),
]


def messages(tracks, topics):
    """(record ns, topic, msgtype, row) sorted by record time, as a recorder writes."""
    out = []
    for topic, kind, which in topics:
        for row in tracks[which]:
            out.append((stamp_ns(row), topic, kind, row))
    out.sort(key=lambda m: m[0])
    return out


def tf_messages(m, gt):
    """(record ns, topic, msg) of /tf_static (once) and /tf (one per GT row)."""
    out = [(stamp_ns(gt[0]) - 1000, "/tf_static", m.tf([m.transform(gt[0], "world", "odom", STATIC_T, STATIC_Q)]))]
    for row in gt:
        p, q = odom_to_base(row)
        out.append((stamp_ns(row), "/tf", m.tf([m.transform(row, "odom", "base_link", p, q)])))
    return out


def write_ros1(path, tracks, topics, compression=None, tf=False, chatter=False):
    ts = get_typestore(Stores.ROS1_NOETIC)
    if "tf2_msgs/msg/TFMessage" not in ts.types:  # not in rosbags' noetic store
        ts.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
    m = Msgs(ts)
    w = Bag1Writer(path)
    if compression:
        w.set_compression(compression)
    with w:
        conns = {}
        for topic, kind, _ in topics:
            conns[topic] = w.add_connection(topic, kind, typestore=ts)
        for ns, topic, kind, row in messages(tracks, topics):
            w.write(conns[topic], ns, ts.serialize_ros1(m.make(kind, row), kind))
        if tf:
            for topic in ("/tf_static", "/tf"):
                conns[topic] = w.add_connection(topic, "tf2_msgs/msg/TFMessage", typestore=ts)
            for ns, topic, msg in tf_messages(m, tracks["gt"]):
                w.write(conns[topic], ns, ts.serialize_ros1(msg, "tf2_msgs/msg/TFMessage"))
        if chatter:
            c = w.add_connection("/chatter", "std_msgs/msg/String", typestore=ts)
            w.write(c, stamp_ns(tracks["gt"][0]), ts.serialize_ros1(ts.types["std_msgs/msg/String"](data="hi"), "std_msgs/msg/String"))


def write_ros2(path, tracks, topics, storage, tf=False):
    ts = get_typestore(Stores.ROS2_HUMBLE)
    m = Msgs(ts)
    with Bag2Writer(path, version=9, storage_plugin=storage) as w:
        conns = {}
        for topic, kind, _ in topics:
            conns[topic] = w.add_connection(topic, kind, typestore=ts)
        if tf:
            for topic in ("/tf_static", "/tf"):
                conns[topic] = w.add_connection(topic, "tf2_msgs/msg/TFMessage", typestore=ts)
        for ns, topic, kind, row in messages(tracks, topics):
            w.write(conns[topic], ns, ts.serialize_cdr(m.make(kind, row), kind))
        if tf:
            for ns, topic, msg in tf_messages(m, tracks["gt"]):
                w.write(conns[topic], ns, ts.serialize_cdr(msg, "tf2_msgs/msg/TFMessage"))


POSE_STAMPED_DEF = """std_msgs/Header header
geometry_msgs/Pose pose
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: geometry_msgs/Pose
geometry_msgs/Point position
geometry_msgs/Quaternion orientation
================================================================================
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z
================================================================================
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w
"""


def write_mcap(path, tracks, compression):
    with open(path, "wb") as f:
        w = McapWriter(f, compression=compression)
        schema = w.register_msgdef("geometry_msgs/msg/PoseStamped", POSE_STAMPED_DEF)
        for ns, topic, _kind, row in messages(tracks, POSE_TOPICS[:2]):
            msg = {
                "header": {"stamp": {"sec": row[0], "nanosec": row[1]}, "frame_id": "world"},
                "pose": {
                    "position": {"x": row[2][0], "y": row[2][1], "z": row[2][2]},
                    "orientation": {"x": row[3][0], "y": row[3][1], "z": row[3][2], "w": row[3][3]},
                },
            }
            w.write_message(topic, schema, msg, log_time=ns, publish_time=ns)
        w.finish()


def main():
    gt, est, out = sys.argv[1], sys.argv[2], Path(sys.argv[3])
    out.mkdir(parents=True, exist_ok=True)
    tracks = {"gt": read_tum(gt), "est": read_tum(est)}
    write_ros1(out / "ros1.bag", tracks, POSE_TOPICS, chatter=True)
    write_ros1(out / "ros1_bz2.bag", tracks, POSE_TOPICS[:2], Bag1Writer.CompressionFormat.BZ2)
    write_ros1(out / "ros1_lz4.bag", tracks, POSE_TOPICS[:2], Bag1Writer.CompressionFormat.LZ4)
    write_ros1(out / "tf.bag", tracks, POSE_TOPICS[:1], tf=True)
    write_ros2(out / "ros2_sqlite", tracks, POSE_TOPICS, StoragePlugin.SQLITE3, tf=True)
    write_ros2(out / "ros2_mcap", tracks, POSE_TOPICS[:2], StoragePlugin.MCAP)
    write_mcap(out / "standalone.mcap", tracks, CompressionType.ZSTD)
    write_mcap(out / "standalone_lz4.mcap", tracks, CompressionType.LZ4)


if __name__ == "__main__":
    main()
