#!/usr/bin/env bash
# The project's test command: installs what the tests need (Debian packages,
# a Python venv with pinned packages), builds and packages the FMUs, and runs
# every test (Rust and Python). Run from anywhere: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# Debian packages: libclang-dev for the `fmi` crate's bindgen (cross-validation).
need=()
dpkg -s libclang-dev >/dev/null 2>&1 || need+=(libclang-dev)
if ((${#need[@]})); then
  echo "== installing Debian packages: ${need[*]}"
  if [[ $(id -u) -eq 0 ]]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
  else
    sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
  fi
fi

echo "== Python venv (tests/python/requirements.txt)"
scripts/setup-python.sh

echo "== formatting and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release --quiet -- -D warnings

echo "== build and package the FMUs (release), build the master"
cargo xtask package
cargo build --release -q -p dp-master

echo "== model descriptions in modelDescription/ match the code"
cargo xtask check-md

echo "== Rust tests"
cargo test --workspace --release

echo "== Python tests (fmpy, libcosim, pythonfmu)"
export DP_MASTER="$PWD/target/release/dp-master"
.venv/bin/python -m pytest -q tests/python
