#!/usr/bin/env bash
# Regenerates the three QoS profile files from one template, so that the topic profiles are identical and
# only the participant (transport, discovery) and data-sharing settings differ:
#   default.xml            shared memory + UDP, data-sharing automatic (same-host fast path)
#   udp_only.xml           UDP only, data-sharing off (for tests that must use UDP)
#   discovery_client.xml   default transports, discovery through a server at 127.0.0.1:11811 (edit or
#                          set ROS_DISCOVERY_SERVER) instead of multicast
# All three are for one machine: UDP is bound to loopback (interface allow-list 127.0.0.1) and nothing leaves
# the machine. Fast DDS's built-in transports would announce on every interface.
#
# default.xml and udp_only.xml discover by unicast on loopback, not multicast: every participant announces itself
# to the metatraffic ports of participant ids 0 ... 31 of its domain on 127.0.0.1 (initial peers, the UDP
# descriptor's maxInitialPeersRange) and listens for metatraffic on its own unicast port only. One metatraffic
# port means one receive thread per participant, and that is what keeps DDS Security's handshakes whole: Fast DDS
# 2.9.1 (Debian 12) fills shared temporaries in its SecurityManager when a participant is discovered (Fast DDS
# pull request 3362, fixed after 2.9.1), so two discoveries processed at once, one from the multicast port's
# thread and one from the unicast port's, can leave a pair of participants that never authenticates
# (README "Security", measured there). Up to 32 participants of one domain on one machine discover each other
# directly; a participant beyond that is still found by the first 32 (they answer it), not by others beyond.
#
# For a host of a deployment across machines (README "Across machines"), print a profile to stdout instead:
#   make_profiles.sh host --interface IP [--peers IP[,IP...] | --discovery-server IP:PORT] [--lossy-link]
# UDP only on the named interface (the allow-list; no shared memory, no data-sharing), multicast discovery on
# it; with --peers, unicast discovery instead (announcements to participant ids 0 ... 31 on this interface and on
# each peer host, metatraffic on this interface's unicast port only: the profile for DDS Security across hosts,
# for the reason above); with --discovery-server, discovery through that server (`fastdds discovery -i 0 -l IP -p PORT`).
# --lossy-link: the profile for a lossy wireless link (heartbeats every 20 ms instead of 100 ms, so that a lost
# sample of a reliable topic is repaired within the next control period; README "Across machines").
#   make_profiles.sh server --interface IP [--port PORT] [--security PKI_DIR]
# prints the discovery server's own profile (`fast-discovery-server -x FILE`): server id 0, UDP only on that
# interface; with --security, DDS Security with the identity discovery_server of that `skyshield pki init`
# directory (which Fast DDS 2.9.1 does not get to work: README "Security"). Measured here: the server started with only `-l IP` (its built-in transports, shared memory among
# them) was never found by UDP-only clients on other network namespaces of the same machine.
# Profile names are the constants of common/dds/qos_profiles.h.
set -euo pipefail

interface=127.0.0.1
server=127.0.0.1:11811
peers=""          # unicast discovery: the other hosts' addresses, comma-separated (this interface is always one)
peer_ids=32       # unicast discovery: participant ids 0 ... peer_ids-1 are announced to on each peer
heartbeat_ns=100000000
udp_id=skyshield_udp_loopback

topic_profiles() {
  local sharing="$1"
  # name reliability durability depth deadline_ns [writer_depth]
  while read -r name reliability durability depth deadline_ns writer_depth; do
    for role in writer reader; do
      local role_depth="$depth"
      [ "$role" = writer ] && [ -n "$writer_depth" ] && role_depth="$writer_depth"
      local tag="data_writer"; [ "$role" = reader ] && tag="data_reader"
      echo "    <$tag profile_name=\"${name}_${role}\">"
      echo "      <qos>"
      echo "        <reliability><kind>${reliability}</kind></reliability>"
      echo "        <durability><kind>${durability}</kind></durability>"
      if [ "$deadline_ns" != "-" ]; then
        echo "        <deadline><period><sec>0</sec><nanosec>${deadline_ns}</nanosec></period></deadline>"
      fi
      echo "        <data_sharing><kind>${sharing}</kind></data_sharing>"
      [ "$role" = writer ] && echo "        <publishMode><kind>SYNCHRONOUS</kind></publishMode>"
      echo "      </qos>"
      echo "      <topic><historyQos><kind>KEEP_LAST</kind><depth>${role_depth}</depth></historyQos></topic>"
      # Heartbeats every 100 ms (Fast DDS default: 3 s), so that a sample lost while endpoints were still
      # discovering each other is repaired within a few control periods, not seconds.
      [ "$role" = writer ] && echo "      <times><heartbeatPeriod><sec>0</sec><nanosec>${heartbeat_ns}</nanosec></heartbeatPeriod></times>"
      echo "    </$tag>"
    done
  done <<'TABLE'
state RELIABLE TRANSIENT_LOCAL 1 40000000
goal RELIABLE TRANSIENT_LOCAL 1 - 64
action_proposal RELIABLE TRANSIENT_LOCAL 1 -
disturbance_bounds RELIABLE TRANSIENT_LOCAL 1 -
command RELIABLE TRANSIENT_LOCAL 1 -
world RELIABLE TRANSIENT_LOCAL 1 -
truth RELIABLE TRANSIENT_LOCAL 1 -
health BEST_EFFORT VOLATILE 1 -
mocap_pose BEST_EFFORT VOLATILE 1 -
record RELIABLE TRANSIENT_LOCAL 200 -
record_durable RELIABLE TRANSIENT_LOCAL 200 -
TABLE
# goal: the writer keeps the last 64 goals for late joiners (a recorder that matched after take-off still gets
# the goals in force at the first steps); readers keep the newest.
# mocap_pose: a motion-capture bridge's stream (100 Hz and more); only the newest pose matters, a lost one is
# replaced by the next, so like health it is best effort and not kept for late joiners.
}

