#!/usr/bin/env bash
# The project's test command: installs what the tests need (Debian packages,
# a Python venv with pinned packages), builds and packages the FMUs, and runs
# every test (Rust and Python). Run from anywhere: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# Debian packages: libclang-dev for the `fmi` crate's bindgen (cross-validation).
need=()
dpkg -s libclang-dev >/dev/null 2>&1 || need+=(libclang-dev)
# valgrind: memcheck of the C ABI (random call sequences, instantiate/free cycles).
command -v valgrind >/dev/null 2>&1 || need+=(valgrind)
if ((${#need[@]})); then
  echo "== installing Debian packages: ${need[*]}"
  if [[ $(id -u) -eq 0 ]]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
  else
    sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
  fi
fi

# The master's cache of unpacked FMUs inside the work tree, not in $HOME:
# the tests leave nothing outside the clone (and start from an empty cache
# on a fresh one).
export DP_MASTER_CACHE="$PWD/target/fmu-cache"

echo "== Python venv (tests/python/requirements.txt)"
scripts/setup-python.sh

echo "== formatting and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release --quiet -- -D warnings

echo "== build tools venv (cargo-zigbuild, zig: tools/build-requirements.txt)"
scripts/setup-build.sh

echo "== build and package the FMUs (release, glibc 2.17 baseline), build the master"
cargo xtask package
cargo build --release -q -p dp-master

echo "== model descriptions in modelDescription/ match the code"
cargo xtask check-md

echo "== Rust tests"
cargo test --workspace --release

echo "== C ABI under valgrind memcheck (reduced sizes; full: DP_CALL_SEQ_ROUNDS=20 DP_CYCLES=1000)"
bin=$(cargo test --release -p dp-tests --test call_sequences --no-run 2>&1 \
  | grep -o 'target/release/deps/call_sequences-[0-9a-f]*' | head -1)
DP_CALL_SEQ_ROUNDS="${DP_CALL_SEQ_ROUNDS:-3}" DP_CYCLES="${DP_CYCLES:-200}" \
  valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
  "$bin" --test-threads=1

echo "== Python tests (fmpy, libcosim, pythonfmu; every documented command: test_docs.py)"
export DP_MASTER="$PWD/target/release/dp-master"
.venv/bin/python -m pytest -q tests/python

echo "== a campaign on a one-node Slurm (docs/campaigns.md's job array and collect job)"
scripts/slurm-test.sh
