"""Issue 25's "done when": each report reads as a worked solution, within its page target.

The PDFs and HTML pages are those of the shared default report (``tests/report_run.py``):
each PDF's pages are counted against the issue's targets, its text holds no raw sympy, no
``True``/``False``/``nan`` and no evidence dump; every analysis opens with the exam's
question and its answer; and in a browser no table is clipped at 1280 px and no inner box
wider than a 390 px screen goes without a cue.
"""

import io
import os
import re
import shutil

import pytest

#: the issue's page targets of the solution PDFs
TARGETS = {"rp-model": 5, "h-extrema": 6, "collision-episodes": 16, "threshold-roc": 5}
#: the Exercise 2 reports are brought down on their own branch (issue 25, Exercise 2 part)


def _pdf_text(path) -> tuple[int, str]:
    from pypdf import PdfReader

    reader = PdfReader(io.BytesIO(path.read_bytes()))
    return len(reader.pages), "\n".join(p.extract_text() or "" for p in reader.pages)


@pytest.mark.parametrize("name", list(TARGETS))
def test_each_pdf_is_within_its_page_target(reports, name):
    pages, _ = _pdf_text(reports / f"{name}.pdf")
    assert pages <= TARGETS[name], f"{name}.pdf has {pages} pages (target {TARGETS[name]})"


#: what must never reach a reader: sympy's operators and functions spelt as code, Python's
#: words for truth and emptiness, and evidence dumps
RAW = [re.compile(p) for p in (r"\*\*", r"[A-Za-z0-9)]\*[A-Za-z0-9(]", r"\bsqrt\(", r"\bTrue\b", r"\bFalse\b",
                               r"\bnan\b", r"\bNone\b", r"points_tested", r"\[\]")]


@pytest.mark.parametrize("name", ["rp-model", "h-extrema"])
def test_the_pdf_text_has_no_raw_sympy_booleans_or_dumps(reports, name):
    _, text = _pdf_text(reports / f"{name}.pdf")
    found = [(p.pattern, text[max(0, m.start() - 30):m.end() + 30])
             for p in RAW for m in [p.search(text)] if m]
    assert not found, found


def test_the_raw_pattern_can_fail():
    assert any(p.search("x = 2*q2**2 and True, nan, points_tested: 0") for p in RAW)


#: a number as Python's %g spells it (1e-09, 1.2e-04, 7e+02): the tables print 10⁻⁹, and
#: so must the prose
E_NOTATION = re.compile(r"(?<![\w.])\d+(?:\.\d+)?e[-+]?\d+(?![\w.])")


@pytest.mark.parametrize("name", list(TARGETS))
def test_no_number_is_printed_in_e_notation(reports, name):
    _, text = _pdf_text(reports / f"{name}.pdf")
    found = [text[max(0, m.start() - 40):m.end() + 10] for m in E_NOTATION.finditer(text)]
    assert not found, found
    assert E_NOTATION.search("below 1e-09 and 1.2e-04 N m")  # (the pattern can fail)


@pytest.mark.parametrize("name", ["rp-model", "h-extrema"])
def test_every_analysis_opens_with_the_question_and_its_answer(reports, name):
    import json

    doc = json.loads((reports / f"{name}.json").read_text())
    asked = [q["id"] for q in doc["questions"]]
    # every question the analysis is said to answer has an answer, in the exam's order
    assert [a["question"] for a in doc["answers"]] == asked and asked
    _, text = _pdf_text(reports / f"{name}.pdf")
    first = text.index(f"Question {asked[0]}")
    # the question's quoted text, then its answer, come before any evidence
    assert first < text.index("ANSWER") < text.index("Evidence summary")
    html = (reports / f"{name}.html").read_text()
    assert html.index('class="answer"') < html.index('id="appendix"')


CHROMIUM = shutil.which("chromium")

CLIPPED = """() => [...document.querySelectorAll('table')].filter(t => t.offsetParent !== null)
  .filter(t => { const box = t.closest('.table-wrap') || t.parentElement;
                 return t.getBoundingClientRect().width > box.clientWidth + 1; })
  .map(t => (t.closest('section, details') || {}).id || t.className)"""

