"""The part of OMG IDL 4 that schemas/*.idl use, and XCDR1 (little endian, @final structs)
decoding and encoding driven by it.

dfg's wire and recording format is defined once, in schemas/*.idl: Cyclone's idlc compiles the
files for DDS, the recorder embeds them as each MCAP channel's schema (flattened, the includes
inlined), and this module reads the bytes by them, so that the Python side is not a fourth
definition of the messages (test/record/python_idl_test.py checks every type against the C++
codecs). Not a general IDL compiler: modules, structs, the primitive types, string, sequence<T>
(bounded or not) and fixed arrays; annotations are skipped (every dfg type is @final), and the
preprocessor lines (#include, guards) are ignored: load() parses every file of a folder, and a
recording's schema text has its includes inlined already. Why not a library: Debian 12 ships
no IDL parser for Python, and Foxglove's (@foxglove/omgidl-parser) is JavaScript.

    s = omgidl.load("schemas")              # or omgidl.parse(text)
    value = s.decode("dfg::msg::Pose", payload)   # nested dicts; raises ValueError on bad bytes
    payload == s.encode("dfg::msg::Pose", value)
"""
import math
import os
import re
import struct

# name -> struct format code (little endian, XCDR1: each primitive aligned to its size)
PRIMITIVES = {
    "boolean": "?", "octet": "B", "char": "b", "int8": "b", "uint8": "B", "int16": "h", "uint16": "H",
    "short": "h", "int32": "i", "uint32": "I", "long": "i", "int64": "q", "uint64": "Q", "float": "f",
    "double": "d",
}
_TOKEN = re.compile(r"\s*(?:(@\w+(?:\([^)]*\))?)|([A-Za-z_][\w]*(?:::[A-Za-z_]\w*)*)|(\d+)|(.))", re.S)


class IdlError(ValueError):
    """A schema text this module cannot read, with where."""


class Schema:
    """The structs of one or more IDL texts, by qualified name ("dfg::msg::Pose"); each is a list
    of (member name, type), a type being ("prim", code), ("string",), ("seq", type, bound),
    ("array", type, length) or ("struct", qualified name)."""

    def __init__(self):
        self.structs = {}

    # ---- parsing
    def parse(self, text, where="<idl>"):
        text = re.sub(r"//[^\n]*|/\*.*?\*/", " ", text, flags=re.S)
        text = "\n".join(line for line in text.split("\n") if not line.lstrip().startswith("#"))
        toks = [t for t in (next(g for g in m.groups() if g is not None) for m in _TOKEN.finditer(text)
                            if m.group(0).strip()) if not t.startswith("@")]
        self._toks, self._i, self._where = toks, 0, where
        self._definitions([], end=None)
        return self

    def _peek(self):
        return self._toks[self._i] if self._i < len(self._toks) else None

    def _take(self, want=None):
        t = self._peek()
        if t is None or (want is not None and t != want):
            raise IdlError(f"{self._where}: expected {want or 'more'}, found {t!r} (token {self._i})")
        self._i += 1
        return t

    def _definitions(self, scope, end):
        while self._peek() != end:
            kind = self._take()
            if kind == "module":
                name = self._take()
                self._take("{")
                self._definitions(scope + [name], "}")
                self._take("}")
            elif kind == "struct":
                name = self._take()
                if self._peek() == ";":  # forward declaration
                    self._take(";")
                    continue
                self._take("{")
                members = []
                while self._peek() != "}":
                    t = self._type(scope)
                    while True:
                        member = self._take()
                        mt = t
                        while self._peek() == "[":
                            self._take("[")
                            n = int(self._take())
                            self._take("]")
                            mt = ("array", mt, n)
                        members.append((member, mt))
                        if self._peek() != ",":
                            break
                        self._take(",")
                    self._take(";")
                self._take("}")
                self.structs["::".join(scope + [name])] = members
            else:
                raise IdlError(f"{self._where}: '{kind}' is not supported here (modules and structs only)")
            self._take(";")

    def _type(self, scope):
        t = self._take()
        if t == "sequence":
            self._take("<")
            elem = self._type(scope)
            bound = 0
            if self._peek() == ",":
                self._take(",")
                bound = int(self._take())
            self._take(">")
            return ("seq", elem, bound)
        if t == "string":
            if self._peek() == "<":
                self._take("<")
                self._take()
                self._take(">")
            return ("string",)
        if t == "unsigned":
            t = "u" + {"short": "int16", "long": "int32"}[self._take()]
        if t in PRIMITIVES:
            return ("prim", PRIMITIVES[t])
        for k in range(len(scope), -1, -1):  # innermost scope first, as IDL resolves names
            q = "::".join(scope[:k] + [t])
            if q in self.structs:
                return ("struct", q)
        raise IdlError(f"{self._where}: unknown type '{t}' in module {'::'.join(scope) or '(global)'}")

    # ---- decoding
    def decode(self, name, payload):
        """The value of struct `name` in an XCDR1 payload (with its 4-byte encapsulation header);
        every byte must be used, else ValueError (the IDL and the bytes disagree)."""
        if name not in self.structs:
            raise KeyError(f"no struct '{name}' in the schema (it has {len(self.structs)})")
        if len(payload) < 4 or payload[:2] != b"\x00\x01":
            raise ValueError(f"{name}: not little-endian XCDR1 (encapsulation {bytes(payload[:4])!r})")
        r = _Reader(memoryview(payload)[4:], self)
        try:
            v = r.struct(name)
        except (struct.error, IndexError, UnicodeDecodeError) as e:
            raise ValueError(f"{name}: truncated or malformed at byte {r.o + 4} ({e})") from None
        if len(payload) - 4 - r.o > 3 or any(payload[4 + r.o:]):  # only padding may follow
            raise ValueError(f"{name}: {len(payload) - 4 - r.o} bytes left after the struct")
        return v

    def encode(self, name, value):
        w = _Writer(self)
        w.struct(name, value)
        return b"\x00\x01\x00\x00" + bytes(w.b)

    def packed(self, name):
        """The struct format of `name` when its elements lie back to back with no padding (every
        member a primitive or fixed array of the same size), else None: sequences of such structs
        (points, keypoints, matches) are read in one call."""
        codes = ""
        for _, t in self.structs[name]:
            n = 1
            while t[0] == "array":
                n *= t[2]
                t = t[1]
            if t[0] != "prim" or t[1] == "?":
                return None
            codes += t[1] * n
        sizes = {struct.calcsize(c) for c in codes}
        return codes if len(sizes) == 1 else None


