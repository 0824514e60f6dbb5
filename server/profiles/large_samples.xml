<?xml version="1.0" encoding="UTF-8"?>
<!-- For objects of 1e5 to 1e6 points on one host: shared memory with 64 MB segments (the default
     512 KB segment makes a 2.4 MB sample take 35-80 ms, and a 48 MB goal cannot fit), plus UDPv4
     for peers on other hosts. Needs /dev/shm larger than two segments (containers: shm_size). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>graspga_shm_large</transport_id>
        <type>SHM</type>
        <segment_size>67108864</segment_size>
        <!-- Sending to a killed process's port blocks for this long (default 1000 ms). -->
        <healthy_check_timeout_ms>100</healthy_check_timeout_ms>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>graspga_large_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="graspga">
      <rtps>
        <userTransports>
          <transport_id>graspga_shm_large</transport_id>
          <transport_id>graspga_large_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
