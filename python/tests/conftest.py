"""Shared set-up of the Python tests: where hdi, the sources, the shared cases and a scratch folder are (ctest sets
HDI_EXE, HDI_SOURCE_DIR, HDI_SHARED_DIR, HDI_TEST_TMP and PYTHONPATH; run by hand, the release build is used)."""
import os
import shutil
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("HDI_SOURCE_DIR", os.path.abspath(os.path.join(HERE, "..", "..")))
BUILD = os.path.join(SOURCE, "build", "release")
if "HDI_EXE" not in os.environ:  # by hand: the release build's module and hdi
    sys.path.insert(0, os.path.join(BUILD, "python"))
HDI = os.environ.get("HDI_EXE", os.path.join(BUILD, "apps", "hdi"))
SHARED = os.environ.get("HDI_SHARED_DIR", os.path.abspath(os.path.join(SOURCE, "..", "shared")))
if not os.path.isdir(SHARED):  # a git worktree one level deeper (../../shared)
    SHARED = os.path.abspath(os.path.join(SOURCE, "..", "..", "shared"))
REFERENCE = os.path.join(SHARED, "cases", "tfc3", "reference-output")
TFC3 = os.path.join(SOURCE, "examples", "tfc3")
TFC3_DYNAMIC = os.path.join(SOURCE, "examples", "tfc3-dynamic")


@pytest.fixture
def scratch(request):
    """A fresh folder per test, under the build tree when ctest runs it (kept for a look after a failure)."""
    base = os.environ.get("HDI_TEST_TMP")
    if base is None:
        import tempfile
        base = os.path.join(tempfile.gettempdir(), "hdisim-python-tests")
    path = os.path.join(base, request.node.module.__name__, request.node.name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def hdi(*args, check=True):
    """Runs the hdi command; returns the completed process."""
    p = subprocess.run([HDI, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"hdi {' '.join(args)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    return p
