"""Output layout: which files a sample writes, writing them, checking they exist.

Paper layout (default): one image per sample, ``<stem>_lf.<fmt>`` or
``lf_0000.<fmt>``, in the output folder.

Paired layout (``--pairs``), one file per folder with the same stem:

* ``input/<stem>.<fmt>`` the flared image (8-bit sRGB; flare-only on black);
* ``gt/<stem>.<fmt>``    the clean source at the same size (black on black);
* ``flare/<stem>.png``   the flare layer alone, **16-bit sRGB-encoded** PNG:
  ``linear_to_srgb(clip(flare, 0, 1)) * 65535``. For ``--composite linear``,
  ``input == encode_srgb8(decode_srgb8(gt) + srgb_to_linear(flare / 65535))``
  up to rounding (clipping the layer at 1 loses nothing: the sum clips too);
* ``mask/<stem>.png``    8-bit single-channel light-core mask, 255 where the
  flare alone saturates (linear luminance >= 1), else 0.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from lfw.atomicio import write_file_set
from lfw.colorspace import encode_srgb16
from lfw.imageio import encode_image

PAIR_FOLDERS = ("input", "gt", "flare", "mask")


def sample_files(sample, pairs: bool) -> dict[str, str]:
    """Role -> path relative to the output folder (always has ``input``)."""
    if not pairs:
        return {"input": sample.out_name}
    stem = Path(sample.out_name).stem
    return {"input": f"input/{sample.out_name}", "gt": f"gt/{sample.out_name}",
            "flare": f"flare/{stem}.png", "mask": f"mask/{stem}.png"}


def make_folders(output: Path, pairs: bool) -> None:
    """Create the output folder (and the pair folders); OSError if impossible."""
    output.mkdir(parents=True, exist_ok=True)
    if pairs:
        for name in PAIR_FOLDERS:
            (output / name).mkdir(exist_ok=True)


def sample_payloads(output: Path, files: dict[str, str], rendered, options) -> list[tuple[Path, object]]:
    """(path, encoder) for every file of a sample (every role of ``files``), ``input`` last.

    Encoders are called one at a time while the set is written, so only one
    encoded file is held in memory. A new layer joins the set by adding its
    role to :func:`sample_files` and its encoder to :func:`_encoders`.
    """
    encoders = _encoders(rendered, options)
    roles = [r for r in files if r != "input"] + ["input"]
    return [(output / files[role], encoders[role](Path(files[role]).suffix)) for role in roles]


def _encoders(rendered, options) -> dict:
    """Role -> (suffix -> function returning the file's bytes)."""
    from lfw.lights import light_mask

    def image(get_rgb, quality=95):
        return lambda suffix: (lambda: encode_image(get_rgb(), suffix, quality))

    def clean():
        return rendered.clean if rendered.clean is not None else np.zeros_like(rendered.image)

    return {"input": image(lambda: rendered.image, options.quality),
            "gt": image(clean, options.quality),
            "flare": image(lambda: encode_srgb16(rendered.flare)),
            "mask": image(lambda: light_mask(rendered.flare))}


def write_sample(output: Path, files: dict[str, str], rendered, options) -> None:
    """Write a sample's files as one atomic set: all present, or none.

    Raises :class:`~lfw.atomicio.FileWriteError` (an OSError) naming the
    file whose write failed; nothing of the sample is left behind.
    """
    write_file_set(sample_payloads(Path(output), files, rendered, options))


def record_files(record: dict) -> list:
    """Every file a log record names: ``file_name`` and each ``*_file_name``."""
    return [record.get("file_name")] + [v for k, v in record.items()
                                        if k.endswith("_file_name") and k != "file_name"]


def files_present(output: Path, record: dict) -> bool:
    """True when every file a log record names exists (the whole set with pairs)."""
    return all(isinstance(n, str) and (output / n).is_file() for n in record_files(record))
