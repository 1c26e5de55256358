"""Pool workers exit when the ``lfw gen`` parent dies, however it dies (kill -9 included)."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.conftest import lfw_env

pytestmark = pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads children from /proc")


def _children(pid: int) -> set[int]:
    """Live (not zombie) processes whose parent is ``pid``."""
    found = set()
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        fields = stat.rsplit(")", 1)[1].split()
        if int(fields[1]) == pid and fields[0] != "Z":
            found.add(int(entry.name))
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _wait_for(predicate, seconds: float):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    return predicate()


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_no_worker_outlives_a_killed_gen_parent(tmp_path, sig):
    out = tmp_path / "out"
    workers: set[int] = set()
    parent = subprocess.Popen([sys.executable, "-m", "lfw.cli.main", "gen", "-s", "400", "-o", str(out),
                               "-rx", "320", "-ry", "200", "--workers", "2", "--seed", "1"],
                              env=lfw_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        # a cold kernel cache compiles first
        workers = _wait_for(lambda: _children(parent.pid) if len(_children(parent.pid)) >= 2 else set(), 180)
        assert workers, "the run never started its two workers"
        _wait_for(lambda: any(out.glob("lf_*.jpg")), 60)  # the workers are rendering
        parent.send_signal(sig)
        parent.wait(timeout=30)
        gone = _wait_for(lambda: not any(_alive(w) for w in workers), 10)
        assert gone, f"workers {sorted(w for w in workers if _alive(w))} outlived their parent"
    finally:
        if parent.poll() is None:
            parent.kill()
            parent.wait()
        for w in workers:  # a failed run leaves no orphans behind either
            if _alive(w):
                os.kill(w, signal.SIGKILL)


def test_the_watchdog_ends_a_process_whose_parent_is_gone():
    code = ("import os, time\n"
            "from lfw.dataset.orphans import start_watchdog\n"
            "start_watchdog(os.getppid() + 10**6, interval=0.05)\n"  # a parent it never had: gone at once
            "time.sleep(30)\n")
    run = subprocess.run([sys.executable, "-c", code], env=lfw_env(), timeout=20)
    assert run.returncode == 1
