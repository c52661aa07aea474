<?xml version="1.0" encoding="UTF-8"?>
<!-- eProsima Fast DDS 2.x participant profile that finds the etde components on one machine
     when they run with cyclonedds-loopback.xml (deploy/README.md, "Third-party DDS
     participants"). Load it with FASTRTPS_DEFAULT_PROFILES_FILE=.../fastdds-loopback.xml (it is
     the default profile), or DomainParticipantFactory::load_XML_profiles_file and the profile
     name "etde_loopback"; tests/interop's Fast DDS client does the latter.
     - Linux `lo` has no multicast, and the Cyclone profile has AllowMulticast false: discovery is
       unicast only. The initial peer 127.0.0.1 without a port means every participant index's
       well-known SPDP port of the domain (7400 + 250 d + 10 + 2 i, the RTPS mapping both
       vendors use); Fast DDS probes only indices 0..3 by default (maxInitialPeersRange 4),
       fewer than a camera, pose, EDE, TDE and a monitor take, so it is raised to 32, as
       Cyclone's MaxAutoParticipantIndex.
     - Only UDPv4 on 127.0.0.1 (no shared-memory transport, no other interface): nothing leaves
       the machine, as with the Cyclone profile.
     - 65500 B datagrams and a 32 MiB receive buffer, as the Cyclone profile, for 4.9 MB frames.
     - A 2 s participant lease, as Cyclone's (a killed client is forgotten as fast), announced
       every 0.5 s (the 3 s default would let the lease run out). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>etde_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <maxMessageSize>65500</maxMessageSize>
        <receiveBufferSize>33554432</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="etde_loopback" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>etde_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>2</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
