"""The repository stands alone: no tracked file cites a place outside the
clone — no relative path that climbs out of the repository and no notes
kept beside it. Absolute system paths that a script uses on purpose
(`/etc/munge`) are not citations."""

import os
import re
import subprocess

from conftest import ROOT

# What no file of the project may name.
FORBIDDEN = [
    (re.compile(r"\b(modelling|modeling) notes\b|\bthe notes\b|\bnotes section\b|\bnotes'", re.I),
     "notes outside the clone (the project's account is docs/modelling-data.md)"),
]
RELATIVE = re.compile(r"(?<![\w.])((?:\.\./)+)([\w.\-/]*)")
THIS_TEST = "tests/python/test_self_contained.py"


def tracked():
    out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True)
    for name in out.stdout.decode().split("\0"):
        if not name or name == THIS_TEST:
            continue
        p = ROOT / name
        try:
            text = p.read_text()
        except (UnicodeDecodeError, FileNotFoundError, IsADirectoryError):
            continue
        yield name, text


def test_no_tracked_file_cites_a_place_outside_the_clone():
    found = []
    root = os.path.realpath(ROOT)
    for name, text in tracked():
        for n, line in enumerate(text.split("\n"), 1):
            for pat, what in FORBIDDEN:
                if pat.search(line):
                    found.append(f"{name}:{n}: {what}: {line.strip()[:120]}")
            for m in RELATIVE.finditer(line):
                target = os.path.normpath(os.path.join(root, os.path.dirname(name), m.group(1) + m.group(2)))
                if not (target == root or target.startswith(root + os.sep)):
                    found.append(f"{name}:{n}: relative path leaving the clone: {m.group(0)}")
    assert not found, "\n".join(found)


def test_the_data_account_is_in_every_fmu():
    import zipfile
    from conftest import fmu_path
    doc = (ROOT / "docs" / "modelling-data.md").read_bytes()
    for name in ["dp_plant", "dp_controller", "dp_controller_modern"]:
        with zipfile.ZipFile(fmu_path(name)) as z:
            assert z.read("resources/modelling-data.md") == doc, name
            sources = z.read("resources/SOURCES.md").decode()
            assert "modelling-data.md" in sources, name
