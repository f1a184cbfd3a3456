import os
import shutil
import subprocess

import pytest


def _binary() -> str:
    """The CLI to compare with: $POLYROLL_BIN, else the workspace's release build."""
    path = os.environ.get("POLYROLL_BIN") or os.path.join(
        os.path.dirname(__file__), "..", "..", "target", "release", "polyroll")
    if not (os.path.exists(path) or shutil.which(path)):
        raise RuntimeError(f"no polyroll binary at {path}: cargo build --release, or set POLYROLL_BIN")
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI: (exit code, stdout, stderr)."""
    binary = _binary()

    def run(*args: str):
        p = subprocess.run([binary, *args], capture_output=True, text=True)
        return p.returncode, p.stdout, p.stderr

    return run
