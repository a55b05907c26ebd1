"""Reads the few message types the evaluation needs from an uncompressed dfg MCAP recording.

Why not the `mcap` Python package: no package source beyond Debian is reachable here, and
Debian 12 ships neither `mcap` nor a zstd module for Python 3.11.  Record with
`dfg run ... --record FILE --compression none`.  The payloads are XCDR1 little endian, laid out
as in schemas/*.idl (dfg's codecs write exactly those structures).
"""
import struct


class Cdr:
    """Sequential XCDR1 reader; alignment is relative to the byte after the 4-byte header."""

    def __init__(self, data):
        if data[:2] not in (b"\x00\x01",):
            raise ValueError("not little-endian CDR (encapsulation %r)" % data[:4])
        self.b = memoryview(data)[4:]
        self.o = 0

    def _align(self, n):
        self.o += (-self.o) % n

    def _get(self, fmt, size):
        self._align(size)
        v = struct.unpack_from("<" + fmt, self.b, self.o)[0]
        self.o += size
        return v

    def i64(self): return self._get("q", 8)
    def u64(self): return self._get("Q", 8)
    def u32(self): return self._get("I", 4)
    def i32(self): return self._get("i", 4)
    def f64(self): return self._get("d", 8)
    def f32(self): return self._get("f", 4)

    def bool(self):
        v = self.b[self.o] != 0
        self.o += 1
        return v

    def string(self):
        n = self.u32()
        s = bytes(self.b[self.o:self.o + n - 1]).decode()
        self.o += n
        return s

    def f32s(self, n):
        self._align(4)
        v = struct.unpack_from("<%df" % n, self.b, self.o)
        self.o += 4 * n
        return v

    def f64s(self, n):
        self._align(8)
        v = struct.unpack_from("<%dd" % n, self.b, self.o)
        self.o += 8 * n
        return v


def header(c):
    return {"stamp": c.i64() * 1e-9, "seq": c.u64()}


def pose(c):
    m = header(c)
    m["R"] = c.f64s(9)
    m["t"] = c.f64s(3)
    c.bool()
    c.f64s(36)
    m["frame_id"] = c.string()
    return m


def point_cloud(c):
    m = header(c)
    n = c.u32()
    xyz = c.f32s(3 * n)
    m["points"] = [xyz[3 * i:3 * i + 3] for i in range(n)]
    n = c.u32()
    o = c.f64s(3 * n)
    m["origins"] = [o[3 * i:3 * i + 3] for i in range(n)]
    m["frame_id"] = c.string()
    return m


def relative_pose(c):
    """The pair's poses and the refinement flag (the matches are not decoded)."""
    m = header(c)
    m["first"], m["second"], m["second_prior"] = pose(c), pose(c), pose(c)
    m["refined"] = c.bool()
    m["inliers"] = c.i32()
    return m


DECODERS = {"dfg::msg::RelativePose": relative_pose, "dfg::msg::Pose": pose, "dfg::msg::PointCloud": point_cloud}


def _records(buf, start, end):
    o = start
    while o + 9 <= end:
        op = buf[o]
        (n,) = struct.unpack_from("<Q", buf, o + 1)
        yield op, o + 9, o + 9 + n
        o += 9 + n


def _str(buf, o):
    (n,) = struct.unpack_from("<I", buf, o)
    return bytes(buf[o + 4:o + 4 + n]).decode(), o + 4 + n


def messages(path, topics=None):
    """Yields (topic, log_time_s, decoded message) for the channels of `topics` (None: all with a
    decoder) in file order."""
    with open(path, "rb") as f:
        buf = f.read()
    if buf[:8] != b"\x89MCAP0\r\n":
        raise ValueError(path + ": not an MCAP file")
    channels, schemas = {}, {}

    def walk(start, end):
        for op, a, b in _records(buf, start, end):
            if op == 0x03:  # schema: id u16, name, encoding, data
                (sid,) = struct.unpack_from("<H", buf, a)
                name, _ = _str(buf, a + 2)
                schemas[sid] = name
            elif op == 0x04:  # channel: id u16, schema id u16, topic, encoding, metadata
                cid, sid = struct.unpack_from("<HH", buf, a)
                topic, _ = _str(buf, a + 4)
                channels[cid] = (topic, schemas.get(sid, ""))
            elif op == 0x05:
                cid, _seq, log_time, _pub = struct.unpack_from("<HIQQ", buf, a)
                topic, schema = channels.get(cid, ("", ""))
                dec = DECODERS.get(schema)
                if dec and (topics is None or topic in topics):
                    yield topic, log_time * 1e-9, dec(Cdr(buf[a + 22:b]))
            elif op == 0x06:  # chunk
                comp, o = _str(buf, a + 28)
                if comp:
                    raise ValueError(path + ": compressed chunk (%s); record with --compression none" % comp)
                (n,) = struct.unpack_from("<Q", buf, o)
                yield from walk(o + 8, o + 8 + n)

    yield from walk(8, len(buf) - 8)
