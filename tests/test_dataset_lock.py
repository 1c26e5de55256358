"""One run per output folder: a second run is refused naming the first; a killed run's lock is taken over."""
import json
import subprocess
import sys
import time

import pytest

from lfw.cli.main import main
from lfw.dataset.lock import LOCK_NAME, OutputLock, OutputLocked
from tests.conftest import lfw_env


def _gen(out, seed, count=300, size=("160", "100")):
    return [sys.executable, "-m", "lfw.cli.main", "gen", "-s", str(count), "-o", str(out), "-rx", size[0],
            "-ry", size[1], "--workers", "1", "--seed", str(seed)]


def _wait_for(predicate, seconds):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and not predicate():
        time.sleep(0.05)
    return predicate()


def test_a_second_run_into_a_busy_folder_is_refused_and_the_log_stays_the_first_runs(tmp_path):
    out = tmp_path / "out"
    first = subprocess.Popen(_gen(out, 1), env=lfw_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    try:
        assert _wait_for(lambda: any(out.glob("lf_*.jpg")), 120), "the first run never wrote an image"
        second = subprocess.run(_gen(out, 2), env=lfw_env(), capture_output=True, text=True, timeout=120)
        assert second.returncode == 2
        assert f"in use by another lfw gen run (PID {first.pid}" in second.stderr
        assert "Traceback" not in second.stderr
        _, err = first.communicate(timeout=300)
    finally:
        if first.poll() is None:
            first.kill()
            first.wait()
    assert first.returncode == 0, err
    records = [json.loads(line) for line in (out / "metadata.jsonl").read_text().splitlines()]
    assert len(records) == 300 and {r["root_seed"] for r in records} == {1}
    assert sorted(r["file_name"] for r in records) == sorted(p.name for p in out.glob("lf_*.jpg"))
    assert not (out / LOCK_NAME).exists()


def test_two_simultaneous_library_locks_exclude_each_other(tmp_path):
    with OutputLock(tmp_path), pytest.raises(OutputLocked, match=r"PID \d+ on "):
        OutputLock(tmp_path).acquire()
    with OutputLock(tmp_path) as again:  # released: free for the next run
        assert again.stale is None


def test_a_killed_runs_lock_is_recognised_and_taken_over(tmp_path, capsys):
    out = tmp_path / "out"
    run = subprocess.Popen(_gen(out, 3), env=lfw_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        assert _wait_for(lambda: any(out.glob("lf_*.jpg")), 120)
    finally:
        run.kill()
        run.wait()
    owner = json.loads((out / LOCK_NAME).read_text())
    assert owner["pid"] == run.pid
    assert main(["gen", "-s", "300", "-o", str(out), "-rx", "160", "-ry", "100", "--workers", "1",
                 "--seed", "3"]) == 0
    err = capsys.readouterr().err
    assert f"took over {out} from a run that was stopped (PID {run.pid}" in err
    assert len((out / "metadata.jsonl").read_text().splitlines()) == 300
    assert not (out / LOCK_NAME).exists()
