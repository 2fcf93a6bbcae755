#!/usr/bin/env bash
# Installs the Debian packages fehybrid needs to build and test, only those that are
# missing, so `make run` and `make test` work on a fresh machine with nothing by hand.
set -eu
pkgs="build-essential pkg-config libsuitesparse-dev libopenblas-dev liblapacke-dev
      libfftw3-dev libsqlite3-dev libarpack2-dev libmumps-seq-dev calculix-ccx gmsh python3"
# tools a single target needs on top (make fuzz: FUZZ_PKGS=clang)
pkgs="$pkgs ${FUZZ_PKGS:-}"
missing=""
for p in $pkgs; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "install-deps: installing$missing" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing >&2