participant() {
  local transports="$1" discovery="$2"
  echo "    <participant profile_name=\"skyshield_participant\" is_default_profile=\"true\">"
  echo "      <rtps>"
  echo "        <name>skyshield</name>"
  if [ "$discovery" = client ]; then
    cat <<XML
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>${server%:*}</address><port>${server##*:}</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
XML
  fi
  if [ "$discovery" = unicast ]; then
    # Metatraffic on this participant's unicast port only (no multicast locator), announcements to every
    # participant id's unicast port on each listed address (initial peers without a port).
    echo "        <builtin>"
    echo "          <metatrafficUnicastLocatorList><locator><udpv4><address>${interface}</address></udpv4></locator></metatrafficUnicastLocatorList>"
    echo "          <initialPeersList>"
    local peer
    for peer in "$interface" ${peers//,/ }; do
      echo "            <locator><udpv4><address>${peer}</address></udpv4></locator>"
    done
    echo "          </initialPeersList>"
    echo "        </builtin>"
  fi
  # Shared memory first, as in Fast DDS's built-in set.
  echo "        <userTransports>"
  [ "$transports" = builtin ] && echo "          <transport_id>skyshield_shm</transport_id>"
  echo "          <transport_id>${udp_id}</transport_id>"
  echo "        </userTransports>"
  echo "        <useBuiltinTransports>false</useBuiltinTransports>"
  echo "      </rtps>"
  echo "    </participant>"
}

write() {
  local file="$1" transports="$2" discovery="$3" sharing="$4" what="$5"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<!-- Skyshield QoS: ${what}. Generated by make_profiles.sh; edit the script, not this file. -->"
    echo '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">'
    echo '  <profiles>'
    echo '    <transport_descriptors>'
    echo "      <transport_descriptor>"
    echo "        <transport_id>${udp_id}</transport_id>"
    echo "        <type>UDPv4</type>"
    [ -n "$interface" ] && echo "        <interfaceWhiteList><address>${interface}</address></interfaceWhiteList>"
    [ "$discovery" = unicast ] && echo "        <maxInitialPeersRange>${peer_ids}</maxInitialPeersRange>"
    echo "      </transport_descriptor>"
    if [ "$transports" = builtin ]; then
      cat <<'XML'
      <transport_descriptor>
        <transport_id>skyshield_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
XML
    fi
    echo '    </transport_descriptors>'

    participant "$transports" "$discovery"
    topic_profiles "$sharing"
    echo '  </profiles>'
    echo '</dds>'
  } > "$file"
}

if [ "${1:-}" = server ]; then
  shift
  port=11811
  while [ $# -gt 0 ]; do
    case "$1" in
      --interface) interface="${2:?--interface needs an IPv4 address}"; shift 2 ;;
      --port) port="${2:?--port needs a number}"; shift 2 ;;
      --security) security="${2:?--security needs a skyshield pki init directory}"; shift 2 ;;
      *) echo "make_profiles.sh server: unknown argument '$1'" >&2; exit 2 ;;
    esac
  done
  # DDS Security (README "Security"): the server is a participant like the others, with the identity
  # discovery_server of the pki directory (which may publish and subscribe nothing).
  security_xml=""
  if [ -n "${security:-}" ]; then
    sec="$(realpath -m "$security")"  # may be a path of another machine or container (compose_server.xml)
    prop() { printf '            <property><name>%s</name><value>%s</value></property>\n' "$1" "$2"; }
    security_xml="
        <propertiesPolicy>
          <properties>
