"""The ROS 2 package idl/ros/graspga_interfaces, converted by rosidl's rules, is idl/'s types
field by field, and so are the ROS 2 messages the server speaks beside it (action_msgs,
builtin_interfaces, geometry_msgs, unique_identifier_msgs, rmw_dds_common) and the messages it
publishes for RViz2 and Foxglove (std_msgs, sensor_msgs, visualization_msgs: ROS 2's own .msg
files, idl/ros/upstream)."""

from pathlib import Path

import pytest

from rosidl_rules import (
    FieldType,
    differences,
    parse_idl,
    parse_idl_directory,
    structs_of_interface,
    structs_of_package,
)

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "idl" / "ros" / "graspga_interfaces"
UPSTREAM_FILES = ROOT / "idl" / "ros" / "upstream"

# ROS 2's own definitions of the messages graspga's IDL mirrors, as in ros2/rcl_interfaces
# (jazzy: builtin_interfaces, action_msgs), ros2/common_interfaces (geometry_msgs),
# ros2/unique_identifier_msgs and
# ros2/rmw_dds_common (jazzy and humble; Gid grew from 16 to 24 bytes going back to Humble).
UPSTREAM = [
    ("unique_identifier_msgs", "msg", "UUID", "uint8[16] uuid"),
    ("builtin_interfaces", "msg", "Time", "int32 sec\nuint32 nanosec"),
    ("geometry_msgs", "msg", "Point", "float64 x\nfloat64 y\nfloat64 z"),
    ("geometry_msgs", "msg", "Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1"),
    ("geometry_msgs", "msg", "Pose", "Point position\nQuaternion orientation"),
    (
        "action_msgs",
        "msg",
        "GoalInfo",
        "unique_identifier_msgs/UUID goal_id\nbuiltin_interfaces/Time stamp",
    ),
    (
        "action_msgs",
        "msg",
        "GoalStatus",
        "int8 STATUS_UNKNOWN   = 0\nint8 STATUS_ACCEPTED  = 1\nint8 STATUS_EXECUTING = 2\n"
        "int8 STATUS_CANCELING = 3\nint8 STATUS_SUCCEEDED = 4\nint8 STATUS_CANCELED  = 5\n"
        "int8 STATUS_ABORTED   = 6\nGoalInfo goal_info\nint8 status",
    ),
    ("action_msgs", "msg", "GoalStatusArray", "GoalStatus[] status_list"),
    (
        "action_msgs",
        "srv",
        "CancelGoal",
        "GoalInfo goal_info\n---\nint8 ERROR_NONE=0\nint8 ERROR_REJECTED=1\n"
        "int8 ERROR_UNKNOWN_GOAL_ID=2\nint8 ERROR_GOAL_TERMINATED=3\n"
        "int8 return_code\nGoalInfo[] goals_canceling",
    ),
    ("rmw_dds_common", "msg", "Gid", "char[16] data"),
    (
        "rmw_dds_common",
        "msg",
        "NodeEntitiesInfo",
        "string<=256 node_namespace\nstring<=256 node_name\n" "Gid[] reader_gid_seq\nGid[] writer_gid_seq",
    ),
    (
        "rmw_dds_common",
        "msg",
        "ParticipantEntitiesInfo",
        "Gid gid\nNodeEntitiesInfo[] node_entities_info_seq",
    ),
]
HUMBLE_GID = ("rmw_dds_common_humble", "msg", "Gid", "char[24] data")


def upstream_structs(definitions):
    structs = {}
    for package, subfolder, name, text in definitions:
        structs.update(structs_of_interface(package, subfolder, name, text))
    return structs


def test_the_ros_package_is_the_idl_field_by_field():
    ros = structs_of_package(PACKAGE)
    assert differences(ros, parse_idl_directory(ROOT / "idl")) == []
    # The action's eight structs and the eight messages, nothing left out.
    assert len(ros) == 16
    assert "graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Request_" in ros


def test_every_unkeyed_graspga_struct_is_in_the_ros_package():
    ros = structs_of_package(PACKAGE)
    idl = parse_idl_directory(ROOT / "idl")
    ours = {n: s for n, s in idl.items() if n.startswith("graspga_interfaces::")}
    unkeyed = {n for n, s in ours.items() if not s.keys}
    # The keyed structs are graspga's vendor-neutral contract, not ROS 2 messages.
    keyed = {n.split("::")[-1] for n, s in ours.items() if s.keys}
    assert keyed == {"ServerState_", "GoalEvent_", "CancelReply_", "PlanGrasps_ResultMessage_"}
    # The cancel request and the claims a server's state lists are of the keyed contract too.
    contract_only = {"graspga_interfaces::msg::dds_::CancelRequest_", "graspga_interfaces::msg::dds_::GoalClaim_"}
    missing = unkeyed - set(ros) - contract_only
    assert missing == set()


