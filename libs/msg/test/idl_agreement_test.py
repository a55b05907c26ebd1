#!/usr/bin/env python3
"""The C++ messages (libs/msg/include/dfg_msg/*.hpp) against their IDL (schemas/dfg_*.idl), member
by member: the same names, in the same order, with types that encode the same way.

The other paths are tested elsewhere: C++ -> codec -> C -> codec -> C++ by test_dds_codec's round
trips, the codec's bytes against the IDL by record_python_idl (which also reads every type in
Python by the IDL alone). What none of those sees is a member added to a C++ struct and to
neither the IDL nor the codec (no sample sets it, so every round trip passes) or an IDL member
the C++ side lacks; this test does, for every message. Fails naming the struct and the member.

Rules, the deliberate differences between the two (dfg_common.idl and the headers say why):
  - a struct deriving from dfg::Message starts with `Header header` in the IDL (stamp, seq);
  - enums (all `: std::uint8_t`) travel as `octet`;
  - `std::shared_ptr<const T>` is `sequence<T, 1>` (the pointee inline, or nothing);
  - a Vec3 may be `double name[3]` (Cyclone 0.10.2 garbles some nested fixed-size structs);
  - a member of a struct type nested in the message (MapQueryResult::Volume) is flattened into
    `name_member` entries.

The headers are read by a small parser of the subset they use (structs, enums, members with
initializers, inline functions, which are skipped); a header it cannot read fails the test.

    idl_agreement_test.py MSG_INCLUDE_DIR SCHEMAS_DIR OMGIDL_DIR
"""
import os
import re
import sys

PRIMS = {"double": "d", "float": "f", "bool": "?", "int": "i", "std::int32_t": "i", "std::uint32_t": "I",
         "std::int64_t": "q", "Nanos": "q", "std::uint64_t": "Q", "std::uint8_t": "B", "std::int8_t": "b",
         "std::int16_t": "h", "std::uint16_t": "H"}


class CppStruct:
    def __init__(self, name, message):
        self.name, self.message = name, message
        self.members = []  # (name, type text)
        self.enums = set()
        self.nested = {}  # name -> CppStruct


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    return "\n".join(line for line in text.split("\n") if not line.lstrip().startswith("#"))


def matching(text, i, open_ch="{", close_ch="}"):
    """The index after the bracket that closes the one at text[i]."""
    depth = 0
    for j in range(i, len(text)):
        if text[j] == open_ch:
            depth += 1
        elif text[j] == close_ch:
            depth -= 1
            if depth == 0:
                return j + 1
    raise ValueError(f"unbalanced {open_ch} at {text[i:i + 40]!r}")


def parse_body(body, s, where):
    """Members, enums and nested structs of a struct body into s."""
    i, stmt = 0, ""
    while i < len(body):
        c = body[i]
        if c == "{":
            head = stmt.strip()
            end = matching(body, i)
            if head.startswith("struct ") or head.startswith("enum "):
                name = re.match(r"(?:struct|enum\s+class|enum)\s+(\w+)", head)
                if not name:
                    raise ValueError(f"{where}: cannot read {head!r}")
                if head.startswith("struct"):
                    inner = CppStruct(name[1], False)
                    parse_body(body[i + 1:end - 1], inner, where)
                    s.nested[name[1]] = inner
                else:
                    s.enums.add(name[1])
                i = end
                while i < len(body) and body[i] in " \n\t;":
                    i += 1
                stmt = ""
                continue
            if "(" in head:  # an inline function: skip its body
                i, stmt = end, ""
                continue
            stmt += body[i:end]  # a brace initializer
            i = end
            continue
        if c == ";":
            member(stmt.strip(), s, where)
            stmt = ""
        else:
            stmt += c
        i += 1
    if stmt.strip():
        raise ValueError(f"{where}: {s.name}: unterminated {stmt.strip()!r}")


def split_top(text, sep=","):
    """Splits at sep outside <>, {} and ()."""
    parts, depth, cur = [], 0, ""
    for c in text:
        if c in "<{(":
            depth += 1
        elif c in ">})":
            depth -= 1
        if c == sep and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += c
    parts.append(cur)
    return parts


def member(stmt, s, where):
    if not stmt or stmt.startswith(("static ", "using ", "friend ", "public:", "private:")) or "(" in stmt:
        return
    decls = split_top(stmt)
    first = re.split(r"\s*=|\{", decls[0], maxsplit=1)[0].strip()
    m = re.match(r"^(.*?)\s*\b(\w+)$", first, re.S)
    if not m or not m[1]:
        raise ValueError(f"{where}: {s.name}: cannot read the member {stmt!r}")
    typ = " ".join(m[1].split())
    names = [m[2]] + [re.split(r"\s*=|\{", d, maxsplit=1)[0].strip() for d in decls[1:]]
    for n in names:
        if not re.fullmatch(r"\w+", n):
            raise ValueError(f"{where}: {s.name}: cannot read the member {stmt!r}")
        s.members.append((n, typ))


def parse_headers(folder):
    structs = {}
    for f in sorted(os.listdir(folder)):
        if not f.endswith(".hpp"):
            continue
        where = os.path.join(folder, f)
        text = strip_comments(open(where).read())
        for m in re.finditer(r"\bstruct\s+(\w+)\s*(:\s*(?:public\s+)?(?:dfg::)?Message\s*)?\{", text):
            # top-level structs only: nested ones are read with their parent
            if text.count("{", 0, m.start()) - text.count("}", 0, m.start()) != 1:
                continue  # the namespace's brace is the one open
            s = CppStruct(m[1], bool(m[2]))
            start = m.end() - 1
            parse_body(text[start + 1:matching(text, start) - 1], s, where)
            structs[s.name] = s
    return structs


