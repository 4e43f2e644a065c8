import os
import pathlib
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
FMU_DIR = TARGET / "fmu"


def fmu_path(name):
    p = FMU_DIR / f"{name}.fmu"
    if not p.is_file():
        pytest.fail(f"{p} missing: run `cargo xtask package` first (the test command does)")
    return str(p)
