"""Independent check of a ferrolink MCAP log with the Python `mcap` + `mcap-ros2-support`
readers (the decoders Foxglove's ecosystem uses).

usage: check_mcap.py LOG.mcap EXPECTED_DIR

A `/tf` channel, if present, must decode as tf2_msgs/msg/TFMessage world -> base_link and
match `tf.csv` (t_ns, x, y, z, roll, pitch, yaw): the quaternion is computed here,
independently of the Rust code. A `/scene` channel must hold one JSON SceneUpdate.

EXPECTED_DIR holds one CSV per channel, named like the topic (`/a/b` -> `a.b.csv`), written
by the Rust test from the values the simulation produced: a `t_ns` column, then one
column per field element (`field` or `field[i]`, where `field` is a dotted path into
nested messages for a subsystem instance's channel, `sum.y`). Every channel of the log must have a
CSV, every message must decode with the ros2 decoder, and every value must equal the
simulation's bit for bit. Exit 0 on success, 1 with a message otherwise.
"""
import csv
import json
import math
import os
import sys

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def main(log_path, expected_dir):
    expected = {}
    for name in os.listdir(expected_dir):
        if name.endswith(".csv"):
            with open(os.path.join(expected_dir, name), newline="") as f:
                rows = list(csv.reader(f))
            expected["/" + name[:-4].replace(".", "/")] = (rows[0], rows[1:])
    seen = {}
    decoders = {}
    factory = DecoderFactory()
    with open(log_path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        topics = {c.topic for c in summary.channels.values()}
        missing = set(expected) - topics
        if missing:
            return fail(f"channels missing from the log: {sorted(missing)}")
        for schema, channel, message in reader.iter_messages():
            i = seen.get(channel.topic, 0)
            seen[channel.topic] = i + 1
            if channel.topic == "/scene":
                scene = json.loads(message.data)
                if schema.name != "foxglove.SceneUpdate" or not scene["entities"][0]["cubes"]:
                    return fail("/scene is not a SceneUpdate with a body")
                continue
            if channel.message_encoding != "cdr" or schema.encoding != "ros2msg":
                return fail(f"{channel.topic}: encoding {channel.message_encoding}/{schema.encoding}")
            if schema.id not in decoders:
                decoders[schema.id] = factory.decoder_for("cdr", schema)
            decoded = decoders[schema.id](message.data)
            header, rows = expected[channel.topic]
            if i >= len(rows):
                return fail(f"{channel.topic}: more messages than the simulation produced")
            row = rows[i]
            if int(row[0]) != message.log_time or message.log_time != message.publish_time:
                return fail(f"{channel.topic}[{i}]: log_time {message.log_time}, expected {row[0]}")
            if channel.topic == "/tf":
                err = check_tf(decoded, [float(v) for v in row[1:]], message.log_time)
                if err:
                    return fail(f"/tf[{i}]: {err}")
                continue
            for col, text in zip(header[1:], row[1:]):
                field, _, idx = col.partition("[")
                value = decoded
                # A subsystem instance's channel nests its blocks: `sum.y`.
                for part in field.split("."):
                    value = getattr(value, part)
                if idx:
                    value = value[int(idx[:-1])]
                want = float(text)
                if not (value == want or (math.isnan(value) and math.isnan(want))):
                    return fail(f"{channel.topic}[{i}].{col}: {value!r} != {want!r}")
    for topic, (_, rows) in expected.items():
        if seen.get(topic, 0) != len(rows):
            return fail(f"{topic}: {seen.get(topic, 0)} messages, expected {len(rows)}")
    n = sum(seen.values())
    print(f"python mcap: {len(seen)} channels, {n} messages decoded, all values equal")
    return 0


def check_tf(msg, want, t_ns):
    """One transform world -> base_link at the given pose; Z-Y-X Euler angles."""
    if len(msg.transforms) != 1:
        return f"{len(msg.transforms)} transforms"
    tr = msg.transforms[0]
    if tr.header.frame_id != "world" or tr.child_frame_id != "base_link":
        return f"frames {tr.header.frame_id} -> {tr.child_frame_id}"
    if tr.header.stamp.sec * 10**9 + tr.header.stamp.nanosec != t_ns:
        return "stamp differs from log_time"
    x, y, z, roll, pitch, yaw = want
    t = tr.transform.translation
    if (t.x, t.y, t.z) != (x, y, z):
        return f"translation {(t.x, t.y, t.z)} != {(x, y, z)}"
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    q = (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)
    r = tr.transform.rotation
    if max(abs(a - b) for a, b in zip((r.x, r.y, r.z, r.w), q)) > 1e-12:
        return f"rotation {(r.x, r.y, r.z, r.w)} != {q}"
    return None


def fail(msg):
    print("python mcap check failed:", msg)
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
