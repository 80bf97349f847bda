"""JUnit XML of a run: structure written by hand, validated against the Jenkins junit-10 schema."""

import json
from pathlib import Path
from xml.etree import ElementTree as ET

import pytest
from click.testing import CliRunner

from robocheck.analyses.core.result import Check, Claim, Result, Verdict
from robocheck.cli.main import cli
from robocheck.reports.junit import junit_document

XSD = Path(__file__).resolve().parent / "data" / "junit.xsd"


def schema():
    from lxml import etree

    return etree.XMLSchema(etree.parse(str(XSD)))


def assert_valid(xml: bytes):
    from lxml import etree

    s = schema()
    doc = etree.fromstring(xml)
    assert s.validate(doc), s.error_log


def sample() -> Result:
    r = Result(analysis="demo", title="Demo")
    r.checks += [
        Check("ok", "1 + 1 == 2", True, "arithmetic"),
        Check("bad", "1 == 2", False, "arithmetic", {"residual": 1.0}),
        Check("ep:control-C", "stops in C", None, "replay",
              {"passed_C": None, "reason_A": "", "reason_C": "not exercised: never visited C"}),
    ]
    r.claims += [
        Claim("eq-1", "eq. (1)", "M is diagonal", Verdict.HOLDS, "symbolic", finding="it is"),
        Claim("eq-2", "eq. (2)", "c = 0", Verdict.DOES_NOT_HOLD, "symbolic",
              finding="c has a Coriolis term"),
        Claim("eq-3", "eq. (3)", "decays", Verdict.HOLDS_APPROXIMATELY, "study", finding="within 3%"),
        Claim("eq-4", "text", "no episode", Verdict.UNDECIDED, "study", finding="no such episode"),
    ]
    return r


def structure(xml: bytes):
    """(suite attributes, [(classname, name, outcome, message)]) per suite, and the root's counts."""
    root = ET.fromstring(xml)
    suites = []
    for s in root.findall("testsuite"):
        cases = []
        for c in s.findall("testcase"):
            kids = [k for k in c if k.tag in ("failure", "skipped", "error")]
            outcome = kids[0].tag if kids else "pass"
            cases.append((c.get("classname"), c.get("name"), outcome,
                          kids[0].get("message") if kids else None))
        suites.append(((s.get("name"), s.get("tests"), s.get("failures"), s.get("errors"),
                        s.get("skipped")), cases))
    return (root.get("tests"), root.get("failures"), root.get("errors")), suites


def test_structure_by_hand():
    counts, suites = structure(junit_document([sample()]))
    assert counts == ("7", "1", "0")
    assert suites == [
        (("demo.checks", "3", "1", "0", "1"), [
            ("demo.check", "ok", "pass", None),
            ("demo.check", "bad", "failure", "1 == 2"),
            ("demo.check", "ep:control-C", "skipped", "not exercised: never visited C"),
        ]),
        (("demo.claims", "4", "0", "0", "1"), [
            ("demo.claim", "eq-1", "pass", None),
            ("demo.claim", "eq-2", "pass", None),
            ("demo.claim", "eq-3", "pass", None),
            ("demo.claim", "eq-4", "skipped", "no such episode"),
        ]),
    ]


def test_false_claim_is_a_failure_only_when_strict():
    counts, suites = structure(junit_document([sample()], strict_claims=True))
    assert counts == ("7", "2", "0")
    assert suites[1][0] == ("demo.claims", "4", "1", "0", "1")
    assert suites[1][1][1] == ("demo.claim", "eq-2", "failure", "c has a Coriolis term")


def test_claims_carry_verdict_as_property_and_finding_as_system_out():
    root = ET.fromstring(junit_document([sample()]))
    claims = root.findall("testsuite")[1]
    props = {p.get("name"): p.get("value") for p in claims.find("properties")}
    assert props == {"eq-1.verdict": "holds", "eq-2.verdict": "does not hold",
                     "eq-3.verdict": "holds approximately", "eq-4.verdict": "undecided"}
    out = claims.findall("testcase")[1].find("system-out").text
    assert "verdict: does not hold" in out and "finding: c has a Coriolis term" in out


