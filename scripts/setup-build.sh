#!/usr/bin/env bash
# Create .venv-build with the pinned build tools of tools/build-requirements.txt
# (cargo-zigbuild and zig, for FMU binaries that run on glibc 2.17 and later);
# again only when the requirements change.
set -euo pipefail
cd "$(dirname "$0")/.."
req=tools/build-requirements.txt
stamp=.venv-build/.requirements.sha
want=$(sha256sum "$req" | cut -d' ' -f1)
if [[ -x .venv-build/bin/cargo-zigbuild && -f $stamp && $(cat "$stamp") == "$want" ]]; then
  exit 0
fi
python3 -m venv .venv-build
.venv-build/bin/python -m pip install --quiet --disable-pip-version-check -r "$req"
echo "$want" > "$stamp"
