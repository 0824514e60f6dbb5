"""docs/rviz/graspga.rviz shows the server's viz topics: each display's topic is one of them with
the type RViz2's display takes, and QoS a graspga writer (reliable, transient local) matches and
a late RViz2 gets the last sample with."""

from pathlib import Path

import yaml

CONFIG = Path(__file__).resolve().parents[2] / "docs" / "rviz" / "graspga.rviz"
VIZ = "/graspga/plan_grasps/viz"
DISPLAY_TOPICS = {  # rviz_default_plugins display: the topic of the type it subscribes to
    "rviz_default_plugins/PointCloud2": f"{VIZ}/cloud",
    "rviz_default_plugins/MarkerArray": f"{VIZ}/markers",
    "rviz_default_plugins/PoseArray": f"{VIZ}/poses",
}


def test_the_rviz_config_shows_every_viz_topic_with_a_matching_qos():
    config = yaml.safe_load(CONFIG.read_text())
    manager = config["Visualization Manager"]
    assert manager["Global Options"]["Fixed Frame"] == "object"  # a goal's default frame_id
    shown = {}
    for display in manager["Displays"]:
        if display["Class"] not in DISPLAY_TOPICS:
            continue
        topic = display["Topic"]
        shown[display["Class"]] = topic["Value"]
        assert topic["Reliability Policy"] == "Reliable"
        assert topic["Durability Policy"] == "Transient Local"
        assert topic["History Policy"] == "Keep Last" and topic["Depth"] >= 1
    assert shown == DISPLAY_TOPICS
