# Shared fixtures of the Python tests (run by ctest: PYTHONPATH is the build's python/ folder,
# APFC_SOURCE_DIR the source tree, APFC_CLI the `apfc` executable).
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("APFC_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(
                                os.path.abspath(__file__)))))
CLI = os.environ.get("APFC_CLI", "")


def scenario_path(name):
    return os.path.join(SOURCE_DIR, "scenarios", name)


@pytest.fixture
def cli():
    """Runs `apfc ARGS`; returns the CompletedProcess (text)."""
    if not CLI:
        pytest.skip("no apfc executable in this build (APFC_BUILD_APPS=OFF)")

    def call(*args):
        return subprocess.run([CLI, *args], capture_output=True, text=True)

    return call