$(prop dds.sec.auth.plugin builtin.PKI-DH
  prop dds.sec.auth.builtin.PKI-DH.identity_ca "file://$sec/ca/cert.pem"
  prop dds.sec.auth.builtin.PKI-DH.identity_certificate "file://$sec/discovery_server/cert.pem"
  prop dds.sec.auth.builtin.PKI-DH.private_key "file://$sec/discovery_server/key.pem"
  prop dds.sec.access.plugin builtin.Access-Permissions
  prop dds.sec.access.builtin.Access-Permissions.permissions_ca "file://$sec/ca/cert.pem"
  prop dds.sec.access.builtin.Access-Permissions.governance "file://$sec/governance.p7s"
  prop dds.sec.access.builtin.Access-Permissions.permissions "file://$sec/discovery_server/permissions.p7s"
  prop dds.sec.crypto.plugin builtin.AES-GCM-GMAC)
          </properties>
        </propertiesPolicy>"
  fi
  if ! [[ "$interface" =~ ^([0-9]{1,3}\.){3}[0-9]{1,3}$ && "$port" =~ ^[0-9]{1,5}$ ]]; then
    echo "make_profiles.sh server: want --interface IPv4 and --port number, got '$interface' and '$port'" >&2; exit 2
  fi
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- Skyshield discovery server (id 0) on ${interface}:${port}, UDP only on that interface. Generated by make_profiles.sh. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>skyshield_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>${interface}</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="skyshield_discovery_server" is_default_profile="true">
      <rtps>
        <name>skyshield_discovery_server</name>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <builtin>
          <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${interface}</address><port>${port}</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <userTransports><transport_id>skyshield_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>${security_xml}
      </rtps>
    </participant>
  </profiles>
</dds>
XML
  exit 0
fi

if [ "${1:-}" = host ]; then
  shift
  discovery=simple
  lossy=""
  server_given=0
  while [ $# -gt 0 ]; do
    case "$1" in
      --interface) interface="${2:?--interface needs an IPv4 address}"; shift 2 ;;
      --discovery-server) server="${2:?--discovery-server needs IP:PORT}"; discovery=client; server_given=1; shift 2 ;;
      --peers) peers="${2:?--peers needs IPv4 addresses, comma-separated}"; discovery=unicast; shift 2 ;;
      --lossy-link) heartbeat_ns=20000000; lossy=", lossy-link heartbeats (20 ms)"; shift ;;
      *) echo "make_profiles.sh host: unknown argument '$1'" >&2; exit 2 ;;
    esac
  done
  ipv4='^([0-9]{1,3}\.){3}[0-9]{1,3}$'
  if ! [[ "$interface" =~ $ipv4 ]]; then echo "make_profiles.sh host: --interface '$interface' is not an IPv4 address" >&2; exit 2; fi
  if [ "$discovery" = client ] && ! [[ "${server%:*}" =~ $ipv4 && "${server##*:}" =~ ^[0-9]{1,5}$ ]]; then
    echo "make_profiles.sh host: --discovery-server '$server' is not IP:PORT" >&2; exit 2
  fi
  if [ -n "$peers" ] && [ "$server_given" = 1 ]; then
    echo "make_profiles.sh host: --peers and --discovery-server exclude each other" >&2; exit 2
  fi
  for peer in ${peers//,/ }; do
    if ! [[ "$peer" =~ $ipv4 ]]; then echo "make_profiles.sh host: --peers: '$peer' is not an IPv4 address" >&2; exit 2; fi
  done
  udp_id=skyshield_udp
  what="a host of a deployment across machines: UDP on ${interface} only, data-sharing off, "
  case "$discovery" in
    client) what+="discovery through the server ${server}" ;;
    unicast) what+="unicast discovery with the peers ${peers} (participant ids 0-$((peer_ids - 1)))" ;;
    *) what+="multicast discovery on ${interface}" ;;
  esac
  write /dev/stdout udp "$discovery" OFF "${what}${lossy}"
  exit 0
fi

cd "$(dirname "$0")"

write default.xml builtin unicast AUTOMATIC "one machine: shared memory and UDP on loopback, data-sharing automatic, unicast discovery on loopback (participant ids 0-$((peer_ids - 1)))"
write udp_only.xml udp unicast OFF "one machine: UDP on loopback only, data-sharing off, unicast discovery on loopback (participant ids 0-$((peer_ids - 1)))"
write discovery_client.xml builtin client AUTOMATIC "one machine: discovery-server client (server 127.0.0.1:11811), shared memory and UDP on loopback"
# docker-compose's bridge network (deploy/docker-compose.bridge.yml): each container's only card is that network,
# so no allow-list; UDP only, discovery through the server container at 172.28.0.2.
interface="" server=172.28.0.2:11811 udp_id=skyshield_udp
write compose_bridge.xml udp client OFF "docker-compose bridge network: UDP on the container's card, data-sharing off, discovery through the server 172.28.0.2:11811"
bash "$(basename "$0")" server --interface 172.28.0.2 --port 11811 > compose_server.xml