UNCUED = """() => {
  const out = [];
  for (const e of document.querySelectorAll('main *')) {
    if (e.offsetParent === null) continue;
    const wide = e.scrollWidth > e.clientWidth + 1;
    const scrolls = ['auto', 'scroll'].includes(getComputedStyle(e).overflowX);
    if (wide && scrolls && !e.classList.contains('overflowing')) out.push(e.className || e.tagName);
    if (e.getBoundingClientRect().right > window.innerWidth + 1 && !e.closest('.scroll-x'))
      out.push('past the screen: ' + (e.className || e.tagName));
  }
  return out.slice(0, 10);
}"""


@pytest.fixture(scope="module")
def browser():
    if CHROMIUM is None:
        if os.environ.get("CI") == "true":
            pytest.fail("chromium is not installed", pytrace=False)
        pytest.skip("chromium is not installed")
    playwright = pytest.importorskip("playwright.sync_api")
    with playwright.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        yield b
        b.close()


def _evaluate(browser, path, width, script, open_all=False):
    page = browser.new_page(viewport={"width": width, "height": 800})
    try:
        page.goto(path.as_uri())
        if open_all:  # the appendix's disclosures opened, as a reader who reads it all
            page.evaluate("() => { document.querySelectorAll('details').forEach(d => d.open = true);"
                          " window.dispatchEvent(new Event('resize')); }")
        return page.evaluate(script)
    finally:
        page.close()


PAGES = ["rp-model.html", "h-extrema.html", "collision-episodes.html", "threshold-roc.html",
         "index.html"]


@pytest.mark.parametrize("page", PAGES)
def test_no_table_is_clipped_at_1280(reports, browser, page):
    assert _evaluate(browser, reports / page, 1280, CLIPPED, open_all=True) == []


@pytest.mark.parametrize("page", PAGES)
def test_no_box_wider_than_a_phone_without_a_cue(reports, browser, page):
    assert _evaluate(browser, reports / page, 390, UNCUED, open_all=True) == []


def test_the_browser_measures_can_fail(browser, tmp_path):
    page = tmp_path / "wide.html"
    page.write_text('<main><div class="table-wrap" style="width:300px;overflow-x:auto">'
                    '<table><tr><td style="min-width:900px">x</td></tr></table></div></main>')
    assert _evaluate(browser, page, 390, CLIPPED) and _evaluate(browser, page, 390, UNCUED)


# -- the verdict box, on results made by hand ----------------------------------------------
def _result(checks, claims):
    from robocheck.analyses.core.result import Result

    return Result("demo", "demo", checks=checks, claims=claims)


def test_the_box_counts_add_up_and_not_exercised_is_apart():
    from robocheck.analyses.core.result import Check, Claim, Verdict
    from robocheck.reports.solution import verdict_box

    checks = ([Check(f"p{i}", "passes", True, "m") for i in range(3)]
              + [Check("u", "could not tell", None, "m", {"reason": "budget exceeded"}),
                 Check("n1", "in B", None, "m", {"reason_B": "not exercised: never in B"}),
                 Check("n2", "in C", None, "m", {"reason_C": "not exercised: never in C"}),
                 Check("f", "left its bounds", False, "m", kind="behaviour")])
    claims = [Claim("a", "eq. (1)", "x", Verdict.HOLDS), Claim("b", "eq. (2)", "y", Verdict.UNDECIDED)]
    box = verdict_box(_result(checks, claims))
    # counted by hand: 3 pass, 1 undecided, 2 not exercised, 1 behaviour finding, 0 fail
    assert box.checks == {"pass": 3, "fail": 0, "undecided": 1, "not exercised": 2, "finding": 1}
    assert sum(box.checks.values()) == len(checks) and sum(box.claims.values()) == len(claims)
    assert box.outcome == "mixed"  # nothing failed, nothing does not hold; something undecided
    text = " ".join(box.lines)
    assert "2 were not exercised" in text and "1 is undecided" in text and "3 pass" in text
    # one sentence per finding, each linking to where it is shown
    anchors = [f.anchor for f in box.findings]
    assert "claim-b" in anchors and "check-u" in anchors and "check-f" in anchors
    assert "checks" in anchors  # the two not exercised, said in one sentence


