"""Pictures of nets: Graphviz DOT text (pure Python), and SVG/PNG through the ``dot`` program.

Drawing conventions:

- places are circles; their tokens are drawn as dots (up to :attr:`RenderOptions.max_dots`)
  or as a count; marked places are shaded; the place id, its label (optional) and its actions
  are written under the circle;
- transitions are boxes: event-labelled ones white with the event name, immediate ones
  dark grey; a non-zero priority is shown as ``prio N``;
- input and output arcs are arrows, read arcs dashed lines without arrowhead, inhibitor arcs
  end in a small circle; weights above 1 label the arc.

Example:
    >>> from smartloc.net.model import Net
    >>> net = Net.model_validate({"format": 1, "places": [{"id": "A", "tokens": 1}],
    ...     "transitions": [{"id": "t", "event": "Go", "read": ["A"]}]})
    >>> dot = net_to_dot(net)
    >>> 'style=dashed' in dot and 'arrowhead=none' in dot
    True
"""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Mapping
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import OutputFileError, UserError
from smartloc.net.model import Net

__all__ = [
    "RENDER_FORMATS",
    "GraphvizNotFoundError",
    "RenderOptions",
    "net_to_dot",
    "render_net",
]

#: Output formats by file suffix.
RENDER_FORMATS: dict[str, str] = {".dot": "dot", ".gv": "dot", ".svg": "svg", ".png": "png"}


class GraphvizNotFoundError(UserError):
    """The Graphviz ``dot`` program is needed (SVG/PNG output) but not installed."""


class RenderOptions(BaseModel):
    """How a net is drawn.

    Attributes:
        rankdir: Graphviz layout direction (``LR`` left to right, ``TB`` top to bottom).
        show_labels: Write place and transition labels (the long descriptions).
        show_actions: Write the place actions under the places.
        max_dots: Up to this many tokens are drawn as dots, more as a number.
        label_width: Wrap labels at about this many characters.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    rankdir: str = Field("LR", pattern="^(LR|TB|RL|BT)$", description="Layout direction.")
    show_labels: bool = Field(False, description="Write the long labels of places/transitions.")
    show_actions: bool = Field(True, description="Write place actions under the places.")
    max_dots: int = Field(4, ge=0, le=9, description="Most tokens drawn as dots (count).")
    label_width: int = Field(28, ge=8, description="Wrap labels at this width (characters).")


def _q(text: str) -> str:
    """A DOT double-quoted string; ``\\n`` in ``text`` becomes a centred line break."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"')
    return '"' + escaped.replace("\n", "\\n") + '"'


def _wrap(text: str, width: int) -> list[str]:
    import textwrap

    return textwrap.wrap(text, width=width) or [""]


def _tokens(n: int, max_dots: int) -> str:
    if n == 0:
        return " "
    if n <= max_dots:
        dots = "●" * n
        return dots if n <= 2 else dots[:2] + "\n" + dots[2:]
    return str(n)


def _action_text(options: Mapping[str, object]) -> list[str]:
    out = []
    for key, value in options.items():
        if isinstance(value, str):
            out.append(f"{key}: {value}")
        else:
            import json

            out.append(f"{key}: {json.dumps(value)}")
    return out


