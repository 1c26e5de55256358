"""What one render of a spec may cost: an estimate of its peak memory and time, and the budget.

The estimate is an upper bound built from each element type's worst case
found by ``benchmarks/bench_worst_elements.py`` (time) and
``benchmarks/bench_memory.py`` (memory), scaled by the image's pixels: a
spec within it is within it whatever its ranges draw. Memory is bounded by
the canvas's design (:mod:`lfw.render.canvas`): the full-resolution patches
it keeps stay under its patch budget plus one frame, whatever the number of
elements, so the memory estimate grows with the image size and the largest
single element, not with the element count; time grows with both.

``lfw validate`` prints the estimate at the requested size; ``validate``,
``render`` and ``gen`` refuse a spec over :data:`TIME_BUDGET_S` or
:data:`MEMORY_BUDGET_BYTES` with a message giving the estimate.
"""
from __future__ import annotations

from dataclasses import dataclass

#: Estimated CPU seconds of one render at the requested size above which a spec is refused.
TIME_BUDGET_S = 120.0
#: Estimated peak memory of one render (bytes, the interpreter included) above which a spec is refused.
MEMORY_BUDGET_BYTES = 4 * 2 ** 30
#: What the interpreter, NumPy, OpenCV and the compiled kernels take before anything is drawn (bytes).
BASE_BYTES = 256 * 2 ** 20
#: Pixels the per-type tables below were measured at (1920 x 1080).
REFERENCE_PIXELS = 1920 * 1080

#: Element type -> worst CPU seconds of one element at 1920 x 1080 on one core (the slowest case found).
SECONDS = {"GLOW": 0.1, "STREAKS": 0.45, "GHOSTS": 0.1, "RING": 0.75, "SHIMMER": 0.3, "HOOP": 0.55,
           "IRIS": 0.5, "CAUSTIC": 0.1, "IMAGE": 0.1, "LENS_DIRT": 0.1, "DIFFRACTION": 0.25,
           "LENS_GHOSTS": 0.5, "LIGHT_SOURCE": 0.45, "VEILING_GLARE": 0.6, "SCATTER_STREAK": 1.0}
#: Element type -> most memory one element of it needs while it is drawn, in full frames
#: (width x height x 3 float32), its patches and work arrays included.
FRAMES = {"GLOW": 1, "STREAKS": 2, "GHOSTS": 1, "RING": 2, "SHIMMER": 2, "HOOP": 2, "IRIS": 2, "CAUSTIC": 1,
          "IMAGE": 1, "LENS_DIRT": 1, "DIFFRACTION": 1, "LENS_GHOSTS": 1, "LIGHT_SOURCE": 4,
          "VEILING_GLARE": 2, "SCATTER_STREAK": 12}
#: Frames any render needs besides the patches: the coarse levels and the final pass's output.
FIXED_FRAMES = 1.5


@dataclass(frozen=True)
class Estimate:
    """Estimated peak memory (bytes) and CPU time (seconds) of one render of a spec."""

    width: int
    height: int
    peak_bytes: int
    seconds: float

    def describe(self) -> str:
        return (f"estimated at {self.width}x{self.height}: peak memory {self.peak_bytes / 2 ** 20:,.0f} MB, "
                f"time {self.seconds:,.1f} s (budget {MEMORY_BUDGET_BYTES / 2 ** 30:g} GB, {TIME_BUDGET_S:g} s)")

    def problems(self) -> list[str]:
        """What is over the budget (empty when the spec is within it)."""
        out = []
        if self.seconds > TIME_BUDGET_S:
            out.append(f"the spec would take up to {self.seconds:,.0f} s of CPU a render at {self.width}x"
                       f"{self.height}, over the budget of {TIME_BUDGET_S:g} s: use fewer or cheaper elements "
                       "or a smaller image")
        if self.peak_bytes > MEMORY_BUDGET_BYTES:
            out.append(f"the spec would need up to {self.peak_bytes / 2 ** 30:,.1f} GB a render at {self.width}x"
                       f"{self.height}, over the budget of {MEMORY_BUDGET_BYTES / 2 ** 30:g} GB: use a "
                       "smaller image or leave out the largest element")
        return out


def estimate(template, width: int, height: int) -> Estimate:
    """Upper estimate of one render of ``template`` (a FlareTemplate) at ``width`` x ``height`` px."""
    from lfw.render.canvas import PATCH_BUDGET_BYTES
    pixels = int(width) * int(height)
    frame = pixels * 12
    shown = [e.type for e in template.elements if not _hidden(e)]
    seconds = sum(SECONDS.get(t, 1.0) for t in shown) * pixels / REFERENCE_PIXELS
    largest = max((FRAMES.get(t, 2) for t in shown), default=0)
    kept = min(sum(FRAMES.get(t, 2) for t in shown) * frame, PATCH_BUDGET_BYTES + frame)
    # kept patches (and the final pass's copy of them), the element being drawn, levels and output, textures
    peak = BASE_BYTES + 2 * kept + largest * frame + FIXED_FRAMES * frame + _texture_bytes(template)
    return Estimate(int(width), int(height), int(peak), float(seconds))


def check(template, width: int, height: int) -> Estimate:
    """The estimate; :class:`lfw.SpecError` (naming the spec and the estimate) when it is over the budget."""
    from lfw.spec import SpecError
    est = estimate(template, width, height)
    problems = est.problems()
    if problems:
        raise SpecError(problems, template.source)
    return est


def _hidden(element) -> bool:
    hide = element.values.get("hide", 0) if hasattr(element, "values") else 0
    return isinstance(hide, (int, float)) and bool(hide)


def _texture_bytes(template) -> int:
    """Decoded bytes of the spec's user textures (float32, 3 channels, with their mip levels),
    from their headers."""
    from lfw.io.limits import image_size
    from lfw.spec.parse import resolve_texture_path
    from lfw.spec.properties import element_props
    from lfw.spec.values import Choice
    from lfw.textures import is_builtin_texture
    seen: dict[str, int] = {}
    for element in template.elements:
        for key, prop in element_props(element.type).items():
            if prop.kind != "texture" or key not in element.values:
                continue
            value = element.values[key]
            names = value.options if isinstance(value, Choice) else value if isinstance(value, tuple) else (value,)
            for name in names:
                if not isinstance(name, str) or is_builtin_texture(name) or name in seen:
                    continue
                path = resolve_texture_path(name, template.base_dir)
                size = None
                if path is not None:  # no such file: validation names it
                    try:
                        with open(path, "rb") as f:
                            size = image_size(f.read(1 << 16))
                    except (OSError, TypeError):
                        size = None
                seen[name] = size[0] * size[1] * 16 if size else 0
    return sum(seen.values())
