"""lfw.jit: the first run with an empty kernel cache says once that it compiles."""
import subprocess
import sys

import pytest

from lfw.jit import COMPILE_MESSAGE
from tests.conftest import lfw_env

pytest.importorskip("numba")

SCRIPT = """
import numpy as np
from lfw.color import encode
from lfw.io import pngruns
assert encode.compiled() is not None and encode.compiled() is not None
pngruns_compiled = getattr(pngruns, "compiled", None)
if pngruns_compiled:
    pngruns_compiled()
encode.encode_srgb8(np.zeros((2, 2, 3), np.float32))
"""


@pytest.mark.slow
def test_an_empty_kernel_cache_prints_the_compile_message_once(tmp_path):
    env = {**lfw_env(), "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    env.pop("LFW_NO_NUMBA", None)
    first = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, env=env, timeout=600)
    assert first.returncode == 0, first.stderr
    assert first.stderr.count(COMPILE_MESSAGE) == 1, first.stderr
    again = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, env=env, timeout=600)
    assert again.returncode == 0, again.stderr
    assert COMPILE_MESSAGE not in again.stderr
