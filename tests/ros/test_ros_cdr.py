"""The CDR reader of ros_cdr.py on samples laid out by hand from the CDR rules."""

import struct

import pytest

from ros_cdr import decode, upstream_structs


def test_a_header_is_a_time_then_a_string():
    sample = b"\x00\x01\x00\x00" + struct.pack("<iI", 7, 250) + struct.pack("<I", 7) + b"object\x00"
    assert decode(sample, "std_msgs::msg::dds_::Header_") == {
        "stamp": {"sec": 7, "nanosec": 250},
        "frame_id": "object",
    }


def test_doubles_are_aligned_to_8_from_the_end_of_the_header():
    # PoseArray: Header (time 8 bytes, string "a" 4 + 2 bytes), then a sequence count at 14 -> 16,
    # then doubles at 20 -> 24.
    header = struct.pack("<iI", 1, 2) + struct.pack("<I", 2) + b"a\x00"
    body = header + b"\x00\x00" + struct.pack("<I", 1) + b"\x00" * 4 + struct.pack("<7d", 1, 2, 3, 0, 0, 0, 1)
    pose = decode(b"\x00\x01\x00\x00" + body, "geometry_msgs::msg::dds_::PoseArray_")["poses"][0]
    assert pose == {"position": {"x": 1, "y": 2, "z": 3}, "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}}


def test_bad_samples_are_named():
    with pytest.raises(ValueError, match="not little-endian plain CDR"):
        decode(b"\x00\x00\x00\x00", "std_msgs::msg::dds_::ColorRGBA_")
    with pytest.raises(ValueError, match="sample ends inside a float"):
        decode(b"\x00\x01\x00\x00" + struct.pack("<3f", 1, 2, 3), "std_msgs::msg::dds_::ColorRGBA_")
    with pytest.raises(ValueError, match="bytes left after"):
        decode(b"\x00\x01\x00\x00" + struct.pack("<5f", 1, 2, 3, 4, 5), "std_msgs::msg::dds_::ColorRGBA_")
    with pytest.raises(ValueError, match="no ROS 2 definition of x::msg::dds_::Y_"):
        decode(b"\x00\x01\x00\x00", "x::msg::dds_::Y_")


def test_the_marker_definition_is_jazzys():
    members = [name for name, _ in upstream_structs()["visualization_msgs::msg::dds_::Marker_"]]
    assert members[-5:] == ["uv_coordinates", "text", "mesh_resource", "mesh_file", "mesh_use_embedded_materials"]
