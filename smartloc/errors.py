"""Every error smartloc raises on purpose.

User errors (bad files, bad options, bad plugin output) derive from :class:`UserError`; the CLI
prints them without a traceback and exits with status 2. Each carries enough context to fix the
problem: the file, the line and column or the element id, what is wrong and a hint.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

__all__ = [
    "AnalysisLimitError",
    "ConfigError",
    "Diagnostic",
    "EngineError",
    "FileAccessError",
    "FormulaError",
    "InputFileError",
    "InvalidMarkingError",
    "LemSetFileError",
    "LivelockError",
    "MapFileError",
    "NetFileError",
    "OutputFileError",
    "PluginError",
    "PluginOutputError",
    "SmartlocError",
    "TransitionNotEnabledError",
    "UnboundedNetError",
    "UnknownNameError",
    "UserError",
]


@dataclass(frozen=True)
class Diagnostic:
    """One problem found in an input file.

    Attributes:
        message: What is wrong, in one sentence.
        file: The file the problem is in, as the user named it (``None`` for in-memory input).
        line: 1-based line number, when known.
        column: 1-based column number, when known.
        path: Key path inside the document, e.g. ``("transitions", 2, "in", "P7")``.
        hint: How to fix it (a did-you-mean, the expected type, ...), or ``""``.
        element: The id of the net element concerned, when there is one.
    """

    message: str
    file: str | None = None
    line: int | None = None
    column: int | None = None
    path: tuple[str | int, ...] = field(default_factory=tuple)
    hint: str = ""
    element: str | None = None

    @property
    def location(self) -> str:
        """``file:line:column`` with whatever parts are known."""
        parts = [self.file or "<input>"]
        if self.line is not None:
            parts.append(str(self.line))
            if self.column is not None:
                parts.append(str(self.column))
        return ":".join(parts)

    @property
    def dotted_path(self) -> str:
        """The key path as ``transitions[2].in.P7``."""
        out = ""
        for part in self.path:
            if isinstance(part, int):
                out += f"[{part}]"
            else:
                out += ("." if out else "") + str(part)
        return out

    def format(self) -> str:
        """Render as ``file:line:col: path: message (hint: ...)``."""
        text = f"{self.location}: "
        if self.path:
            text += f"{self.dotted_path}: "
        text += self.message
        if self.hint:
            text += f" (hint: {self.hint})"
        return text

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready mapping of the diagnostic."""
        return {
            "file": self.file,
            "line": self.line,
            "column": self.column,
            "path": self.dotted_path,
            "message": self.message,
            "hint": self.hint,
            "element": self.element,
        }


class SmartlocError(Exception):
    """Base class of every error smartloc raises on purpose."""


class UserError(SmartlocError):
    """An error caused by the user's input; shown without a traceback (CLI exit status 2)."""


class InputFileError(UserError):
    """A file could not be read or parsed; holds every problem found, each located."""

    def __init__(self, diagnostics: Sequence[Diagnostic], summary: str | None = None) -> None:
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        if summary is None:
            n = len(self.diagnostics)
            first = self.diagnostics[0].file if self.diagnostics else None
            summary = f"{first or '<input>'}: {n} problem{'s' if n != 1 else ''} found"
        self.summary = summary
        super().__init__(self.render())

    def render(self) -> str:
        """The summary line followed by one line per diagnostic."""
        return "\n".join([self.summary, *(d.format() for d in self.diagnostics)])

    @classmethod
    def single(
        cls,
        message: str,
        *,
        file: str | None = None,
        line: int | None = None,
        column: int | None = None,
        hint: str = "",
        path: Iterable[str | int] = (),
        element: str | None = None,
    ) -> InputFileError:
        """Build an error holding one diagnostic."""
        return cls(
            [
                Diagnostic(
                    message=message,
                    file=file,
                    line=line,
                    column=column,
                    hint=hint,
                    path=tuple(path),
                    element=element,
                )
            ]
        )


class NetFileError(InputFileError):
    """A net file (YAML or PNML) is invalid."""


class ConfigError(InputFileError):
    """A robot configuration, world or scenario file is invalid."""


class MapFileError(InputFileError):
    """A map file (ROS map YAML and its image, wean.dat, a map image) is invalid."""


class LemSetFileError(InputFileError):
    """A LEM set file (``smartloc lem build`` output, ``.npz``) is missing, damaged or too old."""


