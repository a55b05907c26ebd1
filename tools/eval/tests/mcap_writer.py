"""A minimal MCAP writer for the tests: a header, schemas and channels, messages in one chunk
(uncompressed or zstd) or outside any chunk, a footer.  Only what mcap_lite.py reads, laid out
as the MCAP specification and framework/record/src/mcap.cpp write it."""
import struct
import zlib

MAGIC = b"\x89MCAP0\r\n"


def _str(s):
    b = s.encode()
    return struct.pack("<I", len(b)) + b


def record(op, body):
    return struct.pack("<BQ", op, len(body)) + body


def schema(sid, name):
    return record(0x03, struct.pack("<H", sid) + _str(name) + _str("omgidl") + struct.pack("<I", 0))


def channel(cid, sid, topic):
    return record(0x04, struct.pack("<HH", cid, sid) + _str(topic) + _str("cdr") + struct.pack("<I", 0))


def message(cid, seq, log_time_ns, payload):
    return record(0x05, struct.pack("<HIQQ", cid, seq, log_time_ns, log_time_ns) + payload)


def chunk(records, compression="", crc=None, size=None):
    """A chunk record around `records` (bytes); crc/size override the header's (to test checks)."""
    data = records
    if compression == "zstd":
        import zstandard
        data = zstandard.ZstdCompressor().compress(records)
    elif compression:
        data = records  # an unsupported compression name: the reader must refuse it
    body = struct.pack("<QQQI", 0, 0, len(records) if size is None else size,
                       zlib.crc32(records) if crc is None else crc)
    body += _str(compression) + struct.pack("<Q", len(data)) + data
    return record(0x06, body)


def file(*records):
    header = record(0x01, _str("") + _str("test"))
    footer = record(0x02, struct.pack("<QQI", 0, 0, 0))
    return MAGIC + header + b"".join(records) + footer + MAGIC


class Cdr:
    """XCDR1 little-endian writer (alignment relative to the byte after the 4-byte header)."""

    def __init__(self):
        self.b = bytearray()

    def _align(self, n):
        self.b += b"\0" * ((-len(self.b)) % n)

    def put(self, fmt, *v):
        self._align(struct.calcsize("<" + fmt[-1]))
        self.b += struct.pack("<" + fmt, *v)
        return self

    def boolean(self, v):
        self.b += b"\1" if v else b"\0"
        return self

    def string(self, s):
        self.put("I", len(s) + 1)
        self.b += s.encode() + b"\0"
        return self

    def bytes(self):
        return b"\x00\x01\x00\x00" + bytes(self.b)


def pose(c, stamp_ns, seq, R, t, frame="world"):
    c.put("q", stamp_ns).put("Q", seq).put("9d", *R).put("3d", *t).boolean(False).put("36d", *([0.0] * 36))
    return c.string(frame)


def pose_payload(stamp_ns, seq, R, t, frame="world"):
    return pose(Cdr(), stamp_ns, seq, R, t, frame).bytes()


def scalar_payload(stamp_ns, seq, value):
    return Cdr().put("q", stamp_ns).put("Q", seq).put("d", value).bytes()
