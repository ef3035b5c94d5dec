#!/usr/bin/env bash
# Makes the base image `debian:bookworm-slim` locally from the Debian mirror (debootstrap --variant=minbase and
# `docker import`), for machines where no registry is reachable; where one is, `docker pull debian:bookworm-slim`
# does the same. Idempotent: does nothing when the image exists. Needs root (debootstrap) and a running engine.
# Usage: deploy/docker/base.sh [MIRROR]   (default: the first URI of /etc/apt/sources.list.d/debian.sources, or
#                                          http://deb.debian.org/debian)
set -euo pipefail
image="debian:bookworm-slim"
if docker image inspect "$image" >/dev/null 2>&1; then
  echo "base.sh: $image exists"
  exit 0
fi
mirror="${1:-}"
if [ -z "$mirror" ] && [ -f /etc/apt/sources.list.d/debian.sources ]; then
  mirror="$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources)"
fi
mirror="${mirror:-http://deb.debian.org/debian}"
command -v debootstrap >/dev/null || { echo "base.sh: debootstrap is missing (apt-get install debootstrap)" >&2; exit 2; }
rootfs="$(mktemp -d)"
trap 'rm -rf "$rootfs"' EXIT
debootstrap --variant=minbase bookworm "$rootfs" "$mirror" > /dev/null
# What the slim image leaves out: caches and documentation.
rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/* "$rootfs"/usr/share/doc/* "$rootfs"/usr/share/man/*
tar -C "$rootfs" -c . | docker import - "$image" > /dev/null
echo "base.sh: made $image from $mirror"
