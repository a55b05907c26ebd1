#!/usr/bin/env python3
"""The Python reader of recordings (tools/eval/omgidl.py, mcap_lite.py) against the C++ codecs.

  python_idl_test.py EVERY_TYPE_WRITER SAMPLE_WRITER SOURCE_DIR WORK_DIR

1. record_every_type_writer writes three samples of every message type, through its native
   codec and its ROS 2 codec, as `dfg record` does. Each message is read by the IDL alone, once
   from the schema text in the file and once from SOURCE_DIR/schemas: both must read the same
   value, use every byte, and give the same bytes back when encoded again; its header holds the
   stamp and sequence number the writer put there.
2. record_sample_writer's messages (the Foxglove interop test's) read by mcap_lite.messages()
   hold the values its JSON names.
Exits non-zero naming every mismatch.
"""
import importlib.util
import json
import os
import subprocess
import sys

every_writer, sample_writer, source, work = sys.argv[1:5]
if not importlib.util.find_spec("zstandard"):
    sys.path.append("/usr/lib/python3/dist-packages")  # Debian's python3-zstandard under another python3
sys.path.insert(0, os.path.join(source, "tools", "eval"))
import mcap_lite  # noqa: E402
import omgidl  # noqa: E402

os.makedirs(work, exist_ok=True)
errors = []


def check(ok, what):
    if not ok:
        errors.append(what)


# ---- 1. every type, by the IDL alone
path, meta = os.path.join(work, "every.mcap"), os.path.join(work, "every.json")
subprocess.run([every_writer, path, meta], check=True)
expected = json.load(open(meta))
repo = omgidl.load(os.path.join(source, "schemas"))
texts = mcap_lite.schema_texts(path)
by_file = {name: omgidl.parse(text, name) for name, (enc, text) in texts.items() if enc == "omgidl"}
seen = {}
for topic, schema, _, data in mcap_lite.raw_messages(path):
    k = seen.get(topic, 0)
    seen[topic] = k + 1
    want = expected[topic]["messages"][k]
    where = f"{topic} #{k} ({schema})"
    check(schema == expected[topic]["schema"], f"{where}: schema, expected {expected[topic]['schema']}")
    try:
        a = by_file[schema].decode(schema, data)
        b = repo.decode(schema, data)
    except (KeyError, ValueError) as e:
        check(False, f"{where}: {e}")
        continue
    check(omgidl.close(a, b), f"{where}: the file's schema and schemas/ read different values")
    again = repo.encode(schema, b)
    check(len(data) - len(again) in (0, 1, 2, 3) and data.startswith(again) and not any(data[len(again):]),
          f"{where}: encoded again, {len(again)} bytes differ from the {len(data)} written")
    h = b.get("header")
    if h is not None and "seq" in h:  # dfg's Header
        check((h["stamp"], h["seq"]) == (want["stamp"], want["seq"]),
              f"{where}: header {h}, written stamp {want['stamp']} seq {want['seq']}")
    elif h is not None:  # std_msgs/Header: builtin_interfaces/Time
        ns = h["stamp"]["sec"] * 1_000_000_000 + h["stamp"]["nanosec"]
        check(ns == want["stamp"], f"{where}: ROS 2 header stamp {ns} ns, written {want['stamp']}")
for topic, t in expected.items():
    check(seen.get(topic, 0) == len(t["messages"]), f"{topic}: {seen.get(topic, 0)} messages read, "
          f"{len(t['messages'])} written")
native = [t for t in expected if not t.endswith("/ros2")]
check(len(native) >= 17, f"only {len(native)} native types written")

# ---- 2. the sample writer's values through mcap_lite
path, meta = os.path.join(work, "sample.mcap"), os.path.join(work, "sample.json")
subprocess.run([sample_writer, path, meta, "zstd"], check=True)
expected = json.load(open(meta))
got = {}
for topic, _, m in mcap_lite.messages(path):
    got.setdefault(topic, []).append(m)
for topic, t in expected.items():
    ms = got.get(topic, [])
    check(len(ms) == len(t["messages"]), f"{topic}: {len(ms)} messages, {len(t['messages'])} written")
    for k, (m, w) in enumerate(zip(ms, t["messages"])):
        where = f"{topic} #{k}"
        check(abs(m["stamp"] - w["stamp"] * 1e-9) < 1e-12 and m["seq"] == w["seq"], f"{where}: stamp/seq")
        if topic == "src/scalar":
            check(m["value"] == w["value"], f"{where}: value {m['value']}")
        elif topic == "src/image":
            check((m["width"], m["height"], m["step"], m["encoding"], m["frame_id"]) ==
                  (w["width"], w["height"], w["step"], w["encoding"], w["frame_id"]), f"{where}: geometry")
            check(len(m["data"]) == w["data_size"] and sum(m["data"]) == w["data_sum"], f"{where}: pixels")
            check(m["camera"]["fx"] == w["fx"] and m["camera"]["k1"] == w["k1"], f"{where}: camera")
        elif topic == "src/pose":
            check(omgidl.close(list(m["R"]), w["R"]) and omgidl.close(list(m["t"]), w["t"], 1e-9), f"{where}: R, t")
            check(m["has_covariance"] == w["has_covariance"] and m["covariance"][0] == w["cov0"] and
                  m["covariance"][35] == w["cov35"] and m["frame_id"] == w["frame_id"], f"{where}: covariance")
        elif topic == "src/cmd":
            check(omgidl.close([m["vx"], m["vy"], m["vz"], m["yaw_rate"]], [w["vx"], w["vy"], w["vz"], w["yaw_rate"]],
                               1e-9) and m["hover"] == w["hover"] and m["action"] == w["action"], f"{where}: command")
        elif topic == "src/cloud":
            check(omgidl.close([list(p) for p in m["points"]], w["points"], 1e-9) and
                  omgidl.close([list(p) for p in m["origins"]], w["origins"]) and
                  list(m["origin_index"]) == w["origin_index"] and
                  omgidl.close(list(m["range_sigmas"]), w["range_sigmas"]), f"{where}: points")
        elif topic == "src/imu":
            check(omgidl.close(list(m["gyro"]), w["gyro"], 1e-9) and omgidl.close(list(m["accel"]), w["accel"]),
                  f"{where}: gyro, accel")
        else:
            check(False, f"{topic}: not checked here (add its fields)")

for e in errors:
    print("FAIL:", e)
print(f"{sum(seen.values())} messages of {len(seen)} channels read by the IDL; "
      f"{sum(len(v) for v in got.values())} sample values checked; {len(errors)} failures")
sys.exit(1 if errors else 0)