def idl_type(typ, s, structs, where):
    """The omgidl type tuple a C++ member type encodes as."""
    typ = typ.replace("const ", "").strip()
    if typ in PRIMS:
        return ("prim", PRIMS[typ])
    if typ in s.enums or any(typ == f"{o.name}::{e}" for o in structs.values() for e in o.enums):
        return ("prim", "B")
    if typ == "std::string":
        return ("string",)
    m = re.fullmatch(r"std::vector<(.+)>", typ)
    if m:
        return ("seq", idl_type(m[1], s, structs, where), 0)  # 0: unbounded (omgidl's)
    m = re.fullmatch(r"std::shared_ptr<(.+)>", typ)
    if m:
        return ("seq", idl_type(m[1], s, structs, where), 1)
    m = re.fullmatch(r"std::array<(.+),\s*(\d+)>", typ)
    if m:
        return ("array", idl_type(m[1], s, structs, where), int(m[2]))
    if re.fullmatch(r"\w+", typ) and (typ in structs or typ in s.nested):
        return ("struct", f"dfg::msg::{typ}")
    raise ValueError(f"{where}: {s.name}: no IDL counterpart for the C++ type {typ!r}")


def same(cpp, idl):
    if cpp == idl:
        return True
    if cpp == ("struct", "dfg::msg::Vec3") and idl == ("array", ("prim", "d"), 3):
        return True
    if cpp[0] == "seq" and idl[0] == "seq":
        return same(cpp[1], idl[1]) and cpp[2] == idl[2]
    if cpp[0] == "array" and idl[0] == "array":
        return cpp[2] == idl[2] and same(cpp[1], idl[1])
    return False


def show(t):
    if t[0] == "prim":
        return {v: k for k, v in PRIMS.items() if not k.startswith("std::") or k == "std::uint8_t"}.get(t[1], t[1])
    if t[0] == "string":
        return "string"
    if t[0] == "struct":
        return t[1]
    if t[0] == "seq":
        return f"sequence<{show(t[1])}{', ' + str(t[2]) if t[2] else ''}>"
    return f"{show(t[1])}[{t[2]}]"


def expected_members(s, structs, where):
    """The C++ struct as the IDL should have it: (name, type tuple)."""
    out = [("header", ("struct", "dfg::msg::Header"))] if s.message else []
    for name, typ in s.members:
        if typ in s.nested:
            inner = s.nested[typ]
            for n, t in inner.members:
                out.append((f"{name}_{n}", idl_type(t, inner, structs, where)))
        else:
            out.append((name, idl_type(typ, s, structs, where)))
    return out


def check(structs, schema):
    problems = []
    idl = {k[len("dfg::msg::"):]: v for k, v in schema.structs.items() if k.startswith("dfg::msg::")}
    framework_only = {"Header", "CallHeader"}
    for name, s in sorted(structs.items()):
        if name not in idl:
            problems.append(f"{name}: a C++ message with no IDL struct dfg::msg::{name}")
            continue
        try:
            want = expected_members(s, structs, f"dfg_msg/{name}")
        except ValueError as e:
            problems.append(str(e))
            continue
        have = idl[name]
        for k in range(max(len(want), len(have))):
            w = want[k] if k < len(want) else None
            h = have[k] if k < len(have) else None
            if w is None:
                problems.append(f"{name}: IDL member {h[0]} ({show(h[1])}) has no C++ member")
            elif h is None:
                problems.append(f"{name}: C++ member {w[0]} ({show(w[1])}) is not in the IDL")
            elif w[0] != h[0] or not same(w[1], h[1]):
                problems.append(f"{name}: member {k + 1} is {w[0]} ({show(w[1])}) in C++, "
                                f"{h[0]} ({show(h[1])}) in the IDL")
            if problems and problems[-1].startswith(f"{name}: member"):
                break  # one shifted member would report every one after it
    for name in sorted(idl):
        if name in framework_only or name.endswith("Call") or name in structs:
            continue
        problems.append(f"{name}: an IDL struct dfg::msg::{name} with no C++ message")
    return problems


def main():
    include_dir, schemas_dir, omgidl_dir = sys.argv[1:4]
    sys.path.insert(0, omgidl_dir)
    import omgidl
    structs = parse_headers(include_dir)
    schema = omgidl.load(schemas_dir)
    problems = check(structs, schema)
    messages = [n for n, s in structs.items() if s.message]
    if len(messages) < 15:
        problems.append(f"only {len(messages)} messages read from {include_dir}: the parser missed some")
    # the check can fail: a member added on the C++ side only, and one renamed
    probe = dict(structs)
    pose = CppStruct("Pose", True)
    pose.members = structs["Pose"].members + [("velocity", "Vec3")]
    probe["Pose"] = pose
    if not any("velocity" in p for p in check(probe, schema)):
        problems.append("a C++ member missing from the IDL went unnoticed (the check is broken)")
    renamed = CppStruct("Scalar", True)
    renamed.members = [("number", "double")]
    probe = dict(structs, Scalar=renamed)
    if not any("number" in p for p in check(probe, schema)):
        problems.append("a renamed C++ member went unnoticed (the check is broken)")
    for p in problems:
        print("FAIL:", p)
    if problems:
        return 1
    print(f"ok: {len(structs)} C++ structs ({len(messages)} messages) agree with their IDL, "
          f"{sum(len(s.members) for s in structs.values())} members")
    return 0


if __name__ == "__main__":
    sys.exit(main())