def _size(code):
    return struct.calcsize(code)


class _Reader:
    def __init__(self, b, schema):
        self.b, self.o, self.s = b, 0, schema

    def align(self, n):
        self.o += (-self.o) % min(n, 8)

    def value(self, t):
        k = t[0]
        if k == "prim":
            n = _size(t[1])
            self.align(n)
            (v,) = struct.unpack_from("<" + t[1], self.b, self.o)
            self.o += n
            return v
        if k == "string":
            n = self.value(("prim", "I"))
            if n == 0 or self.b[self.o + n - 1] != 0:
                raise ValueError(f"string at byte {self.o} is not NUL-terminated")
            v = bytes(self.b[self.o:self.o + n - 1]).decode()
            self.o += n
            return v
        if k == "seq":
            n = self.value(("prim", "I"))
            if t[2] and n > t[2]:
                raise ValueError(f"sequence of {n} over its bound {t[2]}")
            return self.many(t[1], n)
        if k == "array":
            return self.many(t[1], t[2])
        return self.struct(t[1])

    def many(self, t, n):
        if n > len(self.b):  # no element is smaller than a byte
            raise ValueError(f"{n} elements announced in {len(self.b)} bytes")
        if t[0] == "prim":
            if t[1] == "B":
                v = bytes(self.b[self.o:self.o + n])
                if len(v) != n:
                    raise ValueError("octets run past the end")
                self.o += n
                return v
            size = _size(t[1])
            if n:
                self.align(size)
            v = struct.unpack_from("<%d%s" % (n, t[1]), self.b, self.o)
            self.o += n * size
            return v
        if t[0] == "struct":
            codes = self.s.packed(t[1])
            if codes is not None and n:
                names = [m for m, _ in self.s.structs[t[1]]]
                if all(mt[0] == "prim" for _, mt in self.s.structs[t[1]]):
                    self.align(_size(codes[0]))
                    size = struct.calcsize("<" + codes)
                    raw = self.b[self.o:self.o + n * size]
                    if len(raw) != n * size:
                        raise ValueError("a sequence of structs runs past the end")
                    self.o += n * size
                    return [dict(zip(names, e)) for e in struct.iter_unpack("<" + codes, raw)]
        return [self.value(t) for _ in range(n)]

    def struct(self, name):
        return {m: self.value(t) for m, t in self.s.structs[name]}


class _Writer:
    def __init__(self, schema):
        self.b, self.s = bytearray(), schema

    def align(self, n):
        self.b += b"\0" * ((-len(self.b)) % min(n, 8))

    def value(self, t, v):
        k = t[0]
        if k == "prim":
            self.align(_size(t[1]))
            self.b += struct.pack("<" + t[1], v)
        elif k == "string":
            raw = v.encode()
            self.value(("prim", "I"), len(raw) + 1)
            self.b += raw + b"\0"
        elif k == "seq":
            self.value(("prim", "I"), len(v))
            self.many(t[1], v)
        elif k == "array":
            if len(v) != t[2]:
                raise ValueError(f"array of {t[2]} given {len(v)} elements")
            self.many(t[1], v)
        else:
            self.struct(t[1], v)

    def many(self, t, vs):
        if t[0] == "prim" and t[1] == "B":
            self.b += bytes(vs)
        elif t[0] == "prim":
            if len(vs):
                self.align(_size(t[1]))
            self.b += struct.pack("<%d%s" % (len(vs), t[1]), *vs)
        else:
            for v in vs:
                self.value(t, v)

    def struct(self, name, v):
        for m, t in self.s.structs[name]:
            self.value(t, v[m])


def parse(text, where="<idl>"):
    return Schema().parse(text, where)


def load(folder):
    """Every *.idl of a folder (schemas/), in dependency order: a file is parsed once the files it
    includes are."""
    texts = {f: open(os.path.join(folder, f)).read() for f in sorted(os.listdir(folder)) if f.endswith(".idl")}
    s, done = Schema(), set()

    def visit(f, stack):
        if f in done:
            return
        if f in stack:
            raise IdlError(f"{folder}: include cycle through {f}")
        for inc in re.findall(r'#include\s+"([^"]+)"', texts[f]):
            if inc not in texts:
                raise IdlError(f"{folder}/{f}: includes '{inc}', which is not in the folder")
            visit(inc, stack | {f})
        s.parse(texts[f], os.path.join(folder, f))
        done.add(f)

    for f in texts:
        visit(f, frozenset())
    return s


def close(a, b, rel=0.0):
    """Deep equality of two decoded values (floats within rel; NaN equals NaN)."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(close(a[k], b[k], rel) for k in a)
    if isinstance(a, (list, tuple)):
        return isinstance(b, (list, tuple)) and len(a) == len(b) and all(close(x, y, rel) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, (int, float)):
        return (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=rel, abs_tol=0.0 if rel == 0 else 1e-12)
    return a == b
