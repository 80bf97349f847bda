"""The result model: what every analysis returns and every report renders.

An analysis is a pure function ``run(params, ctx) -> Result``.  The same
:class:`Result` is rendered to HTML, PDF, JSON and Markdown, and is what
grading compares a submission against.  Keep it one model.

Two kinds of verdicts are kept apart on purpose:

* :class:`Check` -- a claim *the tool* makes about its own computation
  (e.g. "the Lagrange and Kane derivations agree").  A failed check is a
  failure of the tool and makes the command exit with status 1.
* :class:`Claim` -- a statement of the *official solution* (e.g. "eq. (8)").
  A claim that does not hold is a finding of the report, not a failure; only
  ``--strict-claims`` turns it into exit status 1.

Examples
--------
>>> r = Result(analysis="demo", title="Demo")
>>> r.checks.append(Check("one", "1 + 1 == 2", passed=True, method="arithmetic"))
>>> r.status
'passed'
>>> r.checks.append(Check("two", "1 == 2", passed=False, method="arithmetic"))
>>> r.status
'failed'
"""

from __future__ import annotations

import enum
import io
import math
from dataclasses import dataclass, field
from typing import Any

SCHEMA_VERSION = "1.0"


class Verdict(str, enum.Enum):
    """Verdict on one statement of the official solution."""

    HOLDS = "holds"
    DOES_NOT_HOLD = "does not hold"
    HOLDS_APPROXIMATELY = "holds approximately"
    UNDECIDED = "undecided"

    def __str__(self) -> str:  # the value is what users read
        return self.value


@dataclass(frozen=True)
class Param:
    """One validated input of a run.

    ``value`` is a float, int, str, bool or a tuple of those; ``default_text``
    says how the default was formed (``"L2/2"``) when it depends on others.
    """

    name: str
    value: Any
    unit: str
    meaning: str
    source: str = "default"  # "default", "config" or "option"


@dataclass
class Quantity:
    """A named result.

    ``value`` may be a sympy expression or matrix (serialised as sympy
    ``str()`` text over the documented symbol names), a number, or a
    (nested) sequence / numpy array of numbers.
    """

    key: str
    value: Any
    meaning: str
    unit: str = ""
    #: optional left-hand side for rendering: a sympy object over the names of
    #: the notation grammar (``named("M", Symbol("q"))`` in
    #: :mod:`~robocheck.analyses.core.symbols`), typeset by every report's
    #: own printer; the key is shown when None
    lhs: Any = None

    @property
    def is_symbolic(self) -> bool:
        return _is_sympy(self.value)

    @property
    def text(self) -> str:
        """The machine form: ``str(value)``, made once per value (the reports each show
        it, and sympy's printer can take tens of milliseconds on a matrix expression).

        >>> import sympy as sp
        >>> q = Quantity("x", sp.Symbol("q2") ** 2 + 1, "demo")
        >>> q.text
        'q2**2 + 1'
        >>> q.value = sp.Symbol("q1"); q.text
        'q1'
        """
        made = self.__dict__.get("_text")
        if made is None or made[0] is not self.value:
            made = self.__dict__["_text"] = (self.value, str(self.value))
        return made[1]

    @classmethod
    def from_table(cls, table, values: dict) -> list["Quantity"]:
        """The quantities of a run, from rows ``(key, meaning, unit, lhs)`` and values keyed alike.

        >>> [q.key for q in Quantity.from_table([("x", "a number", "m", None)], {"x": 2.0})]
        ['x']
        """
        return [cls(key, values[key], meaning, unit, lhs) for key, meaning, unit, lhs in table]


@dataclass
class Check:
    """A verifiable statement: about the tool's own computation (``kind`` ``"self"``), or a
    behaviour audit of the method on one episode and robot (``"behaviour"``: tracking,
    joint limits, stopping).

    ``passed`` is True, False, or None (undecided: could not be evaluated).
    ``evidence`` holds residuals, tolerances, seeds and sample points; it
    must be JSON-serialisable after :func:`plain`.  A failed self-check is a failure of
    the tool (exit 1); a failed behaviour audit is a finding about the method, shown with
    its numbers (exit 1 only when the user asks, ``--strict-claims``).
    """

    id: str
    statement: str
    passed: bool | None
    method: str
    evidence: dict[str, Any] = field(default_factory=dict)
    kind: str = "self"

    def __post_init__(self):
        # numpy booleans are not ``False`` under ``is``: normalise once, here
        if self.passed is not None:
            self.passed = bool(self.passed)
        if self.kind not in CHECK_KINDS:
            raise ValueError(f"check {self.id}: kind {self.kind!r} (one of {', '.join(CHECK_KINDS)})")