def test_valid_against_the_jenkins_schema():
    assert_valid(junit_document([sample()]))
    assert_valid(junit_document([sample()], strict_claims=True))
    assert_valid(junit_document([Result(analysis="empty", title="nothing")]))


def test_the_schema_is_not_vacuous():
    from lxml import etree

    s = schema()
    no_counts = b'<testsuites><testsuite name="x"><testcase name="a"/></testsuite></testsuites>'
    assert not s.validate(etree.fromstring(no_counts))  # tests/failures/errors are required
    props_in_case = (b'<testsuites><testsuite name="x" tests="1" failures="0" errors="0">'
                     b'<testcase name="a"><properties/></testcase></testsuite></testsuites>')
    assert not s.validate(etree.fromstring(props_in_case))
    skipped_on_root = b'<testsuites skipped="1"/>'
    assert not s.validate(etree.fromstring(skipped_on_root))


def test_hostile_text_stays_valid_xml():
    r = Result(analysis="demo", title="x")
    nasty = 'a]]><b x="1">&amp;\x00\x1b\ud800</b>'
    r.checks.append(Check("id" + nasty, nasty, False, nasty, {"label": nasty}))
    r.claims.append(Claim("c" + nasty, nasty, nasty, Verdict.DOES_NOT_HOLD, nasty, finding=nasty))
    xml = junit_document([r], strict_claims=True)
    assert_valid(xml)
    root = ET.fromstring(xml)
    case = root.find("testsuite/testcase")
    assert case.get("name").startswith('ida]]><b x="1">&amp;')  # the text, escaped, not markup
    assert root.find("testsuite/testcase/b") is None


def test_same_run_gives_same_bytes():
    assert junit_document([sample()]) == junit_document([sample()])


def test_cli_reduced_run_writes_valid_junit_consistent_with_json(tmp_path):
    out, junit = tmp_path / "out", tmp_path / "ci" / "junit.xml"
    result = CliRunner().invoke(cli, ["run", "rp-model", "-p", "samples=20", "-p", "alpha=pi/5",
                                      "-f", "json", "--out", str(out), "--junit", str(junit)],
                                env={"GITHUB_ACTIONS": None}, catch_exceptions=False)
    assert result.exit_code == 0, result.output
    xml = junit.read_bytes()
    assert_valid(xml)
    doc = json.loads((out / "rp-model.json").read_text())
    _, suites = structure(xml)
    (checks_head, checks), (claims_head, claims) = suites
    assert [name for _, name, _, _ in checks] == [c["id"] for c in doc["checks"]]
    assert [name for _, name, _, _ in claims] == [c["id"] for c in doc["claims"]]
    assert checks_head == ("rp-model.checks", str(len(doc["checks"])), "0", "0", "0")
    undecided = [c["id"] for c in doc["claims"] if c["verdict"] == "undecided"]
    assert [n for _, n, o, _ in claims if o == "skipped"] == undecided
    assert f"wrote {junit}" in result.output  # shown though outside --out


def test_junit_from_the_environment(tmp_path, demo_registered):
    junit = tmp_path / "j.xml"
    result = CliRunner().invoke(cli, ["run", "demo", "-f", "json", "--out", str(tmp_path / "o")],
                                env={"ROBOCHECK_JUNIT": str(junit), "GITHUB_ACTIONS": None})
    assert result.exit_code == 0, result.output
    _, suites = structure(junit.read_bytes())
    assert suites[0][1] == [("demo.check", "square-two-ways", "pass", None)]


@pytest.mark.parametrize("where", ["folder", "under-a-file"])
def test_bad_junit_path_is_one_line_before_any_work(tmp_path, demo_registered, where):
    target = tmp_path / "f"
    if where == "folder":
        target.mkdir()
    else:
        target.write_text("x")
        target = target / "j.xml"
    out = tmp_path / "o"
    result = CliRunner().invoke(cli, ["run", "demo", "--out", str(out), "--junit", str(target)],
                                env={"GITHUB_ACTIONS": None})
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("robocheck: error: ") and "--junit" in lines[0], lines
    assert not out.exists()
