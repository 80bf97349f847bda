"""What a report shows, and where: the worked solution first, the evidence in an appendix.

Every format (HTML, PDF, Markdown) reads the same plan from here, so they say the same
thing in the same order:

* the **verdict box** (:func:`verdict_box`): one true, short summary whose counts add up
  (checks that were *not exercised* counted apart from those *undecided*), its outcome
  (the colour of its border), and one sentence per finding, each linking to its section;
* the **worked solution** (:func:`solution`): per exam question answered
  (:class:`~robocheck.analyses.core.result.Answer`), the question quoted from the pack,
  the answer's quantities, the derivation, the one independent check, the official
  statements beside it and the verdict sentence; then the sections, figures and tables
  that are not flagged ``appendix``;
* the **appendix**: everything else -- appendix sections, figures and tables, all the
  checks with their evidence, the claims' evidence, the other quantities, the numbers,
  the parameters and the machine forms.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from robocheck.analyses.core.result import NOT_EXERCISED, Check, Claim, Quantity, Result, Verdict

#: a check's outcome as the verdict box counts it, in the order it lists them
CHECK_OUTCOMES = ("pass", "fail", "undecided", "not exercised", "finding")
#: how an outcome is said after its count (one, many)
_OUTCOME_WORDS = {"pass": ("passes", "pass"), "fail": ("fails", "fail"),
                  "undecided": ("is undecided", "are undecided"),
                  "not exercised": ("was not exercised", "were not exercised"),
                  "finding": ("is a behaviour finding", "are behaviour findings")}
_VERDICT_WORDS = {Verdict.HOLDS: ("holds", "hold"),
                  Verdict.HOLDS_APPROXIMATELY: ("holds approximately", "hold approximately"),
                  Verdict.DOES_NOT_HOLD: ("does not hold", "do not hold"),
                  Verdict.UNDECIDED: ("is undecided", "are undecided")}
#: more findings of one kind than this are said in one sentence, not one each
MAX_LISTED = 6


def not_exercised(check: Check) -> bool:
    """An undecided check whose reason is that what it tests never happened (an episode
    never visited the state): not exercised, which is not the same as undecided.

    >>> not_exercised(Check("a", "s", None, "m", {"reason_B": "not exercised: never in B"}))
    True
    >>> not_exercised(Check("a", "s", None, "m", {"reason": "budget exceeded"}))
    False

    An analysis that knows says so with the evidence key ``not_exercised`` (its reason),
    which decides whatever other reasons the evidence carries (an episode's control check
    of C is not exercised even where its check of B failed with a reason):

    >>> not_exercised(Check("a", "s", None, "m", {"not_exercised": "never in C",
    ...                                            "reason_B": "drifted 0.2 m"}))
    True
    """
    if check.passed is not None:
        return False
    ev = check.evidence or {}
    if isinstance(ev.get(NOT_EXERCISED), str) and ev[NOT_EXERCISED].strip():
        return True
    reasons = [ev.get("reason"), ev.get("note")] + [v for k, v in ev.items()
                                                    if str(k).startswith("reason_")]
    texts = [r.strip() for r in reasons if isinstance(r, str) and r.strip()]
    return bool(texts) and all("not exercised" in t for t in texts)


def check_outcome(check: Check) -> str:
    """One of :data:`CHECK_OUTCOMES`."""
    if check.passed is True:
        return "pass"
    if check.passed is False:
        return "finding" if check.kind == "behaviour" else "fail"
    return "not exercised" if not_exercised(check) else "undecided"


def first_sentence(text: str) -> str:
    """The first sentence of ``text`` (a finding's lead), its full stop kept.

    >>> first_sentence("Holds at alpha = 0. It does not hold on a tilted plane.")
    'Holds at alpha = 0.'
    >>> first_sentence("q2 = -d_c2 (e.g. 0.25 m) is the minimiser")
    'q2 = -d_c2 (e.g. 0.25 m) is the minimiser.'
    >>> first_sentence("Holds (" + "x" * 150 + ") in A; and more, much more, said here")
    'Holds in A; and more, much more, said here.'
    >>> first_sentence("Holds in A; " + "and more " * 20)
    'Holds in A.'
    """
    text = " ".join(str(text or "").split())
    m = re.search(r"(?<!\be\.g)(?<!\bi\.e)(?<!\bcf)(?<!\beq)(?<!\beqs)[.;:](?=\s+[A-Z(])", text)
    head = text[:m.start()] if m else text
    if len(head) > LONG_SENTENCE:  # a long lead: its asides and its second clause go
        head = re.sub(r"\s*\([^()]*\)", "", head)
        cut = head.find(";")
        head = head[:cut] if cut > 0 and len(head) > LONG_SENTENCE else head
    return head.rstrip(" .;:,") + "." if head else ""


#: a finding's lead longer than this many characters loses its parentheses and its clauses
#: after a semicolon in the verdict box (the finding keeps them where it is shown whole)
LONG_SENTENCE = 160


@dataclass
class Finding:
    """One sentence of the verdict box: ``anchor`` is the id of the section it links to."""

    anchor: str
    label: str
    outcome: str
    sentence: str


@dataclass
class Box:
    """The verdict box: ``outcome`` ``"pass"`` (all holds), ``"mixed"`` (something is
    undecided, approximate or a behaviour finding) or ``"fail"`` (a claim does not hold
    or a check failed), its headline sentences and its findings."""

    outcome: str
    lines: list[str]
    findings: list[Finding]
    checks: dict[str, int]
    claims: dict[str, int]


def _counted(counts: dict, words: dict, nouns: tuple[str, str], total: int) -> str:
    one, noun = nouns
    parts = [f"{n} {words[k][0 if n == 1 else 1]}" for k, n in counts.items() if n]
    if not parts:
        return ""
    if len(parts) == 1 and total > 1:  # one outcome for all: "All 9 checks ... pass."
        return f"All {total} {noun} {parts[0].split(' ', 1)[1]}."
    said = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
    return f"Of the {total} {noun}, {said}." if total > 1 else f"The one {one} {said.split(' ', 1)[1]}."


def _claim_label(claim: Claim) -> str:
    return claim.source or claim.id


def verdict_box(result: Result) -> Box:
    """The verdict box of ``result``: counts that add up to the number of checks and
    claims, and one sentence per finding (many of one kind in one sentence).

    >>> from robocheck.analyses.core.result import Claim
    >>> r = Result("demo", "demo", checks=[Check("a", "s", True, "m"), Check("b", "t", True, "m"),
    ...     Check("c", "u", None, "m", {"reason_B": "not exercised: never in B"})],
    ...     claims=[Claim("k", "eq. (1)", "x", Verdict.HOLDS)])
    >>> box = verdict_box(r)
    >>> box.outcome
    'pass'
    >>> for line in box.lines: print(line)
    The one statement of the official solution holds.
    Of the 3 checks of the tool's own work, 2 pass and 1 was not exercised.
    >>> [f.outcome for f in box.findings]
    ['not-exercised']
    """
    checks = {k: 0 for k in CHECK_OUTCOMES}
    for c in result.checks:
        checks[check_outcome(c)] += 1
    claims = {v: 0 for v in _VERDICT_WORDS}
    for c in result.claims:
        claims[c.verdict] += 1
    lines = [s for s in (
        _counted(claims, _VERDICT_WORDS, ("statement of the official solution",
                                          "statements of the official solution"),
                 len(result.claims)),
        _counted(checks, _OUTCOME_WORDS, ("check of the tool's own work",
                                          "checks of the tool's own work"), len(result.checks)))
        if s]
    findings = [Finding(f"claim-{c.id}", _claim_label(c), c.verdict.value.replace(" ", "-"),
                        first_sentence(c.finding or c.statement))
                for c in result.claims if c.verdict is not Verdict.HOLDS]
    for outcome in ("fail", "finding", "undecided", "not exercised"):
        of = [c for c in result.checks if check_outcome(c) == outcome]
        if len(of) > MAX_LISTED or (outcome == "not exercised" and of):
            findings.append(Finding("checks", f"{len(of)} checks", outcome.replace(" ", "-"),
                                    _group_sentence(outcome, len(of))))
        else:
            findings += [Finding(f"check-{c.id}", "check", outcome.replace(" ", "-"),
                                 first_sentence(c.statement) + f" ({_OUTCOME_WORDS[outcome][0]})")
                         for c in of]
    if checks["fail"] or claims[Verdict.DOES_NOT_HOLD]:
        outcome = "fail"
    elif checks["undecided"] or checks["finding"] or claims[Verdict.UNDECIDED] or \
            claims[Verdict.HOLDS_APPROXIMATELY]:
        outcome = "mixed"
    else:
        outcome = "pass"
    return Box(outcome, lines, findings, {k: n for k, n in checks.items()},
               {v.value: n for v, n in claims.items()})


def _group_sentence(outcome: str, n: int) -> str:
    return {"not exercised": "Not exercised: what they test never happened in the runs "
                             "(an episode that never entered the state they audit); they "
                             "neither pass nor fail.",
            "undecided": "Undecided: they could not be evaluated.",
            "finding": "Behaviour findings: the method left its bounds on these episodes.",
            "fail": "Failed: the tool's own work is wrong here."}[outcome]


# -- the worked solution ------------------------------------------------------------------
@dataclass
class AnswerView:
    """One answered question, resolved: the pack's question, the Result's objects."""

    id: str
    question: Any
    quantities: list[Quantity]
    derivation: list[str]
    check: Check | None
    claims: list[Claim]
    verdict: str
    #: the texts the question is quoted under that an earlier answer has not quoted
    context: list[str] = field(default_factory=list)
    #: the figures that show the answer, set after its answer lines
    figures: list = field(default_factory=list)

    @property
    def anchor(self) -> str:
        return "answer-" + re.sub(r"[^A-Za-z0-9]+", "-", self.id).strip("-").lower()

    @property
    def title(self) -> str:
        """"Question 1.1"; an analysis that answers no question of the exam titles its
        answer by what it gives."""
        return f"Question {self.id}" if self.question is not None else self.id


@dataclass
class Plan:
    """A Result split into the worked solution and its appendix."""

    answers: list[AnswerView]
    #: questions quoted at the top when the analysis gives no answers
    questions: list[Any]
    sections: list = field(default_factory=list)
    figures: list = field(default_factory=list)
    tables: list = field(default_factory=list)
    #: claims not set beside an answer, shown in the solution without their evidence
    other_claims: list[Claim] = field(default_factory=list)
    #: symbolic quantities shown in the solution (only when there are no answers)
    maths: list[Quantity] = field(default_factory=list)
    appendix_sections: list = field(default_factory=list)
    appendix_figures: list = field(default_factory=list)
    appendix_tables: list = field(default_factory=list)
    #: the quantities not in an answer (symbolic and numeric), in the appendix
    appendix_quantities: list[Quantity] = field(default_factory=list)

    def figure_number(self, figure) -> int:
        """Figures are numbered in reading order: the answers', the solution's, then the
        appendix's."""
        return (self.answer_figures + self.figures + self.appendix_figures).index(figure) + 1

    @property
    def answer_figures(self) -> list:
        return [f for a in self.answers for f in a.figures]

    def table_number(self, table) -> int:
        return (self.tables + self.appendix_tables).index(table) + 1


def _lookup(items, key, attr="id"):
    return next((x for x in items if getattr(x, attr) == key), None)


def solution(result: Result) -> Plan:
    """The plan of ``result``'s report: its answers resolved and the rest put in place."""
    questions = {q.id: q for q in result.questions}
    answers = []
    for a in result.answers:
        answers.append(AnswerView(
            a.question, questions.get(a.question),
            [q for q in (_lookup(result.quantities, k, "key") for k in a.answer) if q],
            list(a.derivation), _lookup(result.checks, a.check) if a.check else None,
            [c for c in (_lookup(result.claims, k) for k in a.claims) if c], a.verdict,
            figures=[f for f in (_lookup(result.figures, k) for k in a.figures) if f]))
    for view, (_, ctx) in zip([a for a in answers if a.question is not None],
                              question_texts(a.question for a in answers)):
        view.context = ctx
    shown_claims = {c.id for a in answers for c in a.claims}
    shown_quantities = {q.key for a in answers for q in a.quantities}
    plan = Plan(answers, [] if answers else list(result.questions))
    plan.sections = [s for s in result.sections if not s.appendix]
    shown_figures = {f.id for a in answers for f in a.figures}
    plan.figures = [f for f in result.figures if not f.appendix and f.id not in shown_figures]
    plan.tables = [t for t in result.tables if not t.appendix]
    plan.appendix_sections = [s for s in result.sections if s.appendix]
    plan.appendix_figures = [f for f in result.figures if f.appendix and f.id not in shown_figures]
    plan.appendix_tables = [t for t in result.tables if t.appendix]
    plan.other_claims = [c for c in result.claims if c.id not in shown_claims]
    rest = [q for q in result.quantities if q.key not in shown_quantities]
    if answers:
        plan.appendix_quantities = rest
    else:
        plan.maths = [q for q in rest if q.is_symbolic]
        plan.appendix_quantities = [q for q in rest if not q.is_symbolic]
    return plan


def question_texts(questions) -> list[tuple[Any, list[str]]]:
    """Each question with the context texts it is quoted under, a text shared by several
    questions quoted at the first only."""
    shown: list[str] = []
    out = []
    for q in questions:
        if q is None:
            continue
        ctx = [c for c in q.context if c not in shown]
        shown += ctx
        out.append((q, ctx))
    return out
