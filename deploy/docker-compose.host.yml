# Host networking and IPC (shared memory): the containers are processes of this machine, the default profile
# keeps DDS on loopback. The discovery server is not needed (multicast on loopback) and stays idle.
version: "3.7"
x-host: &host
  network_mode: host
  ipc: host
services:
  discovery_server:
    <<: *host
    command: ["-i", "0", "-l", "127.0.0.1", "-p", "11811"]
  mission: *host
  disturbance_predictor: *host
  policy: *host
  safety_verifier: *host
  record: *host
  drone_gateway: *host
  cli: *host
