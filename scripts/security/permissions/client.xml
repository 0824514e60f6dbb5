<?xml version="1.0" encoding="utf-8"?>
<!-- Permissions of a graspga client (docs/security.md): writes goals and cancels (the server
     lets a cancel reach only the goals its own participant sent); reads goal events and results
     in the partitions of its own identity only (graspga.client.<the first 12 hex
     digits every participant of this certificate has in its GUID prefix>*, from
     identity-partition.py), so no identity reads another's results; reads cancel replies,
     feedback, status and the servers' states. It may not read goals (other clients' objects).
     Placeholders: as in server.xml. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="graspga_client">
      <subject_name>@SUBJECT@</subject_name>
      <validity>
        <not_before>@NOT_BEFORE@</not_before>
        <not_after>@NOT_AFTER@</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
          <topics>
            <topic>rt/*/goal</topic>
            <topic>rt/*/cancel</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>rt/*/goal_event</topic>
            <topic>rt/*/result</topic>
          </topics>
          <partitions>
            <partition>@PARTITION@</partition>
          </partitions>
        </subscribe>
        <subscribe>
          <topics>
            <topic>rt/*/cancel_reply</topic>
            <topic>rt/*/_action/feedback</topic>
            <topic>rt/*/_action/status</topic>
            <topic>rt/*/servers</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
