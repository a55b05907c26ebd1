"""Reads the few message types the evaluation needs from a dfg MCAP recording.

Chunks may be uncompressed (`dfg run --record FILE --compression none`) or zstd-compressed (the
default), decompressed with Debian's python3-zstandard; each chunk's CRC is checked.  Not the
`mcap` Python package: Debian 12 does not ship it, and this reader needs only a few record types.
The payloads are XCDR1 little endian, laid out as in schemas/*.idl (dfg's codecs write exactly
those structures).  A file that is not a complete MCAP recording raises ValueError naming it.
"""
import struct
import zlib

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


def scalar(c):
    m = header(c)
    m["value"] = c.f64()
    return m


def relative_pose(c):
    """The pair's poses and the refinement flag (the matches are not decoded)."""
    m = header(c)
    m["first"], m["second"], m["second_prior"] = pose(c), pose(c), pose(c)
    m["refined"] = c.bool()
    m["inliers"] = c.i32()
    return m


DECODERS = {"dfg::msg::RelativePose": relative_pose, "dfg::msg::Pose": pose, "dfg::msg::PointCloud": point_cloud,
            "dfg::msg::Scalar": scalar}


MAGIC = b"\x89MCAP0\r\n"
OP_SCHEMA, OP_CHANNEL, OP_MESSAGE, OP_CHUNK = 0x03, 0x04, 0x05, 0x06


def _records(buf, start, end, where):
    """(opcode, start, end of the record's body) of each record in buf[start:end]."""
    o = start
    while o < end:
        if o + 9 > end:
            raise ValueError(f"{where}: truncated record header at byte {o}")
        op = buf[o]
        (n,) = struct.unpack_from("<Q", buf, o + 1)
        if o + 9 + n > end:
            raise ValueError(f"{where}: record 0x{op:02x} at byte {o} ({n} bytes) runs past the end")
        yield op, o + 9, o + 9 + n
        o += 9 + n


def _str(buf, o):
    (n,) = struct.unpack_from("<I", buf, o)
    return bytes(buf[o + 4:o + 4 + n]).decode(), o + 4 + n


def _chunk_records(buf, a, b, where):
    """A chunk's records, decompressed: (bytes, start, end)."""
    _start, _end, size, crc = struct.unpack_from("<QQQI", buf, a)
    comp, o = _str(buf, a + 28)
    (n,) = struct.unpack_from("<Q", buf, o)
    data = bytes(buf[o + 8:o + 8 + n])
    if len(data) != n or o + 8 + n > b:
        raise ValueError(f"{where}: chunk at byte {a - 9} is truncated")
    if comp == "zstd":
        import zstandard  # Debian's python3-zstandard; only needed for compressed recordings
        try:
            data = zstandard.ZstdDecompressor().decompress(data, max_output_size=size)
        except zstandard.ZstdError as e:
            raise ValueError(f"{where}: chunk at byte {a - 9}: zstd: {e}") from None
    elif comp:
        raise ValueError(f"{where}: chunk at byte {a - 9} uses compression '{comp}' (only zstd and none are read)")
    if len(data) != size:
        raise ValueError(f"{where}: chunk at byte {a - 9}: {len(data)} bytes, the header says {size}")
    if crc and zlib.crc32(data) != crc:
        raise ValueError(f"{where}: chunk at byte {a - 9}: CRC mismatch")
    return data, 0, len(data)


def raw_messages(path):
    """Yields (topic, schema name, log time ns, CDR payload bytes) of every message in file order."""
    with open(path, "rb") as f:
        buf = f.read()
    if buf[:8] != MAGIC or buf[-8:] != MAGIC or len(buf) < 16:
        raise ValueError(path + ": not a complete MCAP file (magic missing at the start or the end)")
    channels, schemas = {}, {}

    def walk(buf, start, end):
        for op, a, b in _records(buf, start, end, path):
            if op == OP_SCHEMA:  # id u16, name, encoding, data
                (sid,) = struct.unpack_from("<H", buf, a)
                name, _ = _str(buf, a + 2)
                schemas[sid] = name
            elif op == OP_CHANNEL:  # id u16, schema id u16, topic, encoding, metadata
                cid, sid = struct.unpack_from("<HH", buf, a)
                topic, _ = _str(buf, a + 4)
                channels[cid] = (topic, schemas.get(sid, ""))
            elif op == OP_MESSAGE:  # channel u16, sequence u32, log time u64, publish time u64, data
                cid, _seq, log_time, _pub = struct.unpack_from("<HIQQ", buf, a)
                if cid not in channels:
                    raise ValueError(f"{path}: message at byte {a - 9} on unknown channel {cid}")
                topic, schema = channels[cid]
                yield topic, schema, log_time, bytes(buf[a + 22:b])
            elif op == OP_CHUNK:
                yield from walk(*_chunk_records(buf, a, b, path))

    try:
        yield from walk(buf, 8, len(buf) - 8)
    except (struct.error, UnicodeDecodeError) as e:
        raise ValueError(f"{path}: malformed record ({e})") from None


def messages(path, topics=None):
    """Yields (topic, log_time_s, decoded message) for the channels of `topics` (None: all with a
    decoder) in file order."""
    for topic, schema, log_time, data in raw_messages(path):
        dec = DECODERS.get(schema)
        if dec and (topics is None or topic in topics):
            try:
                m = dec(Cdr(data))
            except (struct.error, UnicodeDecodeError) as e:
                raise ValueError(f"{path}: a {schema} message on {topic} is malformed ({e})") from None
            yield topic, log_time * 1e-9, m
