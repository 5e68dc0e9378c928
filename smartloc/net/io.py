"""Read and write net files by suffix: ``.yaml``/``.yml`` (YAML) and ``.pnml``/``.xml`` (PNML).

Every net read here is checked by :func:`smartloc.net.validate.check_net`, whatever its format,
so a PNML file gets the same semantic errors as a YAML one.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

from smartloc.errors import NetFileError, OutputFileError
from smartloc.net.model import Net
from smartloc.net.validate import ensure_valid
from smartloc.net.yaml_io import dump_net_yaml, load_net_yaml

__all__ = ["NET_SUFFIXES", "load_net", "save_net", "write_text_atomic"]

#: File suffixes read and written, and their format.
NET_SUFFIXES: dict[str, str] = {".yaml": "yaml", ".yml": "yaml", ".pnml": "pnml", ".xml": "pnml"}


def _format_of(path: Path) -> str:
    fmt = NET_SUFFIXES.get(path.suffix.lower())
    if fmt is None:
        raise NetFileError.single(
            f"unknown net file type {path.suffix or '(no suffix)'!r}",
            file=str(path),
            hint="name the file *.yaml or *.yml for YAML, *.pnml or *.xml for PNML",
        )
    return fmt


def load_net(path: str | Path, *, closure_checks: bool = True) -> Net:
    """Read a net file, choosing the format by suffix, and check it.

    Args:
        path: A ``.yaml``/``.yml`` or ``.pnml``/``.xml`` file.
        closure_checks: See :func:`smartloc.net.validate.check_net`; turn off to read plain
            P/T nets from other tools whose unlabelled transitions are not meant as immediate.

    Returns:
        The valid net; its name defaults to the file stem.

    Raises:
        NetFileError: Unknown suffix, missing or unreadable file, or an invalid net (every
            problem, located).
    """
    path = Path(path)
    if path.is_dir():
        found = [
            p
            for p in (*path.glob("*"), *path.glob("*/*"))
            if p.is_file() and p.suffix.lower() in NET_SUFFIXES
        ]
        # .xml is also any other XML (the MCC folders' verdict files): name the others first
        found.sort(key=lambda p: (p.suffix.lower() == ".xml", len(p.parts), p.as_posix()))
        inside = [p.relative_to(path).as_posix() for p in found]
        example = f" (here: {', '.join(inside[:3])}{', ...' if len(inside) > 3 else ''})"
        raise NetFileError.single(
            "is not a file: it is a folder",
            file=str(path),
            hint="give one net file"
            + (example if inside else "")
            + "; `smartloc verify` and `smartloc net check` take a folder and read the net"
            " files directly inside it",
        )
    fmt = _format_of(path)
    if not path.is_file():
        raise NetFileError.single(
            "file not found" if not path.exists() else "is not a file",
            file=str(path),
            hint="check the path and the current folder",
        )
    if fmt == "yaml":
        return load_net_yaml(path, closure_checks=closure_checks)
    from smartloc.net.pnml import load_pnml

    net = load_pnml(path, closure_checks=closure_checks)
    if not net.name:
        net = net.model_copy(update={"name": path.stem})
    return ensure_valid(net, str(path), closure_checks=closure_checks)


def save_net(net: Net, path: str | Path) -> Path:
    """Write a net to a file, choosing the format by suffix.

    Args:
        net: The net.
        path: A ``.yaml``/``.yml`` or ``.pnml``/``.xml`` file; its folder must exist.

    Returns:
        The path written.

    Raises:
        NetFileError: Unknown suffix.
        OutputFileError: The file cannot be written (an existing file is left unchanged).
    """
    path = Path(path)
    if _format_of(path) == "yaml":
        text = dump_net_yaml(net)
    else:
        from smartloc.net.pnml.writer import dump_pnml

        text = dump_pnml(net)
    write_text_atomic(path, text)
    return path


def write_text_atomic(path: Path, text: str) -> None:
    """Write a text file through a temporary file and a rename, so it is never half written.

    Raises:
        OutputFileError: The file cannot be written (nothing on disk is changed).
    """
    tmp = path.with_name(f".{path.name}.smartloc-tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):  # the folder may not exist at all
            tmp.unlink(missing_ok=True)
        raise OutputFileError(
            f"{path}: cannot write the file: {exc.strerror}; check that the folder exists"
            " and is writable"
        ) from None
