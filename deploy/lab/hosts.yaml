# The lab: the same system on one machine, each host a network namespace made by
# deploy/netns-lab (pig-main, pig-aux, surface), joined by veth pairs with these names. The
# addresses are one private /24 (10.77.0.0/24) split in two: the on-board link 10.77.0.0/28
# and the tether 10.77.0.16/28; they exist only inside the lab's namespaces.
#   build/bin/etde-deploy deploy/lab/hosts.yaml --out build/lab
cyclone:
  max_message_size: 65500B
  socket_receive_buffer_min: 32MiB
  socket_send_buffer: 4MiB
  lease_duration: 2s
  max_auto_participant_index: 16

networks:
  onboard:
    domain: 0
    description: veth onboard0, pig-main <-> pig-aux
  tether:
    domain: 1
    description: veth tether0, pig-main <-> surface (impaired with nftables in the tests)
    cyclone:
      socket_receive_buffer_min: 4MiB

hosts:
  pig-main:
    interfaces:
      onboard: {name: onboard0, address: 10.77.0.1}
      tether: {name: tether0, address: 10.77.0.17}
    run:
      onboard: [camera, pose, tether]
      tether: [tether]
  pig-aux:
    interfaces:
      onboard: {name: onboard0, address: 10.77.0.2}
    run:
      onboard: [elbow, tee]
  surface:
    interfaces:
      tether: {name: tether0, address: 10.77.0.18}
    run:
      tether: [monitor]
