<?xml version="1.0" encoding="UTF-8"?>
<!-- UDPv4 only, for containers and hosts that share no /dev/shm: Fast DDS's default shared-memory
     transport loses data between processes that do not share IPC. Select with
     graspga-server --profile udp_only.xml (or FASTRTPS_DEFAULT_PROFILES_FILE). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>graspga_udp_only</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="graspga">
      <rtps>
        <userTransports>
          <transport_id>graspga_udp_only</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