#: the kinds of :class:`Check`: the tool's own correctness, a behaviour audit of the method
CHECK_KINDS = ("self", "behaviour")
#: the evidence key of an undecided check that was not exercised (what it audits never
#: happened in the run: a state never visited, no re-run that switched): its reason, which
#: the reports count apart from undecided
NOT_EXERCISED = "not_exercised"


@dataclass
class Claim:
    """A statement of the official solution, with our verdict on it."""

    id: str
    source: str  # e.g. "eq. (3)" or "text after eq. (8)"
    statement: str
    verdict: Verdict
    method: str = ""
    evidence: dict[str, Any] = field(default_factory=dict)
    #: one or two sentences saying plainly what we found
    finding: str = ""


def pyplot():
    """matplotlib's pyplot on the Agg backend (no display needed), imported lazily."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _share_mathtext_cache()
    return plt


def _share_mathtext_cache() -> None:
    """One mathtext parse cache for the whole process, not one per SVG.

    matplotlib caches a parsed ``$...$`` label per parser object, and every SVG
    render makes a new parser (its renderer's TextToPath): each figure parsed all
    its labels again, a quarter of an episode figure's drawing time.  The parse
    depends only on the parser's output type and the arguments, so the cache is
    keyed on those; the figures' bytes are unchanged.  A matplotlib without the
    private method this wraps keeps its own cache.

    A parse holds the FT2Font objects it laid out, and a forked worker must not
    use its parent's: both would read the font file through one shared file
    offset, and a glyph read while the other process seeks fails ("FT_Load_Glyph
    ... invalid outline").  matplotlib empties its font cache in a forked child;
    this cache is emptied with it."""
    import functools
    import os

    from matplotlib.mathtext import MathTextParser

    raw = getattr(MathTextParser._parse_cached, "__wrapped__", None)
    if raw is None or getattr(MathTextParser, "_robocheck_shared_cache", False):
        return
    parsers: dict = {}

    @functools.lru_cache(512)
    def parse(output_type, s, dpi, prop, antialiased, load_glyph_flags):
        return raw(parsers[output_type], s, dpi, prop, antialiased, load_glyph_flags)

    def cached(self, s, dpi, prop, antialiased, load_glyph_flags):
        parsers.setdefault(self._output_type, self)
        return parse(self._output_type, s, dpi, prop, antialiased, load_glyph_flags)

    MathTextParser._parse_cached = cached
    MathTextParser._robocheck_shared_cache = True
    if hasattr(os, "register_at_fork"):
        os.register_at_fork(after_in_child=parse.cache_clear)


@dataclass
class Figure:
    """A figure rendered to SVG text (deterministic, no timestamp)."""

    id: str
    title: str
    caption: str
    svg: str
    #: see :attr:`Table.appendix`
    appendix: bool = False

    @classmethod
    def from_matplotlib(cls, fig, id: str, title: str, caption: str) -> "Figure":
        """Render a matplotlib figure to SVG in memory and close it.

        The SVG is made byte-reproducible: fixed hash salt for element ids,
        no date metadata, text kept as paths so no font is needed to view it.
        """
        import matplotlib
        import matplotlib.pyplot as plt

        buf = io.StringIO()
        with matplotlib.rc_context({"svg.hashsalt": "robocheck", "svg.fonttype": "path"}):
            fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": "robocheck"},
                        bbox_inches=getattr(fig, "robocheck_bbox", "tight"))  # None: fixed layout
        plt.close(fig)
        svg = buf.getvalue()
        # drop the XML prolog and DOCTYPE so the SVG can be inlined in HTML
        start = svg.find("<svg")
        return cls(id=id, title=title, caption=caption, svg=svg[start:])


@dataclass
class Table:
    """A table of plain values; ``columns`` are (key, heading) pairs.

    Rows are dicts keyed by column key, so JSON output keeps named fields.
    """

    id: str
    title: str
    columns: list[tuple[str, str]]
    rows: list[dict[str, Any]]
    caption: str = ""
    #: evidence rather than solution: rendered in the report's appendix (the end
    #: of the HTML behind a disclosure, the ``--appendix`` evidence PDF), kept in the JSON
    appendix: bool = False


@dataclass
class Section:
    """Narrative text generated from the numbers: a title and paragraphs."""

    id: str
    title: str
    paragraphs: list[str]
    #: see :attr:`Table.appendix`
    appendix: bool = False


@dataclass
class Answer:
    """One exam question answered: the unit of a report read as a worked solution.

    ``question`` is the pack's question id (``"1.1"``); the renderers quote its text
    from the pack.  ``answer`` names the quantities whose typeset values are the
    answer, in one line each; ``derivation`` is prose in textbook order (the same
    notation filters as a section's paragraphs); ``check`` the id of the one
    independent check shown beside it; ``claims`` the ids of the official
    statements set beside it; ``verdict`` one sentence: the verdict with its conditions;
    ``figures`` the ids of the figures that show the answer (a state diagram, the curve
    whose extrema are asked), set right after its answer lines.
    """

    question: str
    answer: list[str] = field(default_factory=list)
    derivation: list[str] = field(default_factory=list)
    check: str = ""
    claims: list[str] = field(default_factory=list)
    verdict: str = ""
    figures: list[str] = field(default_factory=list)


@dataclass
class Attachment:
    """A side file a report writes next to itself (e.g. a CSV trace).

    ``name`` is a relative path such as ``"collision-episodes/free.csv"``
    (forward slashes, no ``..``); ``text`` is its full contents.
    """

    name: str
    text: str
    media_type: str = "text/csv"


@dataclass
class Result:
    """Everything one analysis run produced."""

    analysis: str
    title: str
    summary: str = ""
    params: list[Param] = field(default_factory=list)
    quantities: list[Quantity] = field(default_factory=list)
    checks: list[Check] = field(default_factory=list)
    claims: list[Claim] = field(default_factory=list)
    figures: list[Figure] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    sections: list[Section] = field(default_factory=list)
    #: extra machine-readable data an analysis exposes (e.g. per-episode
    #: records); must be plain after :func:`plain`
    data: dict[str, Any] = field(default_factory=dict)
    attachments: list[Attachment] = field(default_factory=list)
    #: the exam's questions this analysis answers, quoted from the exam pack
    #: (:class:`robocheck.analyses.exams.Question`), in the exam's order
    questions: list[Any] = field(default_factory=list)
    #: the worked solution, one :class:`Answer` per question answered, in the exam's order
    answers: list[Answer] = field(default_factory=list)

    # -- look-ups -------------------------------------------------------
    def quantity(self, key: str) -> Quantity:
        for q in self.quantities:
            if q.key == key:
                return q
        raise KeyError(f"no quantity {key!r} in result of {self.analysis!r}")

    def check(self, id: str) -> Check:
        for c in self.checks:
            if c.id == id:
                return c
        raise KeyError(f"no check {id!r} in result of {self.analysis!r}")

    def claim(self, id: str) -> Claim:
        for c in self.claims:
            if c.id == id:
                return c
        raise KeyError(f"no claim {id!r} in result of {self.analysis!r}")

    # -- status ---------------------------------------------------------
    @property
    def failed_checks(self) -> list[Check]:
        """The failed checks of the tool's own work (a behaviour finding is not one)."""
        return [c for c in self.checks if c.passed is False and c.kind == "self"]

    @property
    def behaviour_findings(self) -> list[Check]:
        """The behaviour audits that found the method leaving its bounds on an episode."""
        return [c for c in self.checks if c.passed is False and c.kind == "behaviour"]

    @property
    def failed_claims(self) -> list[Claim]:
        return [c for c in self.claims if c.verdict is Verdict.DOES_NOT_HOLD]

    @property
    def status(self) -> str:
        """``"failed"`` if any check failed, else ``"passed"``."""
        return "failed" if self.failed_checks else "passed"


def _is_sympy(value: Any) -> bool:
    try:
        from sympy import Basic
        from sympy.matrices import MatrixBase
    except ImportError:  # pragma: no cover - sympy is a dependency
        return False
    return isinstance(value, (Basic, MatrixBase))


def plain(value: Any) -> Any:
    """Convert a value to JSON-ready plain Python data.

    sympy objects become their ``str()`` text, numpy scalars and arrays
    become floats and lists, tuples become lists, enums their value.
    Non-finite floats become the strings ``"nan"``, ``"inf"``, ``"-inf"``
    so the JSON stays standard.

    >>> plain({"a": (1, 2.5), "b": float("inf")})
    {'a': [1, 2.5], 'b': 'inf'}
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        if math.isfinite(value):
            return value
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if _is_sympy(value):
        return str(value)
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    try:
        import numpy as np
    except ImportError:  # pragma: no cover
        np = None
    if np is not None:
        if isinstance(value, np.ndarray):
            return plain(value.tolist())
        if isinstance(value, np.bool_):
            return bool(value)
        if isinstance(value, np.integer):
            return int(value)
        if isinstance(value, np.floating):
            return plain(float(value))
    if hasattr(value, "__fspath__"):
        return str(value)
    raise TypeError(f"cannot make {type(value).__name__} plain data")


def round_off(value: float, bound: float) -> str:
    """A quantity that is zero up to round-off, as prose states it: the bound it is below.

    Its digits say nothing (another CPU prints 1.9e-12 where this one gives 1.2e-13);
    the evidence keeps the value.  At or above the bound it is a number worth reading.

    >>> round_off(1.2e-13, 1e-10), round_off(3.4e-9, 1e-10)
    ('below 1e-10', 'up to 3.4e-09')
    """
    return f"below {bound:g}" if abs(value) < bound else f"up to {value:.2g}"
