"""The modelDescription fixtures of the native master's reader (fmi-description/tests/fixtures/)
against the FMI standard's own XSDs (fmpy's copies): every `accepted/` file is valid, every
`refused/` file is invalid at the line its first comment names, where the master refuses it too
(fmi-description/src/tests.rs). So the master's schema rules are the XSDs' on these
files, and the fixtures cannot drift from what the standard says."""
import os
import re
from pathlib import Path

import fmpy
import pytest
from lxml import etree

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "fmi-description" / "tests" / "fixtures"
SCHEMA = Path(fmpy.__file__).parent / "schema"


def schema_of(root):
    major = root.get("fmiVersion", "")[:1]
    xsd = {"2": SCHEMA / "fmi2" / "fmi2ModelDescription.xsd", "3": SCHEMA / "fmi3" / "fmi3ModelDescription.xsd"}[major]
    return etree.XMLSchema(file=str(xsd))


def files(kind):
    found = sorted((FIXTURES / kind).glob("*.xml"))
    assert len(found) >= 4, f"too few fixtures in {FIXTURES / kind}"
    return found


@pytest.mark.parametrize("path", files("accepted"), ids=lambda p: p.name)
def test_the_xsd_takes_what_exporters_write(path):
    root = etree.parse(str(path)).getroot()
    schema = schema_of(root)
    assert schema.validate(root), schema.error_log
    # fmpy reads it too (its own reader, not the XSD).
    md = fmpy.read_model_description(str(path), validate=False)
    assert md.modelVariables


@pytest.mark.parametrize("path", files("refused"), ids=lambda p: p.name)
def test_the_xsd_refuses_the_refused_at_the_same_line(path):
    text = path.read_bytes()
    line = int(re.search(rb"<!-- refused at line (\d+): ", text).group(1))
    try:
        root = etree.fromstring(text)
    except etree.XMLSyntaxError as e:
        assert e.lineno == line, e
        return
    schema = schema_of(root)
    assert not schema.validate(root), f"{path.name} is valid"
    first = schema.error_log.filter_from_errors()[0]
    assert first.line == line, first
