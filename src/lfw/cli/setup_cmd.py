"""``lfw setup``: start the browser flare editor (local web server)."""
from __future__ import annotations

import ipaddress
import socket
import threading
import time
from pathlib import Path

from lfw.cli.common import UsageError, add_size_options, add_spec_option, info, load_template, warn


def register(sub) -> None:
    p = sub.add_parser("setup", aliases=["editor"], help="compose a flare in the browser editor with live preview "
                                                        "(also: lfw editor)")
    add_spec_option(p, default=None)
    add_size_options(p)
    p.add_argument("--save", metavar="PATH",
                   help="where Save writes the spec (default: the --lf_params file, else ./flare.json)")
    p.add_argument("--port", type=int, default=8765, help="port (default 8765)")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1: this machine only)")
    p.add_argument("--no-browser", "--no_browser", dest="no_browser", action="store_true",
                   help="do not open a browser")
    p.set_defaults(func=run_setup)


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def save_path_for(args) -> Path:
    """``--save``, else the ``--lf_params`` file if it is one, else ./flare.json."""
    if args.save:
        path = Path(args.save)
    elif args.lf_params and Path(args.lf_params).is_file():
        path = Path(args.lf_params)
    else:
        path = Path("flare.json")
    if path.is_dir():
        raise UsageError(f"save path {path} is a folder; give a file name, e.g. {path / 'flare.json'}")
    if not path.resolve().parent.is_dir():
        raise UsageError(f"folder of save path {path} does not exist")
    return path.resolve()


def _check_port(host: str, port: int) -> None:
    if not 0 < port < 65536:
        raise UsageError(f"--port must be 1..65535, got {port}")
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind((host.strip("[]"), port))
        except OSError as exc:
            raise UsageError(f"cannot listen on {host}:{port} ({exc.strerror or exc}); "
                             "is another `lfw setup` running? try --port") from None


def run_setup(args) -> int:
    try:
        import uvicorn

        from lfw.editor.server import create_app
    except ImportError as exc:
        raise UsageError(f"the editor needs the 'editor' extras ({exc.name} is missing): "
                         "pip install 'lfw[editor]'") from None
    from lfw.io.images import read_rgb8
    from lfw.presets import DEFAULT_PRESET

    template = load_template(args.lf_params or DEFAULT_PRESET, args.strict)
    background = read_rgb8(args.ref_image) if args.ref_image else None
    save_path = save_path_for(args)
    loopback = is_loopback(args.host)
    _check_port(args.host, args.port)
    app = create_app(template, save_path=save_path, background=background,
                     width=args.res_x, height=args.res_y, check_host=loopback)
    if not loopback:
        warn(f"listening on {args.host}, not only this machine: anyone who can reach it can use the "
             "editor and overwrite the save file (there is no login)")
    host = args.host.strip("[]")
    url = f"http://{'[' + host + ']' if ':' in host else host}:{args.port}/"
    info(f"lfw setup: editing {args.lf_params or DEFAULT_PRESET + ' (preset)'}; Save writes {save_path}")
    info(f"lfw setup: uploaded textures go to {app.state.policy.upload_dir}")
    print(f"lfw setup: open {url}  (Ctrl+C to stop)", flush=True)
    server = uvicorn.Server(uvicorn.Config(app, host=host, port=args.port,
                                           log_level="warning", access_log=False))
    if not args.no_browser:
        threading.Thread(target=_open_when_up, args=(server, url), daemon=True).start()
    try:
        server.run()  # SIGTERM: uvicorn stops, then lfw.tempdirs' handler removes the upload folder
    finally:
        app.state.cleanup()
    return 0


def _open_when_up(server, url: str) -> None:
    import webbrowser
    for _ in range(100):
        if server.started:
            webbrowser.open(url)
            return
        time.sleep(0.1)
