"""Same seed -> same bytes for 1 worker, 2 worker processes and a Dask LocalCluster."""
import cv2
import numpy as np
import pytest

from lfw.cli.main import main

W, H = 96, 64


def make_sources(folder, n=6):
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(2)
    for i in range(n):
        img = rng.integers(0, 160, (H, W, 3), dtype=np.uint8)
        cv2.circle(img, (10 + 12 * i, 20 + 4 * i), 3, (255, 255, 255), -1)
        cv2.imwrite(str(folder / f"p{i}.jpg"), img)
    return folder


def tree_bytes(folder):
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


ARGS = ["--pairs", "--seed", "11", "--lights", "1-3", "--origin", "auto"]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    root = tmp_path_factory.mktemp("par")
    src = make_sources(root / "src")
    assert main(["gen", "-s", str(src), "-o", str(root / "w1"), "--workers", "1"] + ARGS) == 0
    return root, src, tree_bytes(root / "w1")


def test_two_workers_give_identical_bytes(reference):
    root, src, ref = reference
    assert main(["gen", "-s", str(src), "-o", str(root / "w2"), "--workers", "2"] + ARGS) == 0
    got = tree_bytes(root / "w2")
    assert len(ref) == 6 * 4 + 1
    assert got.keys() == ref.keys()
    for name in ref:
        assert got[name] == ref[name], name


def test_black_runs_identical_for_worker_counts(tmp_path):
    base = ["gen", "-s", "5", "-rx", str(W), "-ry", str(H), "--seed", "4", "--lights", "2"]
    assert main(base + ["-o", str(tmp_path / "a"), "--workers", "1"]) == 0
    assert main(base + ["-o", str(tmp_path / "b"), "--workers", "2"]) == 0
    assert tree_bytes(tmp_path / "a") == tree_bytes(tmp_path / "b")


@pytest.mark.slow
def test_dask_local_cluster_gives_identical_bytes(reference):
    distributed = pytest.importorskip("distributed")
    root, src, ref = reference
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", scheduler_port=0, dashboard_address=None) as cluster:
        code = main(["gen", "-s", str(src), "-o", str(root / "dask"), "--scheduler",
                     cluster.scheduler_address] + ARGS)
    assert code == 0
    assert tree_bytes(root / "dask") == ref


def test_unreachable_scheduler_is_a_clear_error(tmp_path, capsys, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr("lfw.dataset.runner.DASK_CONNECT_TIMEOUT", 1.0)
    src = make_sources(tmp_path / "src", n=1)
    code = main(["gen", "-s", str(src), "-o", str(tmp_path / "o"), "--scheduler", "tcp://127.0.0.1:9"])
    assert code == 2
    err = capsys.readouterr().err
    assert "lfw gen: error: cannot reach the Dask scheduler at tcp://127.0.0.1:9" in err
    assert "Traceback" not in err