class FormulaError(NetFileError):
    """A property formula is malformed or names an unknown place, transition or event."""


class PluginError(UserError):
    """A plugin is broken: bad hook implementation, bad options model, missing provider.

    The message names the plugin, the hook and the argument concerned.
    """


class PluginOutputError(PluginError):
    """A plugin returned malformed output (a NaN pose, a covariance of the wrong shape, ...).

    The runtime isolates it: it becomes a fault event (``LocalizerFault``) and a fault record.
    """


class OutputFileError(UserError):
    """An output file was not written: it exists (and overwriting was not asked) or is unwritable.

    Nothing already on disk is changed when this is raised.
    """


class FileAccessError(UserError):
    """The operating system refused to read or write a file the user named.

    A folder on the path is missing or is a file, permission is denied, the disk is full. The
    CLI turns any such ``OSError`` that names its file into this error (exit status 2).
    """

    def __init__(self, filename: str, reason: str) -> None:
        self.filename = filename
        self.reason = reason
        super().__init__(
            f"{filename}: {reason} (hint: check the path - every folder on it must exist and"
            " be a folder you may read and write)"
        )

    @classmethod
    def from_os_error(cls, exc: OSError) -> FileAccessError:
        """Wrap an ``OSError`` that carries a file name."""
        return cls(str(exc.filename), exc.strerror or str(exc))


class UnknownNameError(UserError, LookupError):
    """A place, transition or event name the net does not have (the message has a did-you-mean)."""


class InvalidMarkingError(UserError, ValueError):
    """A marking given by the user is invalid (negative tokens, wrong length, over capacity)."""


class AnalysisLimitError(UserError):
    """An analysis outgrew a limit the user can raise (tableau rows, nodes, ...).

    Attributes:
        hint: Which option raises the limit or skips the analysis.
    """

    def __init__(self, message: str, *, hint: str = "") -> None:
        self.hint = hint
        super().__init__(message + (f" (hint: {hint})" if hint else ""))


class UnboundedNetError(UserError):
    """The net is unbounded, so its reachability graph is infinite.

    Attributes:
        witnesses: One ``(place, prefix, pump, exact)`` per unbounded place: firing ``prefix``
            (from the initial marking) and then ``pump`` over and over adds tokens to
            ``place`` each round (transition ids). When ``exact`` is False the sequence needs
            tokens that earlier witnesses pump: repeat those pumps enough times first.
    """

    def __init__(
        self,
        witnesses: Sequence[tuple[str, Sequence[str], Sequence[str], bool]],
        net: str = "",
    ) -> None:
        self.witnesses: tuple[tuple[str, tuple[str, ...], tuple[str, ...], bool], ...] = tuple(
            (p, tuple(pre), tuple(pump), bool(exact)) for p, pre, pump, exact in witnesses
        )
        places = ", ".join(w[0] for w in self.witnesses)
        lines = [
            f"net {net + ' ' if net else ''}is unbounded (Karp-Miller coverability): places"
            f" {places} can grow without limit, so the reachability graph is infinite;"
            " add capacities or the missing consuming arcs"
        ]
        for p, pre, pump, exact in self.witnesses:
            lines.append(
                f"  {p}: fire [{' '.join(pre)}] then repeat [{' '.join(pump)}]"
                + ("" if exact else " (after repeating the pumps above often enough)")
            )
        super().__init__("\n".join(lines))


class EngineError(SmartlocError):
    """A violation of the Petri-net engine semantics."""


class TransitionNotEnabledError(EngineError):
    """A transition was fired in a marking where it is not enabled."""

    def __init__(self, transition: str, reason: str) -> None:
        self.transition = transition
        self.reason = reason
        super().__init__(f"transition {transition!r} is not enabled: {reason}")


class LivelockError(EngineError):
    """The closure of immediate transitions did not terminate.

    Attributes:
        cycle: The transition ids of the repeating firing cycle.
    """

    def __init__(self, cycle: Sequence[str], bound: int) -> None:
        self.cycle: tuple[str, ...] = tuple(cycle)
        self.bound = bound
        super().__init__(
            "livelock: immediate transitions keep firing in the cycle "
            + " -> ".join(self.cycle)
            + f" (closure stopped after {bound} firings); give one of them an event or an"
            " inhibitor arc so the closure terminates"
        )
