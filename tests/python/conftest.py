"""Fixtures for the Python module's tests: the uwbsim CLI of the same build, and a scratch folder."""
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    """Runs the build's `uwbsim` (UWBSIM_BIN, set by ctest) and returns the CompletedProcess."""
    binary = os.environ.get("UWBSIM_BIN")
    if not binary or not os.access(binary, os.X_OK):
        pytest.fail("UWBSIM_BIN must name the build's uwbsim executable (ctest sets it)")

    def run(*args, check=True):
        r = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"uwbsim {' '.join(map(str, args))} exited {r.returncode}: {r.stderr}")
        return r

    return run
