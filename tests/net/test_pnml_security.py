"""Hostile PNML is refused before anything is expanded, fetched or executed."""

from __future__ import annotations

import ast
import pickle
import subprocess
import sys
from pathlib import Path
from xml.sax.saxutils import escape, unescape

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.errors import NetFileError
from smartloc.net.pnml import load_pnml, parse_pnml

BILLION_LAUGHS = b"""<?xml version="1.0"?>
<!DOCTYPE pnml [
  <!ENTITY lol "lol">
  <!ENTITY lol1 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
  <!ENTITY lol2 "&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;">
  <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
  <!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
  <!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">
  <!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;">
  <!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;">
  <!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;">
  <!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">
]>
<pnml><net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g">
<place id="p"><name><text>&lol9;</text></name></place></page></net></pnml>
"""

EXTERNAL_ENTITY = b"""<?xml version="1.0"?>
<!DOCTYPE pnml [<!ENTITY secret SYSTEM "file:///etc/passwd">]>
<pnml><net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g">
<place id="p"><name><text>&secret;</text></name></place></page></net></pnml>
"""

EXTERNAL_DTD = b"""<?xml version="1.0"?>
<!DOCTYPE pnml SYSTEM "http://example.invalid/pnml.dtd">
<pnml><net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"/></pnml>
"""

PARAMETER_ENTITY = b"""<?xml version="1.0"?>
<!DOCTYPE pnml [<!ENTITY % remote SYSTEM "http://example.invalid/x.dtd"> %remote;]>
<pnml/>
"""


def _write(tmp_path: Path, name: str, data: bytes) -> Path:
    path = tmp_path / name
    path.write_bytes(data)
    return path


@pytest.mark.parametrize(
    ("name", "data"),
    [
        ("bomb.pnml", BILLION_LAUGHS),
        ("xxe.pnml", EXTERNAL_ENTITY),
        ("dtd.pnml", EXTERNAL_DTD),
        ("param.pnml", PARAMETER_ENTITY),
    ],
)
def test_dtds_and_entities_are_refused(tmp_path: Path, name: str, data: bytes) -> None:
    path = _write(tmp_path, name, data)
    with pytest.raises(NetFileError) as info:
        load_pnml(path)
    text = str(info.value)
    assert str(path) in text
    assert "refused a document type declaration" in text
    assert "DOCTYPE" in text
    (diag,) = info.value.diagnostics
    assert diag.file == str(path) and diag.line == 2


def test_external_entity_content_never_appears(tmp_path: Path) -> None:
    with pytest.raises(NetFileError) as info:
        load_pnml(_write(tmp_path, "xxe.pnml", EXTERNAL_ENTITY))
    assert "root:" not in str(info.value)


