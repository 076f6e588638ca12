"""Independent check of a ferrolink MCAP log with the Python `mcap` + `mcap-ros2-support`
readers (the decoders Foxglove's ecosystem uses).

usage: check_mcap.py LOG.mcap EXPECTED_DIR

EXPECTED_DIR holds one CSV per channel, named like the topic (`/a/b` -> `a.b.csv`), written
by the Rust test from the values the simulation produced: a `t_ns` column, then one
column per field element (`field` or `field[i]`). Every channel of the log must have a
CSV, every message must decode with the ros2 decoder, and every value must equal the
simulation's bit for bit. Exit 0 on success, 1 with a message otherwise.
"""
import csv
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
    with open(log_path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        topics = {c.topic for c in summary.channels.values()}
        missing = set(expected) - topics
        if missing:
            return fail(f"channels missing from the log: {sorted(missing)}")
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            if channel.message_encoding != "cdr" or schema.encoding != "ros2msg":
                return fail(f"{channel.topic}: encoding {channel.message_encoding}/{schema.encoding}")
            header, rows = expected[channel.topic]
            i = seen.get(channel.topic, 0)
            seen[channel.topic] = i + 1
            if i >= len(rows):
                return fail(f"{channel.topic}: more messages than the simulation produced")
            row = rows[i]
            if int(row[0]) != message.log_time or message.log_time != message.publish_time:
                return fail(f"{channel.topic}[{i}]: log_time {message.log_time}, expected {row[0]}")
            for col, text in zip(header[1:], row[1:]):
                field, _, idx = col.partition("[")
                value = getattr(decoded, field)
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


def fail(msg):
    print("python mcap check failed:", msg)
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
