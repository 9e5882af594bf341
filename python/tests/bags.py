"""Bags written by the ``rosbags`` package, as a ROS user's recorder writes them.

``carmen_to_bag`` turns a CARMEN log into LaserScan + TF messages: the odometry in
``odom → base_link``, the corrected pose in ``map → odom`` and a static
``base_link → laser``, so that TF composes back the log's corrected laser pose at
each scan's stamp. ``map_to_bag`` turns a ROS map (YAML + image) into
OccupancyGrid messages with the values nav2's map_server publishes.

Run as a script it writes the small fixture bags the Rust tests read
(``tests/fixtures/bags``); the Python tests call the functions at test time.
"""

import gzip
import math
from pathlib import Path
import sys

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

# The laser sits 0.2 m ahead of the base and 0.3 m up, turned 0.1 rad.
LASER_IN_BASE = (0.2, 0.0, 0.1)
LASER_Z = 0.3
KINDS = ("mcap", "db3", "bag")


def read_carmen(path):
    """(ranges, corrected pose, odometry pose, timestamp) of every FLASER line."""
    opener = gzip.open if Path(path).read_bytes()[:2] == b"\x1f\x8b" else open
    scans = []
    with opener(path, "rt") as f:
        for line in f:
            fields = line.split()
            if not fields or fields[0] != "FLASER":
                continue
            n = int(fields[1])
            ranges = [float(v) for v in fields[2 : 2 + n]]
            x, y, t, ox, oy, ot = (float(v) for v in fields[2 + n : 8 + n])
            stamp = float(fields[8 + n]) if len(fields) > 8 + n else float(len(scans))
            scans.append((ranges, (x, y, t), (ox, oy, ot), stamp))
    return scans


def compose(a, b):
    """The planar pose b expressed in a's parent."""
    ax, ay, at = a
    bx, by, bt = b
    return (ax + math.cos(at) * bx - math.sin(at) * by, ay + math.sin(at) * bx + math.cos(at) * by, at + bt)


def inverse(a):
    x, y, t = a
    return (-math.cos(t) * x - math.sin(t) * y, math.sin(t) * x - math.cos(t) * y, -t)