def test_the_box_is_red_only_for_a_failure_and_green_when_all_holds():
    from robocheck.analyses.core.result import Check, Claim, Verdict
    from robocheck.reports.solution import verdict_box

    good = _result([Check("p", "s", True, "m")], [Claim("a", "eq. (1)", "x", Verdict.HOLDS)])
    assert verdict_box(good).outcome == "pass" and verdict_box(good).findings == []
    wrong = _result([Check("p", "s", True, "m")], [Claim("a", "eq. (1)", "x", Verdict.DOES_NOT_HOLD)])
    assert verdict_box(wrong).outcome == "fail"
    broken = _result([Check("p", "s", False, "m")], [])
    assert verdict_box(broken).outcome == "fail"


def test_the_solution_puts_appendix_parts_in_the_appendix():
    from robocheck.analyses.core.result import Answer, Check, Claim, Quantity, Section, Table, Verdict
    from robocheck.reports.solution import solution

    r = _result([Check("k", "s", True, "m")], [Claim("a", "eq. (1)", "x", Verdict.HOLDS),
                                              Claim("b", "eq. (2)", "y", Verdict.HOLDS)])
    r.quantities = [Quantity("x", 1.0, "one"), Quantity("y", 2.0, "two")]
    r.sections = [Section("s", "S", ["p"]), Section("e", "E", ["q"], appendix=True)]
    r.tables = [Table("t", "T", [("a", "a")], [], appendix=True)]
    r.answers = [Answer("9.9", ["x"], ["d"], "k", ["a"], "v")]
    plan = solution(r)
    assert [s.id for s in plan.sections] == ["s"] and [s.id for s in plan.appendix_sections] == ["e"]
    assert plan.tables == [] and [t.id for t in plan.appendix_tables] == ["t"]
    assert [c.id for c in plan.other_claims] == ["b"]  # "a" stands beside the answer
    assert [q.key for q in plan.appendix_quantities] == ["y"]
    assert plan.answers[0].check.id == "k" and plan.answers[0].title == "9.9"  # not a pack question


@pytest.mark.parametrize("name", ["rp-model", "h-extrema", "collision-episodes", "threshold-roc"])
def test_an_answers_figures_stand_in_its_answer_and_are_numbered_first(reports, name):
    import json

    doc = json.loads((reports / f"{name}.json").read_text())
    shown = [f for a in doc["answers"] for f in a["figures"]]
    assert shown, f"{name}: no answer names a figure"
    assert set(shown) <= {f["id"] for f in doc["figures"]}
    html = (reports / f"{name}.html").read_text()
    for n, fid in enumerate(shown, start=1):
        # the figure is drawn once, numbered in reading order from the first answer ...
        assert html.count(f'<figure id="figure-{fid}">') == 1, fid
        at = html.index(f'<figure id="figure-{fid}">')
        assert re.search(rf"<figcaption><strong>Figure {n}:", html[at:at + 200_000]), fid
        # ... inside the section of the answer that names it
        section = html.rindex('<section class="answer"', 0, at)
        assert "</section>" not in html[section:at], fid
    numbers = re.findall(r"(?s)<figcaption><strong>Figure (\d+):", html)
    assert [int(x) for x in numbers] == list(range(1, len(numbers) + 1))


def test_every_statement_of_the_pack_is_decided_once_by_a_study(reports):
    # the built-in pack's Exercise 2 statements (method.yaml) are each decided by exactly one
    # analysis, with the pack's words; none is left to the "no study" fallback
    import json

    from robocheck.analyses.exams.method import method
    from robocheck.analyses.threshold_roc.claims import STUDIED

    declared = method().statements
    seen = []
    for name in ("collision-episodes", "threshold-roc"):
        for c in json.loads((reports / f"{name}.json").read_text())["claims"]:
            seen.append(c["id"])
            assert (c["source"], c["statement"]) == declared[c["id"]], c["id"]
            assert c["method"] != "no study", c["id"]
    assert sorted(seen) == sorted(declared)
    roc = [c["id"] for c in json.loads((reports / "threshold-roc.json").read_text())["claims"]]
    assert tuple(roc) == STUDIED


def test_the_studied_lists_are_the_claims_each_analysis_builds(reports):
    # collision-episodes' STUDIED (what exam check reads) is what its run builds, in order
    import json

    from robocheck.analyses.collision_episodes.claims import STUDIED

    built = [c["id"] for c in json.loads((reports / "collision-episodes.json").read_text())["claims"]]
    assert tuple(built) == STUDIED
