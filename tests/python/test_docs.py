"""Every command in README.md and docs/*.md runs as written (issue 12 item 14).

The documents give commands in fenced blocks with a language:
- ``sh``: run with bash (``set -euo pipefail``) after the ``export`` lines
  of the file's earlier sh blocks, from a fresh copy of the repository root
  (symbolic links to every entry but ``out/``, so the outputs a document
  writes land in a fresh ``out/`` and an earlier run's results never get in
  the way, as on a clean clone);
- ``python``: run with this venv's Python from the same folder;
- ``toml``: parsed (a fragment of a scenario must be valid TOML);
- ``text``: output shown, not run;
- ``bash slurm-array`` / ``bash slurm-submit`` / ``bash level3-slurm``: the cluster jobs, run by
  scripts/slurm-test.sh on a one-node Slurm (part of the test command);
- ``<lang> skip: <reason>``: cannot run here, said so in the document.

Anything else fails the test: a block without a language, a skip without a
reason, or an indented (unfenced) code block the test cannot tell from prose.
"""
import os
import pathlib
import re
import subprocess
import sys
import tomllib

import pytest

from conftest import ROOT

DOCS = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
RUN_ELSEWHERE = {"slurm-array", "slurm-submit", "level3-slurm"}


def blocks(path):
    """(line, info, text) of every fenced block; indented code blocks are errors."""
    out, lines, i = [], path.read_text().split("\n"), 0
    prev_blank = True
    while i < len(lines):
        line = lines[i]
        if line.startswith("```"):
            info, start, body = line[3:].strip(), i + 1, []
            i += 1
            while i < len(lines) and not lines[i].startswith("```"):
                body.append(lines[i])
                i += 1
            out.append((start, info, "\n".join(body) + "\n"))
            prev_blank = False
        elif line.startswith("    ") and prev_blank and line.strip() and not re.match(r"\s*([-*|]|\d+\.)\s", line):
            out.append((i + 1, "<indented>", line))
        else:
            prev_blank = line.strip() == ""
        i += 1
    return out


ALL = [(p, line, info, text) for p in DOCS for (line, info, text) in blocks(p)]


def test_every_block_says_what_it_is():
    bad = []
    for p, line, info, _ in ALL:
        name = f"{p.relative_to(ROOT)}:{line}"
        words = info.split(maxsplit=1)
        if info == "<indented>":
            bad.append(f"{name}: an indented code block (fence it with a language)")
        elif not words:
            bad.append(f"{name}: a block without a language")
        elif len(words) > 1 and not words[1].startswith("skip:") and words[1] not in RUN_ELSEWHERE:
            bad.append(f"{name}: unknown marker {words[1]!r}")
        elif len(words) > 1 and words[1].startswith("skip:") and not words[1][5:].strip():
            bad.append(f"{name}: a skip without a reason")
        elif words[0] not in {"sh", "bash", "python", "toml", "text", "yaml"}:
            bad.append(f"{name}: language {words[0]!r} (sh, python, toml, text; skip: for others)")
    assert not bad, "\n".join(bad)


def env():
    e = dict(os.environ)
    e["PATH"] = f"{ROOT / '.venv' / 'bin'}:{e['PATH']}"
    e.pop("CARGO_TARGET_DIR", None)
    e.pop("DP_MASTER", None)
    return e


def runnable():
    """(id, path, line, kind, text, prelude) of every block the test runs."""
    out = []
    for p in DOCS:
        exports = []
        for line, info, text in blocks(p):
            words = info.split(maxsplit=1)
            if not words or len(words) > 1:
                continue
            if words[0] == "sh":
                out.append((f"{p.name}:{line}", p, line, "sh", text, "\n".join(exports)))
                exports += [l for l in text.split("\n") if l.startswith("export ")]
            elif words[0] in ("python", "toml"):
                out.append((f"{p.name}:{line}", p, line, words[0], text, ""))
    return out


RUNNABLE = runnable()


def test_the_blocks_that_cannot_run_here_are_named():
    skipped = [(p.name, line, info) for p, line, info, _ in ALL if "skip:" in info]
    print("skipped by name:\n" + "\n".join(f"  {n}:{l}: {i}" for n, l, i in skipped))
    # The test command itself, the long report, the long Level 3 study, the
    # Windows build and the Kubernetes manifest; nothing else is skipped.
    assert len(skipped) == 5, skipped
    elsewhere = [info for _, _, info, _ in ALL if info.split(maxsplit=1)[1:] and info.split(maxsplit=1)[1] in RUN_ELSEWHERE]
    assert len(elsewhere) == 3, "the Slurm blocks scripts/slurm-test.sh runs"


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    """The repository root as a clean clone sees it: every entry but out/."""
    d = tmp_path_factory.mktemp("docs-clone")
    for e in ROOT.iterdir():
        if e.name != "out":
            (d / e.name).symlink_to(e)
    return d


@pytest.mark.parametrize("bid,path,line,kind,text,prelude", RUNNABLE, ids=[r[0] for r in RUNNABLE])
def test_documented_block_runs(bid, path, line, kind, text, prelude, clone):
    where = f"{path.relative_to(ROOT)}:{line}"
    if kind == "toml":
        tomllib.loads(text)
        return
    if kind == "sh":
        cmd = ["bash", "-euo", "pipefail", "-c", prelude + "\n" + text]
    else:
        cmd = [sys.executable, "-c", text]
    r = subprocess.run(cmd, cwd=clone, env=env(), capture_output=True, text=True, timeout=600)
    out = r.stdout + r.stderr
    assert r.returncode == 0, f"{where}: exit {r.returncode}\n{text}\n--- output (tail):\n{out[-3000:]}"
    # A documented command prints what a person reads, not a flood
    # (the libcosim snippet once printed 273,730 lines).
    assert out.count("\n") < 400, f"{where}: {out.count(chr(10))} lines of output"
