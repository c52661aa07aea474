<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 profile for running every etde component on one machine over loopback.
     Sized for 640x480x16 B = 4.9 MB point-cloud frames at up to 30 Hz (docs/glossary.md):
     - only `lo`, so nothing leaves the machine and other hosts on the LAN never see the domain;
     - MaxMessageSize 65500 B (the largest UDP datagram) cuts the fragment count of a frame ~45x
       compared with the 14720 B default;
     - a 32 MiB socket receive buffer, demanded with `min`: a 4.9 MB frame arrives as one burst
       of ~75 datagrams and a smaller buffer drops fragments, which turns into retransmit storms.
       The kernel caps it at net.core.rmem_max; tools/demo/run-demo and the tests raise that to
       64 MiB when they run as root, and fall back to cyclonedds-loopback-nomin.xml otherwise.
     Select with CYCLONEDDS_URI=file://.../cyclonedds-loopback.xml; the domain id comes from
     the components' domain option (or ETDE_DOMAIN), which overrides the Id here. -->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <!-- Linux `lo` has no MULTICAST flag: discovery is unicast to the peer below. -->
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <!-- Each participant takes the next free index (its unicast port); SPDP goes to every
           index's port on 127.0.0.1, so up to 32 participants per domain on this machine. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <!-- A killed process is forgotten after 2 s instead of the 10 s default. -->
      <LeaseDuration>2s</LeaseDuration>
    </Discovery>
    <!-- Left at Cyclone 0.10's defaults on purpose (measured with etde-dds-bench, which prints
         the camera frame writer's Cyclone statistics): Internal/NackDelay, HeartbeatInterval,
         Watermarks (WhcHigh 500 kB) and BurstSize. Over 3000 full frames at 30 Hz on a loaded
         2-core machine the frame writer retransmitted 0 bytes and was throttled 0 times, so
         the latency tail is not a lost fragment waiting for the NACK/heartbeat cycle nor WHC
         throttling; user data is already delivered synchronously from the receive thread
         (SynchronousDeliveryPriorityThreshold 0, LatencyBound inf). The tail was CPU
         scheduling and first-touch page faults (deploy/README.md, "Latency on a busy
         machine"). Threads/Thread/Scheduling is not set either: Cyclone's threads then
         inherit the launcher's SCHED_FIFO (etde@.service, run-demo, the tests, the bench),
         and the profile keeps working for an unprivileged user (a "realtime" class here
         would make participant creation fail without CAP_SYS_NICE). -->
    <Internal>
      <SocketReceiveBufferSize min="32MiB"/>
    </Internal>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
