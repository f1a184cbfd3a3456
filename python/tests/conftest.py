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


def _only_loopback() -> bool:
    """Whether this process's network namespace has no interface but an up loopback."""
    import socket
    names = [name for _, name in socket.if_nameindex()]
    if names != ["lo"]:
        return False
    with open("/sys/class/net/lo/operstate") as f:
        state = f.read().strip()
    # A namespace's loopback reads "unknown" once up ("down" before `ip link set lo up`).
    return state != "down"


@pytest.fixture(scope="session")
def ray_cluster(tmp_path_factory):
    """A local Ray cluster of 2 CPUs (`ray start --head`), its address; stopped at the end.

    Ray binds to the machine's external address whatever it is told, so every cluster of the
    tests runs in a network namespace of its own with only loopback (python/netns does
    `unshare --net` and `ip link set lo up`): no test traffic leaves the machine. Outside one
    the Ray tests fail, they do not skip. HOME is a scratch folder holding the cluster's auth
    token (`ray get-auth-token --generate`)."""
    if not _only_loopback():
        pytest.fail("the Ray tests run in a network namespace with only loopback: run "
                    "python/netns PYTHON -m pytest python/tests (unshare --net), not pytest directly")
    import sys
    scratch = tmp_path_factory.mktemp("ray")
    os.environ["HOME"] = str(scratch)
    ray_cli = [sys.executable, "-c", "import sys, ray.scripts.scripts as s; sys.argv[0] = 'ray'; s.main()"]
    subprocess.run([*ray_cli, "get-auth-token", "--generate"], check=True, capture_output=True)
    start = subprocess.run([*ray_cli, "start", "--head", "--num-cpus", "2", "--port", "6379",
                            "--temp-dir", str(scratch / "tmp"), "--include-dashboard=false",
                            "--disable-usage-stats"], capture_output=True, text=True)
    if start.returncode != 0:
        pytest.fail(f"ray start failed: {start.stderr[-2000:]}")
    address = "127.0.0.1:6379"
    os.environ["RAY_ADDRESS"] = address
    try:
        yield address
    finally:
        import ray
        if ray.is_initialized():
            ray.shutdown()
        subprocess.run([*ray_cli, "stop", "--force"], capture_output=True)
