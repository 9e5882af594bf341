"""Bags in, bags out, against bags the ``rosbags`` package writes (``bags.py``).

The shipped CARMEN logs become ROS 2 MCAP and SQLite bags and ROS 1 bags with LaserScan
and TF (odometry in odom → base_link, the correction in map → odom, a static
base_link → laser); ``map-log`` from each equals ``map-log`` from the log. The example ROS
map becomes OccupancyGrid messages; ``solve --topic`` writes a bag that ``rosbags`` and the
``mcap`` reader (Foxglove's) read back with the cells of ``solve`` on the YAML.
"""

import json
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

import bags
import gridlore
from test_gridlore import REPO, cli

LOGS = ["intel.gfs.log", "freiburg-101-corrected.log.gz", "aces-corrected.log.gz"]
STAMPS = [1_700_000_000 * 10**9 + k * 250_000_000 for k in range(3)]


@pytest.mark.parametrize("log", LOGS)
def test_map_log_from_each_container_equals_the_carmen_log(tmp_path, log):
    reference = tmp_path / "carmen.npy"
    cli("map-log", str(REPO / "data/logs" / log), "-o", str(reference))
    want, want_frame = gridlore.read_map_with_frame(reference)
    for kind in bags.KINDS:
        bag = bags.carmen_to_bag(REPO / "data/logs" / log, tmp_path / "run", kind)
        out = tmp_path / f"{kind}.npy"
        cli("map-log", str(bag), "--scan", "/scan", "--tf", "/tf", "--frame", "map", "-o", str(out))
        got, frame = gridlore.read_map_with_frame(out)
        assert got.shape == want.shape, kind
        assert np.abs(got - want).max() <= 1e-6, kind
        assert np.allclose(frame, want_frame, rtol=0, atol=1e-9), kind


def ros_values(codes):
    """The ROS values of derived state codes (top row first) as OccupancyGrid data (bottom row first)."""
    return gridlore.to_occupancy_grid(codes)


def wall(i, values):
    if i == 2:
        values[100:104, 20:120] = 100


