"""The repository stands on its own: a user clones only it, so no file may read, link or name a
path beside the clone, cite notes that only the developers have, or point at the issue tracker
instead of a paper; and the case reference in docs/ is the one the schema generates."""
import os
import re
import subprocess
import sys

import pytest

from conftest import ROOT

# Built from pieces so that this file does not match itself.
FORBIDDEN = [re.escape(".." + "/shared"), re.escape("shared" + "/validation"), re.escape("shared" + "/tools"),
             *(re.escape(name + ".md") for name in ("PHYSICS", "TAICHI", "DESIGN", "STYLE")),
             "seed" + " paper", r"issue" + r" #\d"]
SKIPPED_DIRS = {".git", "out", "build", "__pycache__", ".pytest_cache"}


def tracked_files():
    """The files a clone holds: git's list where this is a checkout, else every file under ROOT."""
    try:
        listed = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True)
        return [name for name in listed.stdout.decode().split("\0") if name]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for folder, dirs, names in os.walk(ROOT):
            dirs[:] = [d for d in dirs if d not in SKIPPED_DIRS and not d.endswith(".egg-info")]
            files += [os.path.relpath(os.path.join(folder, n), ROOT) for n in names]
        return files


def offending_lines(files, patterns):
    pattern = re.compile("|".join(patterns))
    found = []
    for name in files:
        path = os.path.join(ROOT, name)
        if not os.path.isfile(path) or name.endswith(".png"):
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            found += [f"{name}:{k}: {line.strip()}" for k, line in enumerate(f, 1) if pattern.search(line)]
    return found


def test_no_file_names_a_path_outside_the_repository_or_private_notes():
    files = tracked_files()
    assert "README.md" in files and any(f.startswith("taichisph/") for f in files)
    found = offending_lines(files, FORBIDDEN)
    assert not found, "\n".join(found)


def test_the_check_catches_a_reference_beside_the_clone(tmp_path):
    """The check above, on a file that does what it forbids, reports it."""
    bad = tmp_path / "bad.py"
    bad.write_text('DATA = "' + ".." + "/sha" + 'red/validation/x.csv"\nok = 1\n')
    assert len(offending_lines([str(bad)], FORBIDDEN)) == 1


def test_the_case_reference_is_current():
    """docs/cases.md is what tools/gen_case_docs.py writes from the schema in taichisph/config/case.py;
    after a change to the schema, run `python tools/gen_case_docs.py`."""
    result = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "gen_case_docs.py"), "--check"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize("name", ["formulation.md", "cases.md", "validation.md", "performance.md", "geometry.md"])
def test_every_document_the_readme_links_exists(name):
    readme = open(os.path.join(ROOT, "README.md")).read()
    assert f"docs/{name}" in readme
    assert os.path.isfile(os.path.join(ROOT, "docs", name))
