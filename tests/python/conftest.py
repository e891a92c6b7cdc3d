"""Where the tests find the bis command, the sources and a scratch folder
(set by ctest: the python.pytest test of tests/CMakeLists.txt)."""
import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def source_dir() -> pathlib.Path:
    return pathlib.Path(os.environ["BIS_SOURCE_DIR"])


@pytest.fixture(scope="session")
def bis_command():
    """Runs the bis binary; returns (exit code, stdout, stderr)."""
    binary = os.environ["BIS_BINARY"]

    def run(*args: str):
        p = subprocess.run([binary, *map(str, args)], capture_output=True,
                           text=True, check=False)
        return p.returncode, p.stdout, p.stderr

    return run