@pytest.mark.parametrize("kind", bags.KINDS)
def test_solve_topic_writes_a_bag_that_rosbags_and_mcap_read(tmp_path, kind):
    yaml = REPO / "examples/ros/office_scale.yaml"
    bag = bags.map_to_bag(yaml, tmp_path / "maps", kind, STAMPS, frame="world", edit=wall)
    out = tmp_path / "derived.mcap"
    report = json.loads(cli("solve", str(bag), "--topic", "/map", "-o", str(out), "--json").stdout)
    assert [m["whole"] for m in report["messages"]] == [True, False, False]
    # The first two messages are the YAML map: the cells of `solve` on it.
    cli("solve", str(yaml), "-o", str(tmp_path / "yaml.map"))
    from_yaml = ros_values(gridlore.read_map(tmp_path / "yaml.map"))
    # The third, with a wall added, as deriving it whole gives it.
    cli("solve", str(bag), "--at", str(STAMPS[2] / 1e9), "-o", str(tmp_path / "third.map"))
    third = ros_values(gridlore.read_map(tmp_path / "third.map"))
    want = [from_yaml, from_yaml, third]
    assert not np.array_equal(from_yaml, third)

    with AnyReader([out], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        (connection,) = reader.connections
        assert (connection.topic, connection.msgtype) == ("/map_derived", "nav_msgs/msg/OccupancyGrid")
        msgs = [(t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages()]
    assert [t for t, _ in msgs] == STAMPS
    for (_, m), stamp, cells in zip(msgs, STAMPS, want):
        assert (m.header.stamp.sec * 10**9 + m.header.stamp.nanosec, m.header.frame_id) == (stamp, "world")
        assert (m.info.width, m.info.height) == (240, 180)
        assert abs(m.info.resolution - 0.05) < 1e-7
        assert (m.info.origin.position.x, m.info.origin.position.y) == (-6.0, -4.5)
        np.testing.assert_array_equal(m.data, cells)

    with open(out, "rb") as f:
        reader = make_reader(f)
        seen = [(s.name, s.encoding, c.topic, c.message_encoding, m.log_time) for s, c, m in reader.iter_messages()]
    assert seen == [("nav_msgs/msg/OccupancyGrid", "ros2msg", "/map_derived", "cdr", t) for t in STAMPS]


def test_info_and_cut_bags(tmp_path):
    bag = bags.carmen_to_bag(REPO / "data/logs/intel.gfs.log", tmp_path / "run", "mcap")
    info = json.loads(cli("info", str(bag), "--json").stdout)
    counts = {t["name"]: (t["type"], t["count"]) for t in info["topics"]}
    assert counts["/scan"] == ("sensor_msgs/msg/LaserScan", 910)
    assert counts["/tf_static"] == ("tf2_msgs/msg/TFMessage", 1)
    (mcap_file,) = bag.glob("*.mcap")
    data = mcap_file.read_bytes()
    cut = tmp_path / "cut.mcap"
    for at in range(1024, min(len(data), 64 * 1024), 1024):
        cut.write_bytes(data[:at])
        out = cli("info", str(cut), check=False)
        assert out.returncode == 1, (at, out.stderr)
        assert "corrupt or truncated MCAP file" in out.stderr and "at byte" in out.stderr, out.stderr


def test_read_bag_and_derive_bag_mirror_the_command_line(tmp_path):
    yaml = REPO / "examples/ros/office_scale.yaml"
    bag = bags.map_to_bag(yaml, tmp_path / "maps", "db3", STAMPS, edit=wall)
    maps = gridlore.read_bag(bag)
    assert [(m.stamp, m.log_time, m.frame_id, m.index) for m in maps] == [(t, t, "map", i + 1) for i, t in enumerate(STAMPS)]
    from_yaml, frame = gridlore.read_map_with_frame(yaml)
    np.testing.assert_array_equal(maps[0].map, from_yaml)
    assert np.allclose(maps[0].frame, frame, rtol=0, atol=1e-9)
    assert not np.array_equal(maps[2].map, from_yaml)

    py_out, cli_out = tmp_path / "py.mcap", tmp_path / "cli.mcap"
    report = gridlore.derive_bag(bag, py_out, every=2)
    cli_report = json.loads(cli("solve", str(bag), "--every", "2", "-o", str(cli_out), "--json").stdout)["messages"]
    without = lambda r: [{k: v for k, v in m.items() if k != "seconds"} for m in r]
    assert without(report) == without(cli_report)
    assert [m["index"] for m in report] == [1, 3]
    assert py_out.read_bytes() == cli_out.read_bytes()
    assert gridlore.bag_topics(bag) == json.loads(cli("info", str(bag), "--json").stdout)["topics"]
    with pytest.raises(gridlore.MapError, match="has no topic"):
        gridlore.read_bag(bag, topic="/nothing")


def register_schema(store, schema):
    """The types of a ros2msg schema (a message and the definitions after it), as rosbags reads them."""
    parts = schema.data.decode().split("=" * 80 + "\n")
    types = get_types_from_msg(parts[0], schema.name)
    for part in parts[1:]:
        name, body = part.split("\n", 1)
        package, msg = name.replace("MSG: ", "").strip().split("/")
        types.update(get_types_from_msg(body, f"{package}/msg/{msg}"))
    store.register(types)


def test_masses_as_foxglove_grids_are_the_derived_masses(tmp_path):
    yaml = REPO / "examples/ros/office_scale.yaml"
    bag = bags.map_to_bag(yaml, tmp_path / "maps", "mcap", STAMPS[:1])
    out = tmp_path / "derived.mcap"
    cli("solve", str(bag), "-o", str(out), "--masses-topic", "/map_masses")
    cli("solve", str(yaml), "-o", str(tmp_path / "derived.npy"))
    masses = np.load(tmp_path / "derived.npy")[::-1]  # bottom row first, as the grid
    with open(out, "rb") as f:
        ((schema, channel, message),) = [m for m in make_reader(f).iter_messages() if m[1].topic == "/map_masses"]
    assert schema.name == "foxglove_msgs/msg/Grid"
    store = get_typestore(Stores.ROS2_HUMBLE)
    register_schema(store, schema)
    grid = store.deserialize_cdr(message.data, schema.name)
    assert (grid.column_count, grid.cell_size.x, grid.frame_id) == (240, 0.05, "map")
    assert [f.name for f in grid.fields] == [
        "occupied_belief", "occupied_plausibility", "empty_belief", "empty_plausibility", "conflict"
    ]
    layers = np.frombuffer(bytes(grid.data), dtype="<f4").reshape(180, 240, 5)
    m_conflict, m_empty, m_occupied, m_unknown = (masses[..., k] for k in range(4))
    for layer, want in enumerate([m_occupied, m_occupied + m_unknown, m_empty, m_empty + m_unknown, m_conflict]):
        assert np.abs(layers[..., layer] - want).max() < 1e-6, layer
