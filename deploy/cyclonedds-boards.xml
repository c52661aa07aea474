<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 profile for the PIG's boards (e.g. the ETDE board and the EDE/TDE board of
     the paper's §5) and the surface station on one wired Ethernet segment, without multicast
     (many embedded switches and Wi-Fi bridges handle it badly):
     - replace eth0 with the board's interface and list every board's address under Peers;
     - full 640x480 frames are 4.9 MB: 10 Hz is ~0.39 Gbit/s, 30 Hz ~1.18 Gbit/s, more than
       gigabit Ethernet carries. Run etde-camera and etde-pose on the same board (the camera
       board) so only work items (tens of kB), estimates, reports and health cross the wire;
     - MaxMessageSize stays at the MTU-safe 1400 B only if the path has a small MTU; on a
       plain 1500 B LAN 65500 B (IP fragmentation) works and is far cheaper per sample;
     - the socket receive buffer needs net.core.rmem_max >= 32 MiB on every board
       (deploy/README.md: sysctl). -->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="eth0"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>16</MaxAutoParticipantIndex>
      <Peers>
        <!-- every machine of the system, this one included -->
        <Peer address="192.168.10.1"/>  <!-- camera + ETDE board: etde-camera, etde-pose -->
        <Peer address="192.168.10.2"/>  <!-- EDE/TDE board: etde-elbow, etde-tee -->
        <Peer address="192.168.10.100"/> <!-- surface station: etde-monitor (tether) -->
      </Peers>
      <LeaseDuration>2s</LeaseDuration>
    </Discovery>
    <!-- No Threads/Scheduling here: Cyclone's threads inherit etde@.service's SCHED_FIFO 20
         (CPUSchedulingPolicy), which covers the application threads too (the camera's
         dds_write sends the fragments itself). On loopback the NACK/heartbeat and WHC defaults
         measured 0 retransmits and 0 throttles (cyclonedds-loopback.xml); across a real wire
         lost fragments are possible: check the camera's "frame writer: rexmit_bytes" line
         before tuning Internal/NackDelay (default 100 ms) or HeartbeatInterval. -->
    <Internal>
      <SocketReceiveBufferSize min="32MiB"/>
    </Internal>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
