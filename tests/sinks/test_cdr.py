"""CDR from the installed .msg files without ROS (``dem_twin.sinks.cdr``): the bytes of a
message whose layout the CDR rules fix by hand, and messages that do not match their
definition refused by name.

Reference: OMG DDS-XTypes 1.3, 7.4.3 (XCDR1 as ROS 2 uses it: a 4-byte encapsulation header
0x00 0x01 0x00 0x00 for little endian, each primitive aligned to its size from the end of the
header, sequences and strings prefixed by a uint32 length, strings with their NUL).
"""

import struct

import pytest

from dem_twin.sinks.cdr import CdrEncoder, constants


def test_a_header_is_laid_out_as_cdr_says():
    """std_msgs/Header: int32 sec, uint32 nanosec, then frame_id as length (with NUL) and
    bytes."""
    data = CdrEncoder().encode(
        "std_msgs/msg/Header", {"stamp": {"sec": 1, "nanosec": 250_000_000}, "frame_id": "chute"}
    )
    assert data == b"\x00\x01\x00\x00" + struct.pack("<iII", 1, 250_000_000, 6) + b"chute\x00"


def test_arrays_are_cast_to_the_field_type():
    """float32[] given float64 values: after the layout (an empty dim sequence, a uint32
    offset), a uint32 count, then 4-byte floats; constants as the .msg defines them."""
    encoder = CdrEncoder()
    assert encoder.encode("std_msgs/msg/Float32MultiArray", {
        "layout": {"dim": [], "data_offset": 0}, "data": [0.5, 2.0],
    }) == b"\x00\x01\x00\x00" + struct.pack("<IIIff", 0, 0, 2, 0.5, 2.0)  # fmt: skip
    status = constants("dem_msgs/msg/TwinStatus")
    assert (status["WARN"], status["MODE_OFFLINE"]) == (1, 2)


def test_a_message_that_does_not_match_its_definition_is_refused_by_name():
    encoder = CdrEncoder()
    with pytest.raises(ValueError, match="field 'nanosec' not given"):
        encoder.encode("builtin_interfaces/msg/Time", {"sec": 1})
    with pytest.raises(ValueError, match=r"has no field \['nsec'\]"):
        encoder.encode("builtin_interfaces/msg/Time", {"sec": 1, "nanosec": 0, "nsec": 0})
