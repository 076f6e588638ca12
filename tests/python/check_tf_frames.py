"""Decodes the /tf and /scene channels of an MCAP log with the Python readers
(`pip install mcap mcap-ros2-support`), independently of the Rust code, and checks that
every /tf message holds the expected number of transforms, one per distinct child frame,
all with the message's time stamp and finite, unit-quaternion poses, and that /scene
draws a body in each of those frames.

Usage: check_tf_frames.py LOG.mcap N
Prints `N frames in M /tf messages` and exits 0, or prints the failure and exits 1.
"""

import json
import math
import sys

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def main(path, n):
    frames = None
    messages = 0
    scene_frames = None
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, message, decoded in reader.iter_decoded_messages(topics=["/tf"]):
            messages += 1
            names = [tr.child_frame_id for tr in decoded.transforms]
            if len(names) != n or len(set(names)) != n:
                return fail(f"/tf at {message.log_time} ns: {len(names)} transforms, {len(set(names))} distinct, expected {n}")
            if frames is None:
                frames = names
            elif names != frames:
                return fail(f"/tf at {message.log_time} ns: the frames changed")
            for tr in decoded.transforms:
                stamp = tr.header.stamp.sec * 10**9 + tr.header.stamp.nanosec
                if stamp != message.log_time:
                    return fail(f"{tr.child_frame_id}: stamp {stamp} != log time {message.log_time}")
                t, r = tr.transform.translation, tr.transform.rotation
                if not all(math.isfinite(v) for v in (t.x, t.y, t.z)):
                    return fail(f"{tr.child_frame_id}: translation not finite")
                if abs(r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w - 1) > 1e-9:
                    return fail(f"{tr.child_frame_id}: rotation is not a unit quaternion")
    with open(path, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(topics=["/scene"]):
            scene = json.loads(message.data)
            scene_frames = [e["frame_id"] for e in scene["entities"] if e["cubes"]]
    if messages == 0:
        return fail("no /tf message")
    if scene_frames != frames:
        return fail(f"/scene draws {scene_frames}, /tf has {frames}")
    print(f"python mcap: {n} frames in {messages} /tf messages, /scene draws each; first {frames[0]}, last {frames[-1]}")
    return 0


def fail(msg):
    print("python /tf check failed:", msg)
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], int(sys.argv[2])))