class _Payload:
    """Unpickling this creates a file: the side effect an attacker would use."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self) -> tuple[object, tuple[str, str]]:
        return (open, (str(self.marker), "w"))


def _snakes_pickle_pnml(marker: Path) -> bytes:
    # SNAKES writes pickled tokens as <object type="pickle">repr(bytes)</object> and reads them
    # back with pickle.loads(ast.literal_eval(text)).
    payload = escape(repr(pickle.dumps(_Payload(marker))))
    return (
        (
            '<?xml version="1.0" encoding="utf-8"?>\n<pnml>\n <net id="N">\n  <place id="p">\n'
            "   <initialMarking><multiset><item><value>\n"
            f'    <object type="pickle">{payload}</object>\n'
            "   </value><multiplicity>1</multiplicity></item></multiset></initialMarking>\n"
            '  </place>\n  <transition id="t"/>\n </net>\n</pnml>\n'
        )
        .replace("&", "&amp;")
        .encode("utf-8")
    )


def test_the_pickle_payload_really_has_a_side_effect(tmp_path: Path) -> None:
    # Proves the next test is meaningful: decoding the embedded object the way SNAKES does
    # (ast.literal_eval, then pickle.loads) creates the marker file.
    marker = tmp_path / "proof"
    text = _snakes_pickle_pnml(marker).decode("utf-8")
    start = text.index('<object type="pickle">') + len('<object type="pickle">')
    embedded = unescape(text[start : text.index("</object>")])
    pickle.loads(ast.literal_eval(embedded)).close()
    assert marker.exists()


def test_snakes_pickle_object_is_refused_and_never_executed(tmp_path: Path) -> None:
    marker = tmp_path / "pwned"
    path = _write(tmp_path, "snakes.pnml", _snakes_pickle_pnml(marker))
    with pytest.raises(NetFileError) as info:
        load_pnml(path)
    text = str(info.value)
    assert str(path) in text
    assert 'refused an embedded pickled Python object (<object type="pickle">' in text
    (diag,) = info.value.diagnostics
    assert diag.line == 6
    assert not marker.exists()


def test_reader_never_imports_pickle_users(tmp_path: Path) -> None:
    """Reading PNML imports neither snakes.pnml nor pickle-based loaders."""
    marker = tmp_path / "pwned"
    path = _write(tmp_path, "snakes.pnml", _snakes_pickle_pnml(marker))
    code = (
        "import sys\n"
        "from smartloc.net.pnml import load_pnml\n"
        "from smartloc.errors import NetFileError\n"
        "try:\n"
        f"    load_pnml({str(path)!r})\n"
        "except NetFileError:\n"
        "    pass\n"
        "print(sorted(m for m in sys.modules if m.startswith('snakes')))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60
    )
    assert out.stdout.strip() == "[]"
    assert not marker.exists()


def test_malformed_xml_is_a_located_error() -> None:
    with pytest.raises(NetFileError) as info:
        parse_pnml(b"<pnml>\n  <net id='n'>\n</pnml>\n", "cut.pnml")
    (diag,) = info.value.diagnostics
    assert diag.file == "cut.pnml" and diag.line == 3
    assert "not well-formed XML" in diag.message


def test_deeply_nested_pages_do_not_exhaust_the_stack() -> None:
    depth = 5000
    body = (
        "".join(f'<page id="g{i}">' for i in range(depth))
        + '<place id="p"><initialMarking><text>1</text></initialMarking></place>'
        + '<transition id="t"/><arc id="a" source="p" target="t"/>'
        + "</page>" * depth
    )
    data = (
        '<pnml><net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet">'
        f"{body}</net></pnml>"
    ).encode()
    net = parse_pnml(data, "deep.pnml").net
    assert net.initial_tokens() == {"p": 1}


_SEED = (
    b'<?xml version="1.0"?>\n<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml">'
    b'<net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g">'
    b'<place id="p"><name><text>P</text></name><initialMarking><text>1</text></initialMarking>'
    b'<toolspecific tool="smartloc" version="1"><capacity>2</capacity>'
    b'<action name="say">"hi"</action></toolspecific></place>'
    b'<referencePlace id="r" ref="p"/><place id="q"/>'
    b'<transition id="t"><toolspecific tool="smartloc" version="1"><event>E</event>'
    b'<priority>1</priority><read place="q" weight="1"/></toolspecific></transition>'
    b'<arc id="a" source="r" target="t"><inscription><text>1</text></inscription></arc>'
    b'<arc id="b" source="t" target="q"/></page></net></pnml>'
)
_TOKENS = [
    b"<",
    b">",
    b"/>",
    b'"',
    b"&",
    b"&amp;",
    b"<!DOCTYPE x>",
    b'<object type="pickle">x</object>',
    b"<page>",
    b"</page>",
    b"<place/>",
    b'<arc source="t" target="t"/>',
    b"-1",
    b"0",
    b"x",
    b"<text>",
    b"</text>",
    b"\xff",
    b"\x00",
    b'ref="r"',
    b'version="2"',
    b"<evnt/>",
]


@settings(max_examples=300, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(0, len(_SEED)), st.integers(0, 8), st.sampled_from([b"", *_TOKENS])),
        min_size=1,
        max_size=4,
    )
)
def test_mutated_pnml_is_read_or_refused_never_crashes(
    edits: list[tuple[int, int, bytes]],
) -> None:
    data = _SEED
    for at, cut, insert in edits:
        at = min(at, len(data))
        data = data[:at] + insert + data[at + cut :]
    try:
        doc = parse_pnml(data, "fuzz.pnml")
    except NetFileError as exc:
        assert exc.diagnostics
        assert all(d.file == "fuzz.pnml" and d.message for d in exc.diagnostics)
    else:
        assert doc.net.places
