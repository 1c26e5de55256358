"""lfw.workspace: a worker's arrays are reused by name; library calls get fresh arrays nothing else writes."""
import numpy as np

from lfw.dataset.worker import worker_workspace
from lfw.pipeline import RenderRequest, render_sample
from lfw.render import render_canvas
from lfw.spec import load_spec, sample_spec
from lfw.workspace import Workspace, empty


def test_an_array_is_reused_by_name_until_its_size_changes():
    ws = Workspace()
    a = ws.array("x", (4, 5), np.uint8)
    assert ws.array("x", (4, 5), np.uint8) is a
    assert ws.array("x", (4, 6), np.uint8) is not a and ws.array("y", (4, 6), np.uint8) is not ws.array("x", (4, 6), np.uint8)
    assert ws.array("x", 20, np.uint16).shape == (20,) and ws.names() == ["x", "y"]


def test_without_a_workspace_every_array_is_fresh():
    a, b = empty(None, "x", (3, 3), np.float32), empty(None, "x", (3, 3), np.float32)
    assert a is not b and not np.shares_memory(a, b)


def flares():
    spec = sample_spec(load_spec("lf_spark"), 5)
    return [(spec, (60.0, 40.0))]


def test_library_renders_keep_their_results_when_rendering_again():
    """Two fused --pairs passes without a workspace: the first's outputs are untouched by the second."""
    from lfw.pairs_pass import pair_files_onto
    target = np.full((64, 96, 3), 40, np.uint8)
    first = pair_files_onto(render_canvas(flares(), 96, 64), target)
    kept = [np.copy(a) for a in first]
    pair_files_onto(render_canvas([(sample_spec(load_spec("default"), 2), (10.0, 10.0))], 96, 64), target)
    assert all(np.array_equal(a, b) for a, b in zip(first, kept))


def test_a_workspace_gives_the_same_pixels_and_holds_the_pass_arrays():
    from lfw.pairs_pass import pair_files_onto
    target = np.full((64, 96, 3), 40, np.uint8)
    fresh = pair_files_onto(render_canvas(flares(), 96, 64), target)
    ws = Workspace()
    for _ in range(2):  # the second time on reused arrays
        reused = pair_files_onto(render_canvas(flares(), 96, 64, ws), target)
        assert all(np.array_equal(a, b) for a, b in zip(fresh, reused))
    assert {"pairs.image", "pairs.mask", "pairs.codes"} <= set(ws.names())


def test_each_worker_thread_has_its_own_workspace():
    import threading
    mine, seen = worker_workspace(), []
    thread = threading.Thread(target=lambda: seen.append(worker_workspace()))
    thread.start()
    thread.join()
    assert worker_workspace() is mine and seen[0] is not mine


def test_render_sample_with_a_workspace_writes_the_stored_flare_file_into_it():
    ws = Workspace()
    sample = _sample()
    request = RenderRequest(keep_flare=False, flare16="stored")
    out = render_sample(sample, None, request, ws)
    again = render_sample(sample, None, request)
    assert bytes(out.flare16[0]) == bytes(again.flare16[0]) and "png.flare" in ws.names()


def _sample():
    from lfw.pipeline import draw_sample, load_template
    return draw_sample(load_template("lf_spark"), 3, 96, 64)


def test_render_flare_with_a_workspace_gives_the_same_layer_and_a_fresh_array_each_call():
    from lfw import render_flare
    spec = sample_spec(load_spec("lf_spark"), 4)
    ws = Workspace()
    plain = render_flare(spec, 96, 64, (70.0, 20.0))
    first = render_flare(spec, 96, 64, (70.0, 20.0), workspace=ws)
    second = render_flare(spec, 96, 64, (30.0, 40.0), workspace=ws)
    assert first.tobytes() == plain.tobytes()
    assert not np.shares_memory(first, second)  # the result is never a work array
    assert first.tobytes() == plain.tobytes()  # rendering again did not touch the first result
    assert ws.names()  # the pass's work arrays were taken from the workspace
