# Skyshield on one machine with docker-compose (README "Containers"): the five services, the recorder, and a
# Fast DDS discovery server, one container each, all from the `skyshield` image (deploy/docker/Dockerfile).
# Accepted by Debian's docker-compose 1.29 and by current Docker Compose.
#
#   docker run --rm --network none -v "$PWD/deploy/pki:/pki" skyshield pki init /pki    # once: the DDS Security files
#   docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.host.yml up --exit-code-from record
#   docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.bridge.yml up --exit-code-from record
#   docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.host.yml run --rm cli report /data --recordings /data/flight.skyrec
#   docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.host.yml run --rm cli verify deploy/...
#
# Host networking (docker-compose.host.yml): every container shares the machine's network and IPC, so the
# shipped default profile (loopback, shared memory) works as with `skyshield up`. Bridge
# (docker-compose.bridge.yml): every service is its own host on a network of its own, UDP only, discovery
# through the server. Environment: SKYSHIELD_SCENARIO (a file of deploy/scenarios, default canyon_small.textproto),
# SKYSHIELD_DOMAIN (default 0), SKYSHIELD_DATA (the recording's directory on the host, default ./data),
# SKYSHIELD_PKI (a `skyshield pki init` directory, default ./pki, mounted read-only at /etc/skyshield/pki: every
# service and the recorder run with DDS Security, README "Security"; its files readable by uid 10001).
# SKYSHIELD_SECURITY= (set and empty) turns DDS Security off: the bridge network needs that, since its discovery
# server cannot be secured with Fast DDS 2.9.1 (measured).
version: "3.7"

x-service: &service
  image: skyshield
  user: "10001"
  volumes:
    - ./scenarios:/etc/skyshield/scenarios:ro
    - ./qos:/etc/skyshield/qos:ro
    - ${SKYSHIELD_DATA:-./data}:/data
    - ${SKYSHIELD_PKI:-./pki}:/etc/skyshield/pki:ro

services:
  discovery_server:
    <<: *service
    entrypoint: ["fast-discovery-server"]
    command: ["-x", "/etc/skyshield/qos/compose_server.xml"]

  mission:
    <<: *service
    entrypoint: ["mission"]
    command: ["--scenario", "/etc/skyshield/scenarios/${SKYSHIELD_SCENARIO:-canyon_small.textproto}",
              "--domain", "${SKYSHIELD_DOMAIN:-0}", "--qos", "${SKYSHIELD_QOS:-default}", "--security", "${SKYSHIELD_SECURITY-/etc/skyshield/pki}", "--lockstep"]

  disturbance_predictor:
    <<: *service
    entrypoint: ["disturbance_predictor"]
    command: ["--scenario", "/etc/skyshield/scenarios/${SKYSHIELD_SCENARIO:-canyon_small.textproto}",
              "--domain", "${SKYSHIELD_DOMAIN:-0}", "--qos", "${SKYSHIELD_QOS:-default}", "--security", "${SKYSHIELD_SECURITY-/etc/skyshield/pki}", "--lockstep", "--learned"]

  policy:
    <<: *service
    entrypoint: ["policy"]
    command: ["--scenario", "/etc/skyshield/scenarios/${SKYSHIELD_SCENARIO:-canyon_small.textproto}",
              "--domain", "${SKYSHIELD_DOMAIN:-0}", "--qos", "${SKYSHIELD_QOS:-default}", "--security", "${SKYSHIELD_SECURITY-/etc/skyshield/pki}", "--lockstep"]

  safety_verifier:
    <<: *service
    entrypoint: ["safety_verifier"]
    command: ["--scenario", "/etc/skyshield/scenarios/${SKYSHIELD_SCENARIO:-canyon_small.textproto}",
              "--domain", "${SKYSHIELD_DOMAIN:-0}", "--qos", "${SKYSHIELD_QOS:-default}", "--security", "${SKYSHIELD_SECURITY-/etc/skyshield/pki}", "--lockstep"]

  record:
    <<: *service
    command: ["record", "--scenario", "/etc/skyshield/scenarios/${SKYSHIELD_SCENARIO:-canyon_small.textproto}",
              "--out", "/data/flight.skyrec", "--domain", "${SKYSHIELD_DOMAIN:-0}", "--qos", "${SKYSHIELD_QOS:-default}", "--security", "${SKYSHIELD_SECURITY-/etc/skyshield/pki}",
              "--mode", "learned", "--until-complete", "--lockstep", "--announce-ready"]

  # Waits for the other services and the recorder, flies, and exits at the end of the plan.
  drone_gateway:
    <<: *service
    entrypoint: ["drone_gateway"]
    command: ["--scenario", "/etc/skyshield/scenarios/${SKYSHIELD_SCENARIO:-canyon_small.textproto}",
              "--domain", "${SKYSHIELD_DOMAIN:-0}", "--qos", "${SKYSHIELD_QOS:-default}", "--security", "${SKYSHIELD_SECURITY-/etc/skyshield/pki}", "--lockstep",
              "--wait-readers", "5", "--wait-for", "record,mission,disturbance_predictor,policy,safety_verifier",
              "--startup-settle-ms", "200"]

  # Any skyshield command: docker-compose run --rm cli report /data/..., verify, replay /data/flight.skyrec, top ...
  cli:
    <<: *service
    command: ["--help"]
