# The transport demo split over two machines: start it with one command per machine,
#   camera_pc$ ssg run deployments/transport_two_hosts.yaml --host camera_pc
#   arm_pc$    ssg run deployments/transport_two_hosts.yaml --host arm_pc
# Each host names the interface it may use and its peer's address (unicast discovery,
# no multicast). The addresses below are the ones tests/network/transport_two_hosts_test.sh gives
# its two network namespaces; a lab replaces them with its own.
name: transport_two_hosts
domain: 0
hosts:
  - name: camera_pc
    network: {interfaces: [veth-cam], peers: [10.231.78.2]}
  - name: arm_pc
    network: {interfaces: [veth-arm], peers: [10.231.78.1]}
processes:
  - name: sensor
    host: camera_pc
    components:
      - name: source
        plugin: ssg.util.sequence_source
        parameters: {count: 200, rate_hz: 200, payload_bytes: 65536, wait_for_readers: 1}
        remap: {out: demo/raw}
  - name: monitor
    host: arm_pc
    components:
      - name: checker
        plugin: ssg.util.sequence_checker
        parameters: {expect: 200, timeout_s: 30}
        remap: {in: demo/raw}