class Bag:
    """One writer over the three containers, with the typestore of its ROS."""

    def __init__(self, path, kind):
        self.kind = kind
        ros1 = kind == "bag"
        self.store = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
        if "tf2_msgs/msg/TFMessage" not in self.store.types:
            # rosbags' Noetic store lacks tf2_msgs; its one message is this.
            self.store.register(
                get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage")
            )
        if ros1:
            self.writer = Writer1(path)
        else:
            plugin = StoragePlugin.MCAP if kind == "mcap" else StoragePlugin.SQLITE3
            self.writer = Writer2(path, version=9, storage_plugin=plugin)
        self.writer.open()
        self.connections = {}

    def connect(self, topic, msgtype):
        self.connections[topic] = self.writer.add_connection(topic, msgtype, typestore=self.store)

    def write(self, topic, msg, stamp_ns):
        c = self.connections[topic]
        if self.kind == "bag":
            data = self.store.serialize_ros1(msg, c.msgtype)
        else:
            data = self.store.serialize_cdr(msg, c.msgtype)
        self.writer.write(c, stamp_ns, data)

    def header(self, stamp_ns, frame):
        m = self.store.types
        stamp = m["builtin_interfaces/msg/Time"](sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9)
        if self.kind == "bag":
            return m["std_msgs/msg/Header"](seq=0, stamp=stamp, frame_id=frame)
        return m["std_msgs/msg/Header"](stamp=stamp, frame_id=frame)

    def transform(self, stamp_ns, parent, child, pose, z=0.0):
        m = self.store.types
        x, y, t = pose
        return m["geometry_msgs/msg/TransformStamped"](
            header=self.header(stamp_ns, parent),
            child_frame_id=child,
            transform=m["geometry_msgs/msg/Transform"](
                translation=m["geometry_msgs/msg/Vector3"](x=x, y=y, z=z),
                rotation=m["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(t / 2), w=math.cos(t / 2)),
            ),
        )

    def close(self):
        self.writer.close()


def bag_path(out, kind):
    """Where a bag of `kind` is written: a ROS 1 file, or a ROS 2 bag folder."""
    return Path(f"{out}.bag") if kind == "bag" else Path(f"{out}_{kind}")


def carmen_to_bag(log, out, kind, first=None):
    """Writes the scans of a CARMEN log as a bag of `kind` (mcap, db3, bag); returns its path."""
    scans = read_carmen(log)[:first]
    path = bag_path(out, kind)
    bag = Bag(path, kind)
    m = bag.store.types
    bag.connect("/tf_static", "tf2_msgs/msg/TFMessage")
    bag.connect("/tf", "tf2_msgs/msg/TFMessage")
    bag.connect("/scan", "sensor_msgs/msg/LaserScan")
    laser_to_base = inverse(LASER_IN_BASE)
    stamps = []
    for _, _, _, t in scans:
        ns = round(t * 1e9)
        # TF keeps one transform per stamp: a log's repeated stamps move on by 1 µs.
        stamps.append(max(ns, stamps[-1] + 1000) if stamps else ns)
    static = bag.transform(stamps[0], "base_link", "laser", LASER_IN_BASE, z=LASER_Z)
    bag.write("/tf_static", m["tf2_msgs/msg/TFMessage"](transforms=[static]), stamps[0])
    for (ranges, corrected, odometry, _), ns in zip(scans, stamps):
        base = compose(corrected, laser_to_base)
        odom_base = compose(odometry, laser_to_base)
        map_odom = compose(base, inverse(odom_base))
        tf = [bag.transform(ns, "map", "odom", map_odom), bag.transform(ns, "odom", "base_link", odom_base)]
        bag.write("/tf", m["tf2_msgs/msg/TFMessage"](transforms=tf), ns)
        n = len(ranges)
        intervals = n - 1 if n % 2 == 1 else n
        step = math.pi / max(intervals, 1)
        scan = m["sensor_msgs/msg/LaserScan"](
            header=bag.header(ns, "laser"),
            angle_min=-math.pi / 2,
            angle_max=-math.pi / 2 + step * (n - 1),
            angle_increment=step,
            time_increment=0.0,
            scan_time=0.0,
            range_min=0.0,
            range_max=100.0,
            ranges=np.array(ranges, dtype=np.float32),
            intensities=np.array([], dtype=np.float32),
        )
        bag.write("/scan", scan, ns)
    bag.close()
    return path


def occupancy_values(yaml_path):
    """The OccupancyGrid data nav2's map_server publishes for a map YAML (trinary or scale mode), rows bottom-up."""
    from PIL import Image

    meta = {}
    for line in Path(yaml_path).read_text().splitlines():
        if ":" in line:
            k, v = line.split(":", 1)
            meta[k.strip()] = v.strip()
    image = Image.open(Path(yaml_path).parent / meta["image"])
    has_alpha = image.mode in ("LA", "RGBA")
    px = np.asarray(image.convert("RGBA" if has_alpha else "RGB"), dtype=np.float64)
    colour = px[..., :3].mean(axis=2) / 255.0
    alpha = px[..., 3] / 255.0 if has_alpha else np.ones(colour.shape)
    occ_t, free_t = float(meta["occupied_thresh"]), float(meta["free_thresh"])
    mode = meta.get("mode", "trinary")
    negate = meta["negate"] not in ("0", "false")
    shade = colour if mode == "scale" else (3 * colour + alpha) / 4 if has_alpha else colour
    occ = shade if negate else 1.0 - shade
    values = np.full(occ.shape, -1, dtype=np.int8)
    values[occ > occ_t] = 100
    values[occ < free_t] = 0
    if mode == "scale":
        band = (occ >= free_t) & (occ <= occ_t)
        values[band] = np.rint((occ[band] - free_t) / (occ_t - free_t) * 100).astype(np.int8)
        values[alpha < 1.0] = -1
    origin = [float(v) for v in meta["origin"].strip("[]").split(",")]
    return values[::-1].copy(), float(meta["resolution"]), origin


def map_to_bag(yaml_path, out, kind, stamps_ns, frame="map", edit=None):
    """Writes the map as one OccupancyGrid message per stamp on /map (plus a /chatter topic that is not a map).

    `edit(i, values)` may change the values of message i (the later messages of a SLAM run)."""
    values, resolution, (x, y, yaw) = occupancy_values(yaml_path)
    path = bag_path(out, kind)
    bag = Bag(path, kind)
    m = bag.store.types
    bag.connect("/map", "nav_msgs/msg/OccupancyGrid")
    bag.connect("/chatter", "std_msgs/msg/String")
    for i, ns in enumerate(stamps_ns):
        v = values.copy()
        if edit is not None:
            edit(i, v)
        h, w = v.shape
        info_args = dict(
            map_load_time=bag.header(ns, frame).stamp,
            resolution=resolution,
            width=w,
            height=h,
            origin=m["geometry_msgs/msg/Pose"](
                position=m["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
                orientation=m["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)),
            ),
        )
        grid = m["nav_msgs/msg/OccupancyGrid"](
            header=bag.header(ns, frame), info=m["nav_msgs/msg/MapMetaData"](**info_args), data=v.reshape(-1)
        )
        bag.write("/map", grid, ns)
        bag.write("/chatter", m["std_msgs/msg/String"](data=f"map {i}"), ns)
    bag.close()
    return path


def wall_in_second(i, values):
    """The second message of a SLAM run: a wall seen where the first had free space."""
    if i == 1:
        values[40:44, 60:90] = 100


def main(out_dir):
    """The fixtures of the Rust tests: the first 12 scans of the Freiburg log in each container, and two maps."""
    repo = Path(__file__).resolve().parents[2]
    out_dir = Path(out_dir)
    for kind in KINDS:
        carmen_to_bag(repo / "data/logs/freiburg-101-corrected.log.gz", out_dir / "scans", kind, first=12)
    stamps = [1_700_000_000 * 10**9, 1_700_000_000 * 10**9 + 5 * 10**8]
    map_to_bag(repo / "examples/ros/office_scale.yaml", out_dir / "map", "mcap", stamps, edit=wall_in_second)


if __name__ == "__main__":
    main(sys.argv[1])
