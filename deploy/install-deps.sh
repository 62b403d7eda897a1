#!/usr/bin/env bash
# Installs mudcrack's build and runtime dependencies from Debian 12 packages.
# Idempotent: installs only what is missing, runs `apt-get update` at most once.
set -euo pipefail

# Every package the project needs, in one place.
PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev                     # linear algebra (small fixed-size vectors)
  libhdf5-dev hdf5-tools            # result.h5 snapshots and checkpoints (C and C++ API)
  libgrpc++-dev libgrpc-dev protobuf-compiler-grpc   # service, grpc_cpp_plugin (and grpc_python_plugin)
  libprotobuf-dev protobuf-compiler # case schema, JSON form of cases
  grpc-proto                        # grpc.health.v1 protos
  golang-github-gogo-googleapis-dev # google/rpc/{status,error_details}.proto
  libsqlite3-dev                    # job store
  libspdlog-dev libfmt-dev          # logging
  libgtest-dev libgmock-dev         # tests
  libbenchmark-dev                  # tests/benchmark
  libcli11-dev                      # command-line parsing
  nlohmann-json3-dev                # summary.json, --json output
  libcpp-httplib-dev                # dashboard HTTP endpoint
  libjs-chart.js                    # the dashboard page's plots (Chart.js, compiled into mudcrackd: no CDN)
  chromium chromium-driver python3-selenium  # the dashboard's browser test (headless Chromium driven by Selenium)
  libpng-dev zlib1g-dev             # crack-map PNGs
  libnlopt-dev libnlopt-cxx-dev     # calibration: derivative-free bounded optimisers (Subplex et al.)
  libssl-dev                        # token hashing (SHA-256), optional TLS
  openssl                           # the TLS test makes its self-signed certificate with the openssl binary
  python3-numpy python3-matplotlib  # report and study plots; the Python client's example plot
  python3-grpcio python3-protobuf   # the Python client (python/mudcrack) and its generated stubs
  python3-pandas                    # the Python client's time series and break events as DataFrames
  python3-pytest                    # the Python client's tests (tests/python)
  slurm-wlm munge                   # the Slurm executor's integration tests: a one-node cluster (deploy/slurm-test-cluster.sh)
  ccache                            # compiler cache (CMake uses it as the launcher when present)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
