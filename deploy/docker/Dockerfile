# Skyshield: the five services and the `skyshield` CLI in one image (README "Containers").
# Build from the repository root:  docker build -f deploy/docker/Dockerfile -t skyshield .
# Base: debian:bookworm-slim (deploy/docker/base.sh makes it from the Debian mirror where no registry is reachable).
# The scenario, QoS and security files are mounted at run time (/etc/skyshield/...), not baked in.

FROM debian:bookworm-slim AS build
COPY deploy/setup.sh /src/deploy/setup.sh
RUN bash /src/deploy/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . /src
# Only the executables (the tests are built and run by deploy/test.sh, not here).
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release > /dev/null \
 && cmake --build /build -j"$(nproc)" --target skyshield mission disturbance_predictor policy safety_verifier drone_gateway \
 && mkdir -p /opt/skyshield/bin \
 && cp /build/services/skyshield/skyshield /opt/skyshield/bin/ \
 && for s in mission disturbance_predictor policy safety_verifier drone_gateway; do cp "/build/services/$s/$s" /opt/skyshield/bin/; done \
 && strip /opt/skyshield/bin/*

FROM debian:bookworm-slim
# Only the runtime libraries (Fast DDS 2.9, Protobuf, spdlog, GLPK, cairo, OpenSSL's libcrypto for DDS Security
# and `skyshield pki init`, libusb for the gateway's Crazyradio link) and the discovery server's binary.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libprotobuf32 libspdlog1.10 libfmt9 libglpk40 libcairo2 libssl3 libusb-1.0-0 \
 && rm -rf /var/lib/apt/lists/* /usr/share/doc/* /usr/share/man/*
COPY --from=build /opt/skyshield/bin/ /opt/skyshield/bin/
COPY --from=build /usr/bin/fast-discovery-server /usr/local/bin/fast-discovery-server
RUN useradd --system --create-home --home-dir /home/skyshield --uid 10001 skyshield \
 && mkdir -p /data /etc/skyshield/qos /etc/skyshield/scenarios /etc/skyshield/pki && chown skyshield /data
ENV PATH=/opt/skyshield/bin:$PATH \
    SKYSHIELD_QOS_DIR=/etc/skyshield/qos
USER skyshield
WORKDIR /data
ENTRYPOINT ["skyshield"]
CMD ["--help"]
