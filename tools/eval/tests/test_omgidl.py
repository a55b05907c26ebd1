"""omgidl: the IDL subset, name resolution, bounds, and bytes that disagree with the IDL."""
import pytest

import omgidl

IDL = """
// a comment
#include "other.idl"
module a { module b {
@final struct P { float x; float y; float z; };
/* block */ @final struct S {
  int64 stamp; boolean flag; double m[2];
  sequence<P> points; sequence<octet, 4> few; string name;
};
}; };
module c { @final struct T { a::b::S s; uint16 n; }; };
"""


def test_parses_resolves_and_round_trips():
    s = omgidl.parse(IDL)
    assert sorted(s.structs) == ["a::b::P", "a::b::S", "c::T"]
    assert s.packed("a::b::P") == "fff" and s.packed("a::b::S") is None
    v = {"s": {"stamp": -5, "flag": True, "m": (0.5, -1.0), "points": [{"x": 1.0, "y": 2.0, "z": 3.0}],
               "few": b"\x01\x02", "name": "ab"}, "n": 7}
    data = s.encode("c::T", v)
    assert s.decode("c::T", data) == v
    assert s.decode("c::T", data + b"\0\0") == v  # trailing padding is fine


def test_bad_bytes_and_bad_idl_raise():
    s = omgidl.parse(IDL)
    data = s.encode("c::T", {"s": {"stamp": 1, "flag": False, "m": (0.0, 0.0), "points": [], "few": b"",
                                   "name": ""}, "n": 1})
    with pytest.raises(ValueError, match="truncated"):
        s.decode("c::T", data[:-3])
    with pytest.raises(ValueError, match="left after"):
        s.decode("c::T", data + b"\0" * 8)
    with pytest.raises(ValueError, match="XCDR1"):
        s.decode("c::T", b"\x00\x00\x00\x00" + data[4:])
    over = s.encode("c::T", {"s": {"stamp": 1, "flag": False, "m": (0.0, 0.0), "points": [], "few": b"12345",
                                   "name": ""}, "n": 1})
    with pytest.raises(ValueError, match="bound"):
        s.decode("c::T", over)
    with pytest.raises(omgidl.IdlError, match="unknown type 'Q'"):
        omgidl.parse("module m { struct S { Q q; }; };")
    with pytest.raises(omgidl.IdlError, match="not supported"):
        omgidl.parse("module m { enum E { A, B }; };")


def test_the_repository_schemas_load():
    import mcap_lite
    s = omgidl.load(mcap_lite.SCHEMAS)
    assert "dfg::msg::RelativePose" in s.structs and "sensor_msgs::msg::dds_::Image_" in s.structs
