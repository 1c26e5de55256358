"""--layout webdataset (lfw.dataset.shards): tar shards a tar reader and the webdataset package read back, resumable."""
import json
import os
import re
import subprocess
import sys
import tarfile
from pathlib import Path

import pytest

from lfw.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
ARGS = ["-lf", "default", "-rx", "48", "-ry", "32", "--seed", "5"]


def gen(*args):
    return main(["gen", *map(str, args), "--workers", "1"])


def members(path):
    with tarfile.open(path) as tar:
        return {m.name: tar.extractfile(m).read() for m in tar}


def photos(folder, n=3):
    import cv2
    import numpy as np
    folder.mkdir()
    rng = np.random.default_rng(1)
    for i in range(n):
        cv2.imwrite(str(folder / f"p{i}.png"), rng.integers(0, 200, (30, 40, 3), dtype=np.uint8))
    return folder


def test_shards_hold_the_pairs_files_byte_for_byte(tmp_path):
    src = photos(tmp_path / "src", n=5)
    assert gen("-s", src, "-o", tmp_path / "w", "--layout", "webdataset", "--shard-size", 2, "--hdr", *ARGS) == 0
    assert gen("-s", src, "-o", tmp_path / "p", "--pairs", "--png-level", 1, "--hdr", *ARGS) == 0
    shards = sorted((tmp_path / "w").glob("shard-*.tar"))
    assert [s.name for s in shards] == ["shard-000000.tar", "shard-000001.tar", "shard-000002.tar"]
    keys = []
    for shard in shards:
        got = members(shard)
        shard_keys = sorted({name.split(".")[0] for name in got})
        keys += shard_keys
        for key in shard_keys:
            assert {n for n in got if n.startswith(key + ".")} == {
                f"{key}.{r}" for r in ("input.png", "gt.png", "flare.png", "mask.png", "flare.exr", "json")}
            for role, folder in (("input.png", "input"), ("gt.png", "gt"), ("flare.png", "flare"),
                                 ("mask.png", "mask"), ("flare.exr", "flare_hdr")):
                ext = role.split(".")[1]
                assert got[f"{key}.{role}"] == (tmp_path / "p" / folder / f"{key}.{ext}").read_bytes(), (key, role)
            record = json.loads(got[f"{key}.json"])
            assert record["shard"] == shard.name and record["key"] == key
    assert keys == ["p0", "p1", "p2", "p3", "p4"]
    log = [json.loads(x) for x in (tmp_path / "w" / "metadata.jsonl").read_text().splitlines()]
    assert [r["key"] for r in log] == keys


KILL_AT_SHARD = """
import os, signal, sys
import lfw.dataset.shards as shards
real = shards._add
def add(tar, name, data):
    if name.startswith("lf_0005."):  # in shard 2, after a member of it went to disk
        os.kill(os.getpid(), signal.SIGKILL)
    real(tar, name, data)
shards._add = add
from lfw.cli.main import main
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.slow
def test_a_killed_run_resumes_to_the_same_bytes(tmp_path):
    common = ["gen", "-s", "8", "--layout", "webdataset", "--shard-size", "2", "--workers", "1", *ARGS]
    assert main([*common[:2], *common[2:], "-o", str(tmp_path / "whole")]) == 0
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    killed = subprocess.run([sys.executable, "-c", KILL_AT_SHARD, *common, "-o", str(tmp_path / "cut")],
                            env=env, capture_output=True, timeout=300)
    assert killed.returncode == -9
    cut = tmp_path / "cut"
    assert sorted(p.name for p in cut.glob("shard-*.tar")) == ["shard-000000.tar", "shard-000001.tar"]
    assert list(cut.glob(".shard-000002.tar.*.tmp"))  # what the kill left: a partial temporary, not a shard
    assert main([*common, "-o", str(cut)]) == 0
    assert not list(cut.glob(".*.tmp"))
    for name in ("shard-000000.tar", "shard-000001.tar", "shard-000002.tar", "shard-000003.tar"):
        assert (cut / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name
    assert (cut / "metadata.jsonl").read_bytes() == (tmp_path / "whole" / "metadata.jsonl").read_bytes()


def test_shards_of_other_settings_are_refused(tmp_path, capsys):
    out = tmp_path / "w"
    assert gen("-s", 2, "-o", out, "--layout", "webdataset", *ARGS) == 0
    assert gen("-s", 2, "-o", out, "--layout", "webdataset", *ARGS[:-1], "6") == 2
    assert "holds shards of another run" in capsys.readouterr().err


def test_two_workers_write_the_same_shards(tmp_path):
    args = ["gen", "-s", "6", "--layout", "webdataset", "--shard-size", "2", *ARGS]
    assert main([*args, "-o", str(tmp_path / "one"), "--workers", "1"]) == 0
    assert main([*args, "-o", str(tmp_path / "two"), "--workers", "2"]) == 0
    for shard in sorted((tmp_path / "one").glob("shard-*.tar")):
        assert shard.read_bytes() == (tmp_path / "two" / shard.name).read_bytes()


def test_shard_size_needs_the_webdataset_layout(tmp_path, capsys):
    assert gen("-s", 1, "-o", tmp_path / "o", "--pairs", "--shard-size", 3) == 2
    assert "use it with --layout webdataset" in capsys.readouterr().err


def docs_block(marker):
    text = (ROOT / "docs" / "datasets.md").read_text()
    found = re.search(re.escape(marker) + r".*?```python\n(.*?)```", text, re.S)
    assert found, f"no code block after {marker!r} in docs/datasets.md"
    return found.group(1)


def test_the_docs_webdataset_loader_reads_every_sample(tmp_path, monkeypatch):
    pytest.importorskip("webdataset")
    torch = pytest.importorskip("torch")
    monkeypatch.chdir(tmp_path)
    assert gen("-s", 5, "-o", "shards", "--layout", "webdataset", "--shard-size", 2, *ARGS) == 0
    scope = {}
    exec(compile(docs_block("<!-- test: webdataset-loader"), "docs/datasets.md", "exec"), scope)
    batches = list(scope["loader"])
    keys = sorted(k for b in batches for k in b["key"])
    assert keys == [f"lf_{i:04d}" for i in range(5)]
    import cv2
    import numpy as np
    for batch in batches:
        for key, flare, mask in zip(batch["key"], batch["flare"], batch["mask"]):
            shard = tmp_path / "shards" / f"shard-{int(key[3:]) // 2:06d}.tar"
            raw = cv2.imdecode(np.frombuffer(members(shard)[f"{key}.flare.png"], np.uint8), cv2.IMREAD_UNCHANGED)
            assert raw.dtype == np.uint16
            assert torch.equal(flare, torch.from_numpy(raw[:, :, ::-1].transpose(2, 0, 1).copy()).float() / 65535.0)
            assert mask.shape == (1, 32, 48)


def test_the_library_writes_the_same_shards_as_the_cli(tmp_path):
    from lfw.dataset import generate
    assert gen("-s", 3, "-o", tmp_path / "cli", "--layout", "webdataset", "--shard-size", 2, *ARGS) == 0
    report = generate(3, tmp_path / "lib", "default", seed=5, size=(48, 32), layout="webdataset", shard_size=2,
                      workers=1)
    assert report.written == 3
    for name in ("shard-000000.tar", "shard-000001.tar"):
        assert (tmp_path / "lib" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
