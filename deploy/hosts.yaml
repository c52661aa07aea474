# The PIG and its surface station: one deployment description, from which
#   build/bin/etde-deploy deploy/hosts.yaml --out /etc/etde/cyclone
# writes each host's Cyclone profile (deploy/README.md, "Across boards"). Edit the interface
# names and addresses here, never in the generated XML.
#
# Two networks, two DDS domains: the on-board Ethernet between the PIG's boards, and the tether
# to the surface station. No on-board writer ever has a reader behind the tether: etde-tether on
# the camera board relays reports, tracks and health from the on-board domain onto the tether domain
# with writers that never block it (deploy/README.md, "The tether cannot stall the PIG").
cyclone:
  max_message_size: 65500B        # one UDP datagram; IP fragments it on a 1500 B link
  socket_receive_buffer_min: 32MiB  # needs net.core.rmem_max >= 32 MiB on every host
  socket_send_buffer: 4MiB
  lease_duration: 2s              # a dead peer is forgotten after 2 s
  max_auto_participant_index: 16

networks:
  onboard:
    domain: 0
    description: gigabit Ethernet between the PIG's boards (work items, estimates, reports)
  tether:
    domain: 1
    description: the cable to the surface station (reports, health; never frames)
    cyclone:
      socket_receive_buffer_min: 4MiB

hosts:
  pig-main:              # the camera board: frames never leave it
    interfaces:
      onboard: {name: eth0, address: 192.168.10.1}
      tether: {name: eth1, address: 192.168.20.1}
    run:
      onboard: [camera, pose, tether]
      tether: [tether]
  pig-aux:               # the EDE/TDE board
    interfaces:
      onboard: {name: eth0, address: 192.168.10.2}
    run:
      onboard: [elbow, tee]
  surface:               # the surface station at the other end of the tether
    interfaces:
      tether: {name: enp3s0, address: 192.168.20.100}
    run:
      tether: [monitor]