def net_to_dot(
    net: Net,
    marking: Mapping[str, int] | None = None,
    *,
    options: RenderOptions | None = None,
) -> str:
    """The Graphviz DOT text of a net.

    Args:
        net: The net.
        marking: Tokens to draw, ``{place: n}``; ``None`` draws the initial marking.
        options: Drawing options.

    Returns:
        A ``digraph`` in DOT syntax.
    """
    opt = options or RenderOptions()
    tokens = net.initial_tokens() if marking is None else dict(marking)
    lines = [
        f"digraph {_q(net.name or 'net')} {{",
        f"  rankdir={opt.rankdir};",
        '  graph [fontname="Helvetica", nodesep=0.35, ranksep=0.6, forcelabels=true];',
        '  node [fontname="Helvetica", fontsize=11];',
        '  edge [fontname="Helvetica", fontsize=10, arrowsize=0.7];',
    ]
    for p in net.places:
        n = tokens.get(p.id, 0)
        under = [p.id + (f" (cap {p.capacity})" if p.capacity is not None else "")]
        if opt.show_labels and p.label:
            under.extend(_wrap(p.label, opt.label_width))
        if opt.show_actions:
            under.extend(_action_text(net.actions.get(p.id, {})))
        fill = "#cfe8ff" if n else "white"
        tooltip = f"{p.id}: {p.label}" if p.label else p.id
        lines.append(
            f"  {_q('p:' + p.id)} [shape=circle, fixedsize=true, width=0.55,"
            f" style=filled, fillcolor={_q(fill)}, label={_q(_tokens(n, opt.max_dots))},"
            f" xlabel={_q(chr(10).join(under))}, tooltip={_q(tooltip)}];"
        )
    for t in net.transitions:
        text = [t.id]
        if t.event is not None:
            text.append(t.event)
        if t.priority:
            text.append(f"prio {t.priority}")
        if opt.show_labels and t.label:
            text.extend(_wrap(t.label, opt.label_width))
        style = (
            "style=filled, fillcolor=white"
            if t.event is not None
            else 'style=filled, fillcolor="#444444", fontcolor=white'
        )
        tooltip = f"{t.id}: {t.label}" if t.label else t.id
        lines.append(
            f"  {_q('t:' + t.id)} [shape=box, {style}, label={_q(chr(10).join(text))},"
            f" tooltip={_q(tooltip)}];"
        )
    for t in net.transitions:
        tn = _q("t:" + t.id)
        for pid, w in t.inputs.items():
            label = f", label={_q(str(w))}" if w > 1 else ""
            lines.append(f"  {_q('p:' + pid)} -> {tn} [{label.lstrip(', ')}];")
        for pid, w in t.outputs.items():
            label = f", label={_q(str(w))}" if w > 1 else ""
            lines.append(f"  {tn} -> {_q('p:' + pid)} [{label.lstrip(', ')}];")
        for pid, w in t.read.items():
            label = f", label={_q(str(w))}" if w > 1 else ""
            lines.append(
                f"  {_q('p:' + pid)} -> {tn}"
                f' [style=dashed, arrowhead=none, color="#555555"{label}];'
            )
        for pid, w in t.inhibit.items():
            label = f", label={_q(str(w))}" if w > 1 else ""
            lines.append(f'  {_q("p:" + pid)} -> {tn} [arrowhead=odot, color="#b00020"{label}];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def _atomic_write(target: Path, data: bytes) -> None:
    tmp = target.with_name(f".{target.name}.smartloc-tmp")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, target)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputFileError(f"{target}: cannot write the file: {exc.strerror}") from None


def render_net(
    net: Net,
    out: str | Path,
    *,
    marking: Mapping[str, int] | None = None,
    options: RenderOptions | None = None,
    force: bool = True,
) -> Path:
    """Draw a net into a ``.dot``/``.gv``, ``.svg`` or ``.png`` file (format by suffix).

    DOT output needs nothing else; SVG and PNG run Graphviz's ``dot`` program.

    Args:
        net: The net.
        out: The file to write; written atomically (nothing is left behind on failure).
        marking: Tokens to draw; ``None`` draws the initial marking.
        options: Drawing options.
        force: Overwrite an existing file.

    Returns:
        The file written.

    Raises:
        OutputFileError: Unknown suffix, the file exists and ``force`` is false, or it
            cannot be written.
        GraphvizNotFoundError: SVG/PNG asked and ``dot`` is not installed.
    """
    target = Path(out)
    fmt = RENDER_FORMATS.get(target.suffix.lower())
    if fmt is None:
        raise OutputFileError(
            f"{target}: cannot tell the picture format from the suffix"
            f" {target.suffix or '(none)'!r}; use .svg, .png or .dot"
        )
    if target.exists() and not force:
        raise OutputFileError(f"{target}: the file exists; pass --force to overwrite it")
    dot_text = net_to_dot(net, marking, options=options)
    if fmt == "dot":
        _atomic_write(target, dot_text.encode("utf-8"))
        return target
    exe = shutil.which("dot")
    if exe is None:
        raise GraphvizNotFoundError(
            f"writing {target.suffix} needs the Graphviz 'dot' program, which is not on PATH;"
            " install Graphviz (Debian/Ubuntu: `sudo apt-get install graphviz`, macOS:"
            " `brew install graphviz`, conda: `conda install graphviz`) or write a .dot file"
        )
    proc = subprocess.run(  # fixed argument list, no shell
        [exe, f"-T{fmt}"], input=dot_text.encode("utf-8"), capture_output=True, check=False
    )
    if proc.returncode != 0:
        message = proc.stderr.decode("utf-8", "replace").strip()
        raise OutputFileError(f"{target}: Graphviz dot failed: {message}")
    _atomic_write(target, proc.stdout)
    return target
