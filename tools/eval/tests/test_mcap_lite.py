"""mcap_lite: uncompressed and zstd chunks, real dfg recordings, and bad files."""
import os
import struct

import pytest

import mcap_lite
import mcap_writer as w
from conftest import DATA

R = (0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)
T = (1.5, -2.25, 3.0)


def poses_file(tmp_path, compression, name="p.mcap"):
    records = w.schema(1, "dfg::msg::Pose") + w.channel(1, 1, "pose/pose")
    records += b"".join(w.message(1, k, 1000 + k, w.pose_payload(5_000_000_000 + k, k, R, T, "f%d" % k))
                        for k in range(3))
    path = tmp_path / name
    path.write_bytes(w.file(w.chunk(records, compression)))
    return str(path)


@pytest.mark.parametrize("compression", ["", "zstd"])
def test_decodes_poses_from_a_chunk(tmp_path, compression):
    got = list(mcap_lite.messages(poses_file(tmp_path, compression)))
    assert [t for t, _, _ in got] == ["pose/pose"] * 3
    assert [lt for _, lt, _ in got] == pytest.approx([1000e-9, 1001e-9, 1002e-9])
    for k, (_, _, m) in enumerate(got):
        assert m["R"] == R and m["t"] == T and m["frame_id"] == "f%d" % k
        assert m["stamp"] == pytest.approx(5.0 + k * 1e-9) and m["seq"] == k


def test_messages_outside_chunks_and_topic_filter(tmp_path):
    data = w.file(w.schema(1, "dfg::msg::Scalar"), w.channel(1, 1, "a/out"), w.channel(2, 1, "b/out"),
                  w.message(1, 0, 10, w.scalar_payload(10, 0, 2.5)), w.message(2, 0, 11, w.scalar_payload(11, 0, -1.0)))
    path = tmp_path / "s.mcap"
    path.write_bytes(data)
    assert [(t, m["value"]) for t, _, m in mcap_lite.messages(str(path))] == [("a/out", 2.5), ("b/out", -1.0)]
    assert [t for t, _, _ in mcap_lite.messages(str(path), topics={"b/out"})] == ["b/out"]


def test_refuses_bad_files(tmp_path):
    good = open(poses_file(tmp_path, "zstd"), "rb").read()
    cases = {
        "not_mcap": b"hello, not an mcap file at all",
        "truncated": good[:len(good) // 2],
        "tail_cut": good[:-30] + w.MAGIC,  # the last records run past the end
    }
    records = w.schema(1, "dfg::msg::Pose") + w.channel(1, 1, "p") + w.message(1, 0, 1, w.pose_payload(1, 0, R, T))
    cases["crc"] = w.file(w.chunk(records, "", crc=12345))
    cases["size"] = w.file(w.chunk(records, "", size=len(records) + 1))
    cases["lz4"] = w.file(w.chunk(records, "lz4"))
    cases["zstd_garbage"] = w.file(w.chunk(records, "zstd")).replace(b"(\xb5/\xfd", b"XXXX")
    cases["short_payload"] = w.file(w.schema(1, "dfg::msg::Pose"), w.channel(1, 1, "p"),
                                    w.message(1, 0, 1, b"\x00\x01\x00\x00" + b"\0" * 12))
    cases["unknown_channel"] = w.file(w.message(7, 0, 1, b""))
    for name, data in cases.items():
        path = tmp_path / f"{name}.mcap"
        path.write_bytes(data)
        with pytest.raises(ValueError, match=str(path)):
            list(mcap_lite.messages(str(path)))


def chunk_compressions(path):
    """The compression field of every chunk record at the top level of the file."""
    buf = open(path, "rb").read()
    return [mcap_lite._str(buf, a + 28)[0] for op, a, _ in mcap_lite._records(buf, 8, len(buf) - 8, path)
            if op == mcap_lite.OP_CHUNK]


def check_demo_recording(path):
    """graphs/examples/demo.yaml: the counter's 50 values 0..49, in order."""
    msgs = [(t, m) for t, _, m in mcap_lite.messages(path)]
    values = [m["value"] for t, m in msgs if t == "counter/out"]
    assert values == [float(k) for k in range(50)]
    doubled = sorted(m["value"] for t, m in msgs if t == "double/out")
    assert doubled == [2.0 * k for k in range(50)]


def test_committed_zstd_recording_of_the_demo():
    # recorded with: dfg run graphs/examples/demo.yaml --record demo_zstd.mcap (zstd by default)
    path = os.path.join(DATA, "demo_zstd.mcap")
    assert chunk_compressions(path) and set(chunk_compressions(path)) == {"zstd"}
    check_demo_recording(path)


def test_fresh_recordings_zstd_and_none_hold_the_same_messages(dfg, tmp_path):
    z, n = str(tmp_path / "z.mcap"), str(tmp_path / "n.mcap")
    dfg("run", "graphs/examples/demo.yaml", "--quiet", "--record", z)
    dfg("run", "graphs/examples/demo.yaml", "--quiet", "--record", n, "--compression", "none")
    assert set(chunk_compressions(z)) == {"zstd"} and set(chunk_compressions(n)) == {""}
    check_demo_recording(z)
    check_demo_recording(n)
    strip = lambda path: sorted((t, s, struct.unpack_from("<d", d, 20)[0]) for t, s, _, d in  # noqa: E731
                                mcap_lite.raw_messages(path) if t == "counter/out")
    assert strip(z) == strip(n)
