<?xml version="1.0" encoding="utf-8"?>
<!-- Permissions of a graspga server (docs/security.md): reads goals, cancels and the other
     servers' states; writes goal events and results (in the default partition and in every
     client's graspga.client.* partition), cancel replies, feedback, status and its state; and
     ROS 2's side (docs/ros2.md): reads the action's service requests, writes their replies and
     its node on ros_discovery_info.
     Placeholders between @ signs: SUBJECT, the identity certificate's subject (RFC 2253, as
     `openssl x509 -noout -subject -nameopt RFC2253` prints it); NOT_BEFORE and NOT_AFTER, the
     validity (UTC, YYYY-MM-DDThh:mm:ss). Sign with the permissions CA (openssl smime -sign -text). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="graspga_server">
      <subject_name>@SUBJECT@</subject_name>
      <validity>
        <not_before>@NOT_BEFORE@</not_before>
        <not_after>@NOT_AFTER@</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
          <topics>
            <topic>rt/*/goal_event</topic>
            <topic>rt/*/result</topic>
          </topics>
          <partitions>
            <partition></partition>
            <partition>graspga.client.*</partition>
          </partitions>
        </publish>
        <publish>
          <topics>
            <topic>rt/*/cancel_reply</topic>
            <topic>rt/*/_action/feedback</topic>
            <topic>rt/*/_action/status</topic>
            <topic>rt/*/servers</topic>
            <topic>rr/*/_action/*Reply</topic>
            <topic>ros_discovery_info</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>rt/*/goal</topic>
            <topic>rt/*/cancel</topic>
            <topic>rt/*/servers</topic>
            <topic>rq/*/_action/*Request</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
