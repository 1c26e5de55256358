"""Editor responsiveness under load: ``GET /api/state`` latency while 50 heavy previews are in flight.

Run: python benchmarks/bench_editor_load.py [--previews 50] [--src PATH]

Starts ``lfw setup``'s app under uvicorn in a child process (``--src``: the
``src`` folder of the lfw to measure, e.g. another checkout's, to compare
before and after), sends ``--previews`` concurrent ``POST /api/preview`` of a
heavy spec (64 GHOSTS elements of 20 ghosts each, 960 px wide) and, while
they run, ``GET /api/state`` every 0.1 s. Prints the state latencies
(median, max) and what the previews got (200 / 503 counts, slowest answer).
"""
from __future__ import annotations

import argparse
import http.client
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

HEAVY = {"elements": [{"type": "GHOSTS", "ghosts_count": 20, "scale_x": 2.0, "scale_y": 2.0, "ghosts_seed": k}
                      for k in range(64)]}
SERVER = """
import sys, uvicorn
from lfw.editor.server import create_app
from lfw.spec import load_spec
app = create_app(load_spec("default"), save_path=sys.argv[2] + "/s.json", width=1920, height=1080,
                 upload_dir=sys.argv[2] + "/u")
uvicorn.run(app, host="127.0.0.1", port=int(sys.argv[1]), log_level="error")
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _request(port: int, method: str, path: str, body: bytes | None = None, timeout: float = 120):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    t0 = time.perf_counter()
    try:
        conn.request(method, path, body=body, headers={"Content-Type": "application/json"} if body else {})
        r = conn.getresponse()
        r.read()
        return r.status, time.perf_counter() - t0
    except OSError:
        return None, time.perf_counter() - t0
    finally:
        conn.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--previews", type=int, default=50)
    ap.add_argument("--src", default=str(Path(__file__).resolve().parents[1] / "src"))
    args = ap.parse_args()
    port = _free_port()
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "PYTHONPATH": args.src}
        server = subprocess.Popen([sys.executable, "-c", SERVER, str(port), tmp], env=env)
        try:
            for _ in range(300):
                if _request(port, "GET", "/api/state", timeout=2)[0] == 200:
                    break
                time.sleep(0.1)
            body = json.dumps({"spec": HEAVY, "width": 960}).encode()
            _, one = _request(port, "POST", "/api/preview", body)
            state_idle = statistics.median(_request(port, "GET", "/api/state")[1] for _ in range(10))
            results: list = []
            threads = [threading.Thread(target=lambda: results.append(_request(port, "POST", "/api/preview", body)))
                       for _ in range(args.previews)]
            for t in threads:
                t.start()
            time.sleep(0.3)
            probes = []
            while any(t.is_alive() for t in threads):
                probes.append(_request(port, "GET", "/api/state"))
                time.sleep(0.1)
            for t in threads:
                t.join()
        finally:
            server.terminate()
            server.wait(timeout=30)
    lat = [s for code, s in probes if code == 200]
    codes = [code for code, _ in results]
    print(f"lfw at {args.src}: one heavy preview alone {one:.2f} s; /api/state idle {state_idle * 1000:.1f} ms")
    print(f"{args.previews} concurrent heavy previews: {codes.count(200)} x 200, {codes.count(503)} x 503, "
          f"{sum(c not in (200, 503) for c in codes)} other; slowest answer {max(s for _, s in results):.2f} s")
    if lat:
        print(f"/api/state during the load ({len(lat)} probes, {len(probes) - len(lat)} failed): median "
              f"{statistics.median(lat) * 1000:.1f} ms, max {max(lat) * 1000:.1f} ms")


if __name__ == "__main__":
    main()
