"""Fixtures of the Python tests (run by CTest with PYTHONPATH at the build tree's package):
where the executables and the examples are, and a command runner."""
import os
import subprocess
import sys

import pytest

SOURCE = os.environ.get("ANCFDAE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("ANCFDAE_BIN_DIR", os.path.join(SOURCE, "build", "scenarios"))
EXAMPLES = os.path.join(SOURCE, "examples")


def executable(name):
    return os.path.join(BIN, name)


def run_command(args, **kwargs):
    """Runs args (a list; args[0] an executable's name) and returns the CompletedProcess."""
    return subprocess.run([executable(args[0])] + list(args[1:]), capture_output=True, text=True, **kwargs)


@pytest.fixture
def examples():
    return EXAMPLES


sys.path.insert(0, os.path.dirname(__file__))
