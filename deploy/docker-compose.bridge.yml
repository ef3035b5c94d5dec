# A bridge network where every service is its own host: UDP only, discovery through the server at 172.28.0.2
# (multicast rarely crosses bridges). Run with SKYSHIELD_QOS=/etc/skyshield/qos/compose_bridge.xml (the client
# profile of deploy/qos, made by make_profiles.sh; the server's is compose_server.xml).
version: "3.7"
networks:
  skyshield:
    driver: bridge
    ipam:
      config:
        - subnet: 172.28.0.0/24
services:
  discovery_server:
    networks: {skyshield: {ipv4_address: 172.28.0.2}}
  mission:
    networks: {skyshield: {ipv4_address: 172.28.0.10}}
  disturbance_predictor:
    networks: {skyshield: {ipv4_address: 172.28.0.11}}
  policy:
    networks: {skyshield: {ipv4_address: 172.28.0.12}}
  safety_verifier:
    networks: {skyshield: {ipv4_address: 172.28.0.13}}
  record:
    networks: {skyshield: {ipv4_address: 172.28.0.14}}
  drone_gateway:
    networks: {skyshield: {ipv4_address: 172.28.0.15}}
  cli:
    networks: {skyshield: {ipv4_address: 172.28.0.16}}
