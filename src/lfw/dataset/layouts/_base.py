"""The output-layout protocol (:class:`Layout`) and the encoders layouts share."""
from __future__ import annotations

from collections.abc import Callable
from pathlib import PurePath
from typing import ClassVar

from lfw.io.images import encode_rgb
from lfw.options import OptionError
from lfw.pipeline import RenderRequest
from lfw.workspace import Workspace

#: a file's whole contents: its bytes, or a function returning them (called when it is written)
Payload = bytes | bytearray | memoryview | Callable[[], bytes | bytearray | memoryview]

#: options that add files to a layout that takes them (``--hdr``, ``--components``, ``--gt-light``)
EXTRAS = ("hdr", "components", "gt_light")


class Layout:
    """What one output layout writes for a sample, declared in one module.

    A layout module defines a subclass and ``LAYOUT = <Subclass>()``; the
    table :data:`lfw.dataset.layouts.LAYOUTS` lists them. To add a layout:
    write ``lfw/dataset/layouts/<name>.py`` (set ``name`` and whatever
    defaults differ; implement :meth:`files` and :meth:`payloads`, and
    :meth:`request`, :meth:`check`, :meth:`log_fields` or
    :meth:`fingerprint` where the defaults do not fit) and add one line to
    ``LAYOUTS``. The CLI's ``--layout`` choices, the library's ``layout=``,
    planning, the workers, resume and temp-file cleanup all read it from there.

    ``options`` below is the run's :class:`lfw.dataset.plan.GenOptions`
    (``options.flare`` the :class:`lfw.options.FlareOptions`); ``rendered`` a
    :class:`lfw.dataset.sample.Rendered`.

    Declarations (class attributes):

    * ``name``: the ``--layout`` value;
    * ``size``: default (width, height) px of samples on black;
    * ``origin``: default origin (an :func:`lfw.options.parse_origin` value);
    * ``formats``: formats of the flared image, the first the default;
    * ``png_level``: default PNG compression (0 stored ... 9);
    * ``from_folder``: whether it can flare a folder of sources (else only N on black);
    * ``extras``: which of :data:`EXTRAS` it takes;
    * ``folders``: every folder it may write files in (cleaned of killed writes on resume);
    * ``unnamed``: its records and fingerprint name no layout (``paper``: they predate the setting);
    * ``transfers``: the 8-bit curves it can write (:mod:`lfw.color.transfer`), the first the default;
    * ``sharded``: it writes tar shards of ``shard_size`` samples (:mod:`lfw.dataset.shards`), not files;
    * ``no_light``: what comes out black when the spec has no LIGHT_SOURCE element (None: nothing).
    """

    name: ClassVar[str]
    size: ClassVar[tuple[int, int]] = (1920, 1080)
    origin: ClassVar[str] = "random"
    formats: ClassVar[tuple[str, ...]] = ("jpg", "png")
    png_level: ClassVar[int] = 1
    from_folder: ClassVar[bool] = True
    extras: ClassVar[tuple[str, ...]] = ()
    folders: ClassVar[tuple[str, ...]] = ()
    unnamed: ClassVar[bool] = False
    transfers: ClassVar[tuple[str, ...]] = ("srgb",)
    sharded: ClassVar[bool] = False
    no_light: ClassVar[str | None] = None

    def check(self, options, source: PurePath | None = None) -> None:
        """:class:`~lfw.options.OptionError` when ``options`` do not fit this layout
        (``source``: the folder the run flares, None for images on black)."""
        refused = [name for name in EXTRAS if getattr(options, name) and name not in self.extras]
        if refused:
            one = len(refused) == 1
            raise OptionError(tuple(refused), f"add{'s' * one} files to training pairs: use "
                                              f"{'it' if one else 'them'} with {{pairs}}")
        if options.fmt not in self.formats:
            raise OptionError("layout", f"{self.name} writes {' or '.join(f.upper() for f in self.formats)} "
                                        f"files; drop {{fmt}} {options.fmt}")
        if options.transfer not in self.transfers:
            raise OptionError("transfer", f"{options.transfer} sets the curve of a flare library: use it with "
                                          "{layout} flare7k")
        if options.shard_size is not None and not self.sharded:
            raise OptionError("shard_size", "sets the samples per tar shard: use it with {layout} webdataset")
        if options.shard_size is not None and (isinstance(options.shard_size, bool) or
                                               not isinstance(options.shard_size, int) or options.shard_size < 1):
            raise OptionError("shard_size", f"must be a positive integer, got {options.shard_size!r}")
        if source is not None and not self.from_folder:
            raise OptionError("layout", f"{self.name} makes images on black: give {{source}} N (a number "
                                        f"of images), not the folder {source}")

    def layered(self, options) -> bool:
        """True when a sample needs its flare split by component (one layered render)."""
        return False

    def request(self, options) -> RenderRequest:
        """What the render must produce for :meth:`payloads`."""
        return RenderRequest(mode=options.flare.mode, layers=self.layered(options), keep_flare=False)

    def out_name(self, stem: str, fmt: str) -> str:
        """The flared image's file name for the source ``<stem>.*``."""
        return f"{stem}_lf.{fmt}"

    def files(self, out_name: str, options, gt_suffix: str = ".png") -> dict[str, str]:
        """Role -> path relative to the output folder; always has ``input`` (the log's ``file_name``).

        ``gt_suffix``: the suffix of a gt/ file copied from the source (:meth:`gt_file`).
        """
        raise NotImplementedError

    def gt_file(self, options, source_file: bytes | None) -> tuple[str, bytes] | None:
        """(suffix, bytes) of a source file that stands as a file of the sample, or None."""
        return None

    def payloads(self, rendered, options, files: dict[str, str],
                 workspace: Workspace | None = None) -> dict[str, Payload]:
        """Role -> payload (:data:`Payload`) for every role of ``files``; stored PNGs are
        laid out in ``workspace`` (:mod:`lfw.workspace`) when given."""
        raise NotImplementedError

    def writes_png(self, options) -> bool:
        """True when some file of a sample is a PNG (the log then records ``png_level``)."""
        return options.fmt == "png"

    def log_fields(self, options) -> dict:
        """Fields this layout adds to each log record (after the run's format and quality)."""
        return {}

    def fingerprint(self, options) -> dict:
        """Settings this layout adds to the run fingerprint (:mod:`lfw.dataset.record`);
        by default its name (unless ``unnamed``)."""
        return {} if self.unnamed else {"layout": self.name}


def image_payload(get_rgb: Callable, suffix: str, quality: int = 95, png_level: int = 1,
                  workspace: Workspace | None = None, name: str = "png") -> Payload:
    """A payload encoding the uint8 RGB image ``get_rgb()`` as ``suffix`` (.png/.jpg), when written
    (a stored PNG in ``workspace``'s array ``name``)."""
    return lambda: encode_rgb(get_rgb(), suffix, quality, png_level, workspace=workspace, name=name)


def suffix_of(path: str) -> str:
    """``.png`` of ``input/a.png``."""
    return PurePath(path).suffix
