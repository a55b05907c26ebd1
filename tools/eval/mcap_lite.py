"""Reads dfg MCAP recordings: every message decoded by the IDL of its schema.

Chunks may be uncompressed (`dfg run --record FILE --compression none`) or zstd-compressed (the
default), decompressed with Debian's python3-zstandard; each chunk's CRC is checked.  Not the
`mcap` Python package: Debian 12 does not ship it, and this reader needs only a few record types.
The payloads are XCDR1 little endian, laid out as the IDL says (omgidl.py reads them by it): the
schema text the recording carries (dfg embeds schemas/*.idl, includes inlined), or, for a
schema record without text, the repository's schemas/ folder.  A file that is not a complete
MCAP recording raises ValueError naming it.

messages() gives each message as omgidl decodes it, with dfg's conventions made flat for the
evaluation tools: the Header's stamp (in seconds) and seq at the top, a Transform's R and t at
the top (Pose), and x, y, z structs (Point3f, Vec3) as tuples.
"""
import os
import struct
import zlib

import omgidl

SCHEMAS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "schemas")


def flat(v):
    """dfg's conventions made flat (see the module's text), recursively."""
    if isinstance(v, list):
        return [flat(x) for x in v]
    if not isinstance(v, dict):
        return v
    if v.keys() == {"x", "y", "z"}:
        return (v["x"], v["y"], v["z"])
    out = {}
    for k, x in v.items():
        if k == "header" and isinstance(x, dict) and x.keys() == {"stamp", "seq"}:
            out["stamp"], out["seq"] = x["stamp"] * 1e-9, x["seq"]
        elif k == "T" and isinstance(x, dict) and x.keys() == {"R", "t"}:
            out["R"], out["t"] = x["R"], x["t"]
        else:
            out[k] = flat(x)
    return out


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


def _walk(path):
    """Yields ("schema", name, encoding, text) and ("message", topic, schema name, log time ns,
    payload) in file order."""
    with open(path, "rb") as f:
        buf = f.read()
    if buf[:8] != MAGIC or buf[-8:] != MAGIC or len(buf) < 16:
        raise ValueError(path + ": not a complete MCAP file (magic missing at the start or the end)")
    channels, schemas = {}, {}

    def walk(buf, start, end):
        for op, a, b in _records(buf, start, end, path):
            if op == OP_SCHEMA:  # id u16, name, encoding, data
                (sid,) = struct.unpack_from("<H", buf, a)
                name, o = _str(buf, a + 2)
                encoding, o = _str(buf, o)
                (n,) = struct.unpack_from("<I", buf, o)
                schemas[sid] = name
                yield "schema", name, encoding, bytes(buf[o + 4:o + 4 + n]).decode()
            elif op == OP_CHANNEL:  # id u16, schema id u16, topic, encoding, metadata
                cid, sid = struct.unpack_from("<HH", buf, a)
                topic, _ = _str(buf, a + 4)
                channels[cid] = (topic, schemas.get(sid, ""))
            elif op == OP_MESSAGE:  # channel u16, sequence u32, log time u64, publish time u64, data
                cid, _seq, log_time, _pub = struct.unpack_from("<HIQQ", buf, a)
                if cid not in channels:
                    raise ValueError(f"{path}: message at byte {a - 9} on unknown channel {cid}")
                topic, schema = channels[cid]
                yield "message", topic, schema, log_time, bytes(buf[a + 22:b])
            elif op == OP_CHUNK:
                yield from walk(*_chunk_records(buf, a, b, path))

    try:
        yield from walk(buf, 8, len(buf) - 8)
    except (struct.error, UnicodeDecodeError) as e:
        raise ValueError(f"{path}: malformed record ({e})") from None


def raw_messages(path):
    """Yields (topic, schema name, log time ns, CDR payload bytes) of every message in file order."""
    for r in _walk(path):
        if r[0] == "message":
            yield r[1:]


def schema_texts(path):
    """{schema name: (encoding, text)} of a recording ("" text: the writer gave none)."""
    return {r[1]: (r[2], r[3]) for r in _walk(path) if r[0] == "schema"}


def messages(path, topics=None, schemas_dir=SCHEMAS):
    """Yields (topic, log_time_s, decoded message, made flat) for the channels of `topics` (None:
    all) in file order.  A message whose schema neither the file nor `schemas_dir` defines is
    left out; one whose bytes disagree with its IDL raises ValueError naming the file."""
    by_text, repo = {}, None
    for r in _walk(path):
        if r[0] == "schema":
            _, name, encoding, text = r
            if encoding == "omgidl" and text:
                try:
                    by_text[name] = omgidl.parse(text, f"{path}: schema {name}")
                except omgidl.IdlError as e:
                    raise ValueError(str(e)) from None
            continue
        _, topic, schema, log_time, data = r
        if topics is not None and topic not in topics:
            continue
        idl = by_text.get(schema)
        if idl is None:
            repo = repo or omgidl.load(schemas_dir)
            idl = repo
        if schema not in idl.structs:
            continue
        try:
            m = idl.decode(schema, data)
        except ValueError as e:
            raise ValueError(f"{path}: a {schema} message on {topic} is malformed ({e})") from None
        yield topic, log_time * 1e-9, flat(m)
