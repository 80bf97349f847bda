"""Answers typeset on the feedback pages: law and condition trees, MathML, Typst, hostile text."""

import io
import re

import pytest
from pypdf import PdfReader

from robocheck.analyses.grading.conditions import parse_condition
from robocheck.analyses.grading.laws import parse_law
from robocheck.analyses.grading.parse import parse_expression
from robocheck.reports.grades import (TreeMath, entry_views, math_latex, math_typst, page_names,
                                      render_grade_files)

from conftest import HOSTILE

#: law text -> Typst math, written by hand from the exam's notation
LAWS_TYPST = [
    ("K @ (tau_c - r)", "K (tau_c - r)"),
    ("g + K_r @ r", "g + K_r r"),
    ("-(K @ r) + 2*r", "-K r + 2 r"),
    ("r - (g + r)", "r - (g + r)"),
    ("r/2 - 3*r", "frac(1, 2) r - 3 r"),
    ("inv(J_p @ inv(M) @ J_p.T)", "(J_p M^(-1) J_p^T)^(-1)"),
    ("Jdot @ dq + Jdot_p.T @ dp_d", "dot(J) dot(q) + dot(J)_p^T dot(p)_d"),
    ("ddx_d - dx_d + K_Pp @ f_p", "dot.double(x)_d - dot(x)_d + K_(P p) f_p"),
    ("(I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0", "(I - J_p^T Lambda J_p M^(-1)) tau_0"),
]
CONDITIONS_TYPST = [
    ("r_mild <= norm_r < r_severe", 'r_"mild" <= norm(r) < r_"severe"'),
    ("norm_r >= r_mild and norm_r < r_severe", 'norm(r) >= r_"mild" and norm(r) < r_"severe"'),
    ("norm_r >= 0.5*(r_low + r_mild)", 'norm(r) >= frac(1, 2) (r_"low" + r_"mild")'),
    ("norm_r < r_low/2", 'norm(r) < frac(r_"low", 2)'),
]


@pytest.mark.parametrize("text, expected", LAWS_TYPST)
def test_laws_print_as_written_in_typst(text, expected):
    assert TreeMath("typst")(parse_law(text)) == expected


@pytest.mark.parametrize("text, expected", CONDITIONS_TYPST)
def test_conditions_print_as_written_in_typst(text, expected):
    assert TreeMath("typst")(parse_condition(text)) == expected


def test_laws_and_conditions_in_latex():
    assert math_latex(parse_law("K @ (tau_c - r)")) == r"K \left(\tau_{c} - r\right)"
    assert math_latex(parse_law("inv(M) @ Jdot.T")) == r"M^{-1} \dot{J}^{T}"
    assert math_latex(parse_condition("norm_r >= r_severe")) == r"\left\| r \right\| \ge r_{\mathrm{severe}}"
    assert math_latex(parse_expression("[[I1 + m2*q2^2, 0], [0, m2]]")).startswith(r"\left(\begin{matrix}")


def test_every_printed_form_compiles_and_converts():
    """The Typst of every law and condition compiles; the LaTeX converts to MathML."""
    import latex2mathml.converter

    from robocheck.reports.pdf import TypstDocument, compile_typst

    trees = [parse_law(t) for t, _ in LAWS_TYPST] + [parse_condition(t) for t, _ in CONDITIONS_TYPST]
    trees.append(parse_expression("Piecewise((L2, I1 > 23*I2), (Min(L2, sqrt(I1/m2)), True))"))
    source = "\n\n".join(f"$ {math_typst(t)} $" for t in trees)
    pdf = compile_typst(TypstDocument(source=source, files={}))
    assert pdf.startswith(b"%PDF")
    for t in trees:
        assert "<math" in latex2mathml.converter.convert(math_latex(t))


def test_an_unread_answer_is_never_typeset():
    sub = {"entries": [{"key": "M", "verdict": "unreadable", "score": 0.0, "max_score": 2.0,
                        "method": "parse", "feedback": "no", "answer": "q1 +", "answer_format": "text",
                        "reference": "m2"}]}
    m2 = parse_expression("m2")
    [view] = entry_views(sub, {"M": (None, m2)}, "html")
    assert view["answer_math"] is None and "<math" in view["reference_math"]
    [view] = entry_views(sub, None, "typst")  # rendered from JSON alone: texts only
    assert view["answer_math"] is None and view["reference_math"] is None


# -- hostile names and answers ---------------------------------------------------

NAMES = ['<b>&"\'#[', '$x$ #eval("1")', *HOSTILE]


def _batch():
    subs = [{"file": f"s{k}.yaml", "student": name, "status": "graded", "error": "",
             "score": 0.0, "max_score": 2.0,
             "entries": [{"key": "M", "verdict": "unreadable", "score": 0.0, "max_score": 2.0,
                          "method": "parse", "feedback": f"about {name}", "answer": name,
                          "answer_format": "text", "reference": "[[I1, 0], [0, m2]]"}]}
            for k, name in enumerate(NAMES)]
    subs.append({"file": "bad.yaml", "student": "", "status": "unreadable", "error": NAMES[1],
                 "score": 0.0, "max_score": 2.0, "entries": []})
    return {"submissions": subs, "summary": {}}


def _words(text: str) -> str:
    return " ".join(text.replace("\u200b", "").split())


@pytest.fixture(scope="module")
def hostile_files():
    return render_grade_files(_batch(), ["html", "pdf"])


def test_hostile_names_and_answers_appear_literally_in_the_pdfs(hostile_files):
    doc = _batch()
    for name, sub in zip(page_names(doc), doc["submissions"]):
        text = _words(" ".join(p.extract_text() for p in PdfReader(
            io.BytesIO(hostile_files[f"students/{name}.pdf"])).pages))
        if sub["student"]:
            # the name (title), the answer as written and the feedback: all literal
            assert text.count(_words(sub["student"])) >= 3, (sub["student"], text[:300])
        else:
            assert _words(sub["error"]) in text
    summary = _words(" ".join(p.extract_text() for p in PdfReader(io.BytesIO(hostile_files["grades.pdf"])).pages))
    for name in NAMES:
        assert _words(name) in summary


def test_hostile_names_and_answers_are_escaped_in_html(hostile_files):
    doc = _batch()
    page = hostile_files[f"students/{page_names(doc)[0]}.html"].decode()
    assert "<b>&" not in page and "&lt;b&gt;&amp;&#34;&#39;#[" in page
    for name in page_names(doc):
        text = hostile_files[f"students/{name}.html"].decode()
        assert "<script>" not in text and not re.search(r"<b>", text)


def test_pdfs_typeset_in_threads_are_the_same_bytes_and_counted(hostile_files):
    """Several threads compile the feedback PDFs at once: every file is the bytes one
    thread gives, and the progress hears of each PDF once, in order."""
    seen = []
    files = render_grade_files(_batch(), ["html", "pdf"], threads=3,
                               progress=lambda message, done, total: seen.append((done, total)))
    assert files == hostile_files
    pdfs = [k for k in files if k.endswith(".pdf")]
    assert len(pdfs) == len(_batch()["submissions"]) + 1               # and grades.pdf
    assert seen == [(n, len(pdfs)) for n in range(1, len(pdfs) + 1)]