def test_the_ros_messages_the_server_speaks_are_rosidls():
    idl = parse_idl_directory(ROOT / "idl")
    assert differences(upstream_structs(UPSTREAM), idl) == []
    humble = upstream_structs([HUMBLE_GID] + [
        ("rmw_dds_common_humble",) + entry[1:] for entry in UPSTREAM[-2:]
    ])  # fmt: skip
    assert differences(humble, idl) == []


def test_the_viz_messages_are_ros_2s_own_msg_files():
    packages = sorted(path for path in UPSTREAM_FILES.iterdir() if path.is_dir())
    upstream = {}
    for package in packages:
        upstream.update(structs_of_package(package))
    # Each message the viz topics carry, and each message those hold, down to the primitives.
    for name in ("PointCloud2", "PointField", "CompressedImage"):
        assert f"sensor_msgs::msg::dds_::{name}_" in upstream
    for name in ("Marker", "MarkerArray", "UVCoordinate", "MeshFile"):
        assert f"visualization_msgs::msg::dds_::{name}_" in upstream
    assert "geometry_msgs::msg::dds_::PoseArray_" in upstream
    assert len(upstream) == 16
    assert differences(upstream, parse_idl_directory(ROOT / "idl")) == []


def test_rosidl_rules_give_the_documented_shapes():
    struct = structs_of_interface(
        "p",
        "msg",
        "M",
        "# comment\nbyte a\nchar b\nfloat32[3] c\nstring<=8[] d\nint8 K=1\nOther[<=4] e  # x\n"
        "q/Thing f\nbool g true",
    )["p::msg::dds_::M_"]
    assert struct == [
        ("a", FieldType("uint8")),
        ("b", FieldType("uint8")),
        ("c", FieldType("float", array=3)),
        ("d", FieldType("string", string_bound=8, sequence=True)),
        ("e", FieldType("p::msg::dds_::Other_", sequence=True, sequence_bound=4)),
        ("f", FieldType("q::msg::dds_::Thing_")),
        ("g", FieldType("boolean")),
    ]


@pytest.mark.parametrize(
    "change, messages",
    [
        (
            ("float64 best_epsilon", "float32 best_epsilon"),
            [
                "graspga_interfaces::action::dds_::PlanGrasps_Feedback_.best_epsilon: float in "
                "ROS 2, double in idl/ (not the same CDR)"
            ],
        ),
        (
            ("int64 evaluations\nGrasp best_grasp", "Grasp best_grasp\nint64 evaluations"),
            [
                "graspga_interfaces::action::dds_::PlanGrasps_Feedback_: member 1 is "
                "'best_grasp' in ROS 2, 'evaluations' in idl/",
                "graspga_interfaces::action::dds_::PlanGrasps_Feedback_: member 2 is "
                "'evaluations' in ROS 2, 'best_grasp' in idl/",
            ],
        ),
        (
            ("builtin_interfaces/Time stamp\n", ""),
            ["graspga_interfaces::action::dds_::PlanGrasps_Feedback_: member 7 'stamp' is " "only in idl/"],
        ),
    ],
)
def test_a_changed_action_file_is_reported(tmp_path, change, messages):
    package = tmp_path / "graspga_interfaces"
    for path in PACKAGE.rglob("*"):
        if path.is_file():
            target = package / path.relative_to(PACKAGE)
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(path.read_text())
    action = package / "action" / "PlanGrasps.action"
    text = action.read_text()
    assert change[0] in text
    action.write_text(text.replace(change[0], change[1]))
    problems = differences(structs_of_package(package), parse_idl_directory(ROOT / "idl"))
    assert problems == messages


def test_a_keyed_idl_struct_is_not_a_ros_message():
    idl = parse_idl("module p { module msg { module dds_ { @final struct M_ { @key int32 a; }; }; }; };")
    ros = structs_of_interface("p", "msg", "M", "int32 a")
    assert differences(ros, idl) == ["p::msg::dds_::M_: keyed in idl/ (a); ROS 2 is not"]


def test_bad_definitions_are_named():
    with pytest.raises(ValueError, match="not a rosidl field type: 'int32<'"):
        structs_of_interface("p", "msg", "M", "int32< a")
    with pytest.raises(ValueError, match="p/action/A: 2 sections separated by '---', expected 3"):
        structs_of_interface("p", "action", "A", "int32 a\n---\nint32 b")
