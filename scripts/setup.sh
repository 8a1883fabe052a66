#!/usr/bin/env bash
# Installs the Debian packages pipegrasp needs to build, run and test. Idempotent: when every
# package is already present it changes nothing and does not touch the network.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libfcl-dev libsuitesparse-dev libyaml-cpp-dev libsqlite3-dev sqlite3
  liburdfdom-dev liburdfdom-headers-dev liborocos-kdl-dev libassimp-dev libpagmo-dev
  libcli11-dev libspdlog-dev nlohmann-json3-dev libxxhash-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-jsonschema python3-yaml
  # The fault tests (strace: kill -9 at a chosen system call) and the fuzzing test (clang with
  # its libFuzzer and sanitizer runtimes).
  strace clang libclang-rt-14-dev
  # The Slurm test's one-node cluster (scripts/slurm-local.sh).
  slurm-wlm munge
  # report.html's 3D view inlines three.js and its OrbitControls; the report test renders it in
  # headless Chromium.
  libjs-three chromium
)

missing=()
for pkg in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}" >&2
  echo "setup: run as root (or install them with apt-get) and try again" >&2
  exit 1
fi

echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
# Another apt-get on the machine holds the dpkg lock for a while: wait for it rather than fail.
apt-get -o DPkg::Lock::Timeout=600 update -qq
apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}"
