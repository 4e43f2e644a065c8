#!/usr/bin/env bash
# The main job: build and package the FMUs, then run the default scenario
# (the paper's storm, one hour) and print where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-build.sh
cargo xtask package
cargo build --release -q -p dp-master -p dp-studies
./target/release/dp-master run scenarios/storm.toml --out out/storm "$@"
