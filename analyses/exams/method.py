"""The method of an exercise, declared once in its exam pack (``method.yaml``).

The residual and its dynamics, the control laws of the states and the transition rules
are read from the pack as law and condition trees (the answers' safe syntax:
:mod:`~robocheck.analyses.grading.laws`, :mod:`~robocheck.analyses.grading.conditions`;
never evaluated as Python).  From that one declaration come

- the typeset maths of the reports (:func:`to_sympy`, :func:`condition_sympy`);
- the grader's references (:meth:`Method.reference`);
- the transition function the simulator runs (:func:`transition_table`: the rules as
  bands of ``||r||``), and the check that holds the simulator's numeric kernels to the
  laws and the observer (:func:`declared_step`, :mod:`robocheck.analyses.arm6r.declared`).

>>> m = method()
>>> m.laws["C"].text, m.laws["C"].key
('g + K_r @ r', 'tau_C')
>>> [(t.source, t.target, t.label) for t in m.transitions][:2]
[('A', 'C', '||r|| >= r_severe'), ('A', 'B', 'r_mild <= ||r|| < r_severe')]
>>> m.rules
('r_low', 'r_mild')
>>> next_of = transition_table(m, {"r_low": 1.0, "r_mild": 2.0, "r_severe": 6.0}, "r_low")
>>> [row[0] for row in next_of["B"]], next_of["C"]
(['C', 'A'], ())
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from robocheck.analyses.grading.conditions import CONDITION_NAMES

#: the thresholds a condition compares ``norm_r`` with (the condition syntax's names)
THRESHOLD_NAMES = tuple(n for n in CONDITION_NAMES if n != "norm_r")


@dataclass(frozen=True)
class Law:
    """One declared expression: ``name`` (a state, ``rdot``, a definition), the answer
    ``key`` that asks for it (or ""), ``source`` (where the exam prints it), ``text`` (the
    safe syntax), ``tree`` (its parsed law), ``meaning``; ``printed_tree`` the form as
    printed, when it differs; ``accepted`` the variants the solution allows, as ``(text,
    note)`` pairs (law (13) with joint damping); ``slips`` the recognised slips of an
    answer, as ``(id, kind, names)``: ``rename`` (``names`` pairs ``(written, meant)``: a
    name written for another) or ``transpose`` (``names`` whose transpose is mistaken);
    ``derivation`` the solution's reasoning for the law, as the worked answer says it ("":
    the answer says its ``meaning``); ``errors`` the errors an answer is recognised by, as
    ``(id, kind, term, new)``: ``drop`` (``term`` missing from its sum) or ``replace``
    (``term`` written as ``new``), trees; ``words`` what a slip or an error is, in the
    feedback's words, as ``(id, text)``."""

    name: str
    key: str
    source: str
    text: str
    tree: object
    meaning: str = ""
    printed_tree: object = None
    accepted: tuple = ()
    slips: tuple = ()
    derivation: str = ""
    errors: tuple = ()
    words: tuple = ()
    #: what the form as printed gets wrong, in the pack's words ("" if it says nothing)
    printed_note: str = ""


@dataclass(frozen=True)
class Rule:
    """One transition: from ``source`` to ``target`` when ``tree`` (a condition) holds;
    ``rule`` names one of alternatives (or ""), ``accepted`` marks a variant the solution
    allows; ``label`` is the condition as the reports and traces print it."""

    key: str
    source: str
    target: str
    text: str
    tree: object
    label: str
    rule: str = ""
    accepted: bool = False


@dataclass(frozen=True)
class Residual:
    """The residual ``r = K (momentum - int integrand ds)``: ``gain`` (a symbol),
    ``momentum`` and ``integrand`` (trees), ``held`` (the input held over a period);
    ``derivation`` the solution's reasoning for it and its dynamics ("": its ``meaning``)."""

    source: str
    gain: str
    momentum: object
    integrand: object
    held: str
    meaning: str
    derivation: str = ""


@dataclass(frozen=True, eq=False)
class Method:
    """An exercise's method, read from its pack's ``method.yaml`` (:func:`load_method`)."""

    path: Path
    symbols: dict  # name -> ((rows, cols), meaning)
    printed_names: dict  # name -> the name the reports typeset, where it differs
    residual: Residual
    dynamics: Law
    laws: dict  # state -> Law
    definitions: dict  # name -> Law
    states: tuple
    transitions: tuple  # of Rule, in the order they are tried
    thresholds: dict  # name -> float [N m]
    gains: dict  # symbol -> float or tuple of floats
    rules: tuple = field(default=())
    #: the pack's own episode suite (a folder of episode files), or None: the built-in one
    episodes: Path | None = None
    #: the arm of the episodes: a robot's name or a file of the pack; "" the built-in arm
    robot: str = ""
    #: the official solution's statements on the method, in order: id -> (source, says)
    statements: dict = field(default_factory=dict)

    def said(self, cid: str) -> tuple[str, str]:
        """``(source, says)`` of the solution's statement ``cid``: where it is printed and what
        it says, as the pack declares it; ``("", "")`` if the pack does not declare it (its
        study's claim is then left out: :func:`declared_claims`)."""
        return self.statements.get(cid, ("", ""))

    @property
    def initial(self) -> str:
        return self.states[0]

    def final(self, state: str) -> bool:
        """Whether no rule leaves ``state``."""
        return not any(t.source == state for t in self.transitions)

    def reference(self, key: str) -> str:
        """The declared text an answer key asks for (a law, or a rule's default condition)."""
        for law in (self.dynamics, *self.laws.values()):
            if law.key == key:
                return law.text
        for t in self.transitions:
            if t.key == key and not t.accepted:
                return t.text
        raise KeyError(key)

    def in_force(self, rule: str = "") -> list:
        """The transition rules in force, in order, with the alternative ``rule`` ("" the
        default: each pair's first) chosen."""
        chosen = rule or (self.rules[0] if self.rules else "")
        return [t for t in self.transitions if not t.rule or t.rule == chosen]

    def rules_text(self, rule: str = "") -> str:
        """The rules in force (:meth:`in_force`) as one clause for a reader, those of one
        condition said together, in the order they are tried; a B -> A that waits for
        another threshold than the one that led to B is said to be a hysteresis.

        >>> method().rules_text()
        'A → C and B → C when ‖r‖ >= r_severe; A → B when r_mild <= ‖r‖ < r_severe; B → A when ‖r‖ < r_low (a hysteresis: below another threshold than the one that led to B)'
        """
        out = _said(self.in_force(rule))
        return out + (" (a hysteresis: below another threshold than the one that led to B)"
                      if self.hysteresis(rule) else "")

    def rules_naming(self, name: str, rule: str = "") -> str:
        """The rules in force whose condition names the threshold ``name``, said as
        :meth:`rules_text` says them ("" if none does).

        >>> method().rules_naming("r_low"), method().rules_naming("r_mild")
        ('B → A when ‖r‖ < r_low', 'A → B when r_mild <= ‖r‖ < r_severe')
        """
        return _said([t for t in self.in_force(rule) if name in re.findall(r"\w+", t.text)])

    def hysteresis(self, rule: str = "") -> bool:
        """Whether B -> A (the rule in force) names none of the thresholds of A -> B."""
        names = {t.source + t.target: set(re.findall(r"\w+", t.text)) & set(self.thresholds)
                 for t in self.in_force(rule)}
        return "BA" in names and "AB" in names and not names["BA"] & names["AB"]

    def variants(self, key: str) -> list:
        """The accepted alternatives of an answer key's rule."""
        return [t for t in self.transitions if t.key == key and t.accepted]

    def error_ids(self) -> tuple:
        """Every slip and error id the pack's laws declare (ids a rubric rule may credit)."""
        out = [x[0] for law in (self.dynamics, *self.laws.values()) for x in (*law.slips, *law.errors)]
        return tuple(dict.fromkeys(out))

    def law_of(self, key: str):
        """The declared :class:`Law` an answer key asks for, or None (a condition's key)."""
        for law in (self.dynamics, *self.laws.values()):
            if law.key == key:
                return law
        return None

    def shapes(self) -> dict:
        return {n: s for n, (s, _) in self.symbols.items()}

    def sympy(self, tree, conform: bool = False):
        """A declared tree as sympy (:func:`to_sympy`) over the names the reports print."""
        return to_sympy(tree, self.shapes(), conform, self.printed_names)


def _said(rules) -> str:
    """Rules as one clause for a reader, those of one condition said together, in order."""
    said: dict = {}
    for t in rules:
        said.setdefault(t.label.replace("||r||", "‖r‖"), []).append(f"{t.source} → {t.target}")
    return "; ".join(f"{' and '.join(moves)} when {when}" for when, moves in said.items())


def said(cid: str) -> tuple[str, str]:
    """``(source, says)`` of the official solution's statement ``cid`` in the pack in use
    (:meth:`Method.said`)."""
    return method().said(cid)


def declared_claims(built: list, undecided=()) -> list:
    """The claims of ``built`` whose statement the pack in use declares (a study whose
    statement the pack does not make is left out), in their order, then the statements
    ``undecided`` (ids the pack declares and no study of robocheck's decides:
    :func:`~robocheck.analyses.collision_episodes.claims.unstudied`), each undecided and
    saying so."""
    from robocheck.analyses.core.result import Claim, Verdict

    m = method()
    return [c for c in built if c.id in m.statements] + [
        Claim(cid, *m.said(cid), Verdict.UNDECIDED, "no study", {},
              "No study of robocheck's decides this statement: it stands here as the exam "
              "pack declares it, undecided.") for cid in undecided]


def method() -> Method:
    """The method of the exam pack in use (:func:`robocheck.analyses.exams.exam`)."""
    from robocheck.analyses.exams import part

    return part("method", "Exercise 2")


# ---------------------------------------------------------------------------
# reading

_TOP = {"exercise", "symbols", "residual", "dynamics", "laws", "definitions", "states",
        "transitions", "setting", "statements"}
_LAW = {"key", "source", "tau", "printed", "printed_note", "meaning", "accepted", "slips",
        "derivation", "errors"}
_SLIP_KINDS = ("rename", "transpose")
_RULE = {"key", "from", "to", "when", "rule", "accepted"}


def load_method(path: Path, reader_cls) -> Method:
    """Read and check ``method.yaml`` at ``path``; InputError naming the file, the key and
    the line of the first problem (``reader_cls`` is the pack's reader)."""
    from robocheck.analyses.core import yamlsafe

    data, node = yamlsafe.load(path, "exam method")
    return _MethodReader(str(path), node, reader_cls).method(data, path)


class _LawParts:
    """What a law of ``method.yaml`` may declare besides its expression: the variants its
    solution allows, the slips and errors an answer is recognised by, a paragraph of the
    worked answer (a part of :class:`_MethodReader`, whose ``r`` and ``law`` it uses)."""

    def errors(self, items, path, tree, names) -> tuple[tuple, tuple]:
        """The errors an answer to a law is recognised by, ``id: {drop: term, says: text}``
        or ``id: {replace: [term, written], says: text}`` (the term a sub-expression of the
        law, in its syntax), and their words: ``(errors, words)``."""
        from robocheck.analyses.grading.laws import count_nodes, dropped, parse_law
        from robocheck.analyses.grading.parse import ParseError

        if items is None:
            return (), ()
        out, words = [], []
        for eid, where, kind, spec in self._entries(
                items, path, ("drop", "replace"), "error ids to {drop: ...} or {replace: ...}",
                "{drop: term, says: ...} or {replace: [term, written], says: ...}"):
            self.r.mapping(spec, where, {kind, "says"}, {kind, "says"})
            texts = [spec[kind]] if kind == "drop" else spec[kind]
            if not isinstance(texts, list) or len(texts) != (1 if kind == "drop" else 2):
                self.r.fail(where + (kind,), "must be a list of two sub-expressions: [term, written]")
            try:
                trees = [parse_law(str(t), names) for t in texts]
            except ParseError as exc:
                self.r.fail(where + (kind,), str(exc))
            term = trees[0]
            if (dropped(tree, term) == tree if kind == "drop"
                    else not count_nodes(tree, lambda t: t == term)):
                self.r.fail(where + (kind,), f"{str(texts[0])[:40]!r} is not a "
                            f"{'term of a sum' if kind == 'drop' else 'sub-expression'} of the law")
            out.append((eid, kind, term, trees[1] if kind == "replace" else None))
            words.append((eid, self.prose(spec["says"], where + ("says",))))
        return tuple(out), tuple(words)

    def _entries(self, items, path, kinds, mapping: str, shapes: str):
        """``(id, where, kind, spec)`` of a mapping of ids to specs, each with exactly one key
        of ``kinds`` besides an optional ``says`` (``mapping``, ``shapes``: what the
        messages say the mapping and a spec must be)."""
        if not isinstance(items, dict) or not items:
            self.r.fail(path, f"must be a mapping of {mapping}")
        for name, spec in items.items():
            where = path + (name,)
            self._id(name, where)
            found = [k for k in kinds if isinstance(spec, dict) and k in spec]
            if len(found) != 1 or set(spec) - {found[0], "says"}:
                self.r.fail(where, f"must be one of {shapes}")
            yield name, where, found[0], spec

    def _id(self, name, where):
        if not isinstance(name, str) or not name.isidentifier():
            self.r.fail(where, "an id is a name (letters, digits, _)")

    def prose(self, text, path) -> str:
        """A paragraph of the worked answer (optional: ""), its lines joined."""
        return "" if text is None else " ".join(self.r.text(text, path).split())

    def accepted(self, items, path, names, symbols) -> tuple:
        """The variants a law's solution allows: a list of ``{tau, note}``, each a law that
        conforms (shape-checked like the law)."""
        if items is None:
            return ()
        if not isinstance(items, list) or not items:
            self.r.fail(path, "must be a list of {tau: law, note: text}")
        out = []
        for i, spec in enumerate(items):
            self.r.mapping(spec, path + (i,), {"tau", "note"}, {"tau", "note"})
            self.law(spec["tau"], path + (i, "tau"), names, symbols)
            out.append((" ".join(str(spec["tau"]).split()), self.r.text(spec["note"], path + (i, "note"))))
        return tuple(out)

    def slips(self, items, path, symbols) -> tuple[tuple, tuple]:
        """The recognised slips of a law's answers: ``id: {rename: {written: meant}}`` or
        ``id: {transpose: [names]}``, over declared symbols, each with its words (``says``,
        optional): ``(slips, words)``."""
        if items is None:
            return (), ()
        out, words = [], []
        for sid, where, kind, spec in self._entries(
                items, path, _SLIP_KINDS, "slip ids to {rename: ...} or {transpose: ...}",
                "{rename: {written: meant}} or {transpose: [names]}"):
            value = spec[kind]
            if "says" in spec:
                words.append((sid, self.prose(spec["says"], where + ("says",))))
            if kind == "rename":
                ok = isinstance(value, dict) and value and all(
                    a in symbols and b in symbols and a != b for a, b in value.items())
                names_ = tuple(value.items()) if ok else ()
            else:
                ok = isinstance(value, list) and value and all(v in symbols for v in value)
                names_ = tuple(value) if ok else ()
            if not ok:
                self.r.fail(where + (kind,), "must name declared symbols")
            out.append((sid, kind, names_))
        return tuple(out), tuple(words)


class _MethodReader(_LawParts):
    def __init__(self, where, node, reader_cls):
        self.r = reader_cls(where, node)

    def method(self, data, path) -> Method:
        r = self.r
        top = r.mapping(data, (), _TOP, _TOP - {"definitions", "exercise", "statements"})
        symbols = self.symbols(top["symbols"])
        names = tuple(symbols)
        res = r.mapping(top["residual"], ("residual",), {"source", "gain", "momentum", "integrand",
                                                         "held", "meaning", "derivation"},
                        {"source", "gain", "momentum", "integrand", "held"})
        for k in ("gain", "held"):
            if res[k] not in symbols:
                r.fail(("residual", k), f"{str(res[k])[:30]!r} is not a declared symbol")
        residual = Residual(r.text(res["source"], ("residual", "source")), res["gain"],
                            self.law(res["momentum"], ("residual", "momentum"), names, symbols),
                            self.law(res["integrand"], ("residual", "integrand"), names, symbols),
                            res["held"], str(res.get("meaning", "")).strip(),
                            self.prose(res.get("derivation"), ("residual", "derivation")))
        dyn = r.mapping(top["dynamics"], ("dynamics",), {"key", "source", "rdot", "errors"},
                        {"source", "rdot"})
        tree = self.law(dyn["rdot"], ("dynamics", "rdot"), names, symbols)
        errors, words = self.errors(dyn.get("errors"), ("dynamics", "errors"), tree, names)
        dynamics = Law("rdot", str(dyn.get("key", "")), r.text(dyn["source"], ("dynamics", "source")),
                       str(dyn["rdot"]).strip(), tree, errors=errors, words=words)
        states = r.names(top["states"], ("states",))
        if len(states) < 2 or len(set(states)) != len(states):
            r.fail(("states",), "must name two or more different states")
        laws_in = r.mapping(top["laws"], ("laws",), set(states), set(states))
        laws = {s: self.state_law(s, laws_in[s], names, symbols) for s in states}
        defs = {}
        for name, spec in (top.get("definitions") or {}).items():
            path_ = ("definitions", name)
            r.mapping(spec, path_, {"source", "expr"}, {"source", "expr"})
            if name not in symbols:
                r.fail(path_, f"{str(name)[:30]!r} is not a declared symbol")
            defs[name] = Law(name, "", r.text(spec["source"], path_ + ("source",)),
                             str(spec["expr"]).strip(),
                             self.law(spec["expr"], path_ + ("expr",), names, symbols))
        transitions, rules = self.transitions(top["transitions"], states)
        thresholds, gains = self.setting(top["setting"], symbols)
        episodes = self.episodes(top["setting"], path.parent)
        robot = self.robot(top["setting"], path.parent)
        printed_names = {n: str(v["print"]) for n, v in top["symbols"].items()
                         if isinstance(v, dict) and "print" in v}
        return Method(path, symbols, printed_names, residual, dynamics, laws, defs, states, transitions,
                      thresholds, gains, rules, episodes, robot, self.statements(top.get("statements")))

    def statements(self, items) -> dict:
        """The solution's statements: a list of ``{id, source, says}``, ids unique."""
        if items is None:
            return {}
        if not isinstance(items, list):
            self.r.fail(("statements",), "must be a list of {id, source, says}")
        out = {}
        for i, spec in enumerate(items):
            path = ("statements", i)
            self.r.mapping(spec, path, {"id", "source", "says"}, {"id", "source", "says"})
            sid = spec["id"]
            if not isinstance(sid, str) or not re.fullmatch(r"[a-z0-9][a-z0-9_-]{0,60}", sid):
                self.r.fail(path + ("id",), "a statement id is a short name (a-z, 0-9, - and _)")
            if sid in out:
                self.r.fail(path + ("id",), f"statement {sid!r} declared twice")
            out[sid] = (self.prose(spec["source"], path + ("source",)),
                        self.prose(spec["says"], path + ("says",)))
        return out

    def episodes(self, spec, folder: Path) -> Path | None:
        """The pack's episode folder: a plain name beside method.yaml holding episode files."""
        if "episodes" not in spec:
            return None
        name, path = spec["episodes"], ("setting", "episodes")
        if not isinstance(name, str) or not re.fullmatch(r"[\w.-]+", name) or name.startswith("."):
            self.r.fail(path, f"must be the name of a folder beside method.yaml, got {str(name)[:40]!r}")
        if not (folder / name).is_dir() or not any((folder / name).glob("*.yaml")):
            self.r.fail(path, f"{name} is not a folder of episode files (*.yaml) in the pack")
        return folder / name

    def robot(self, spec, folder: Path) -> str:
        """The episodes' arm: a robot's name (checked when a run loads it), or a URDF or
        profile file beside method.yaml (its path)."""
        if "robot" not in spec:
            return ""
        name, path = spec["robot"], ("setting", "robot")
        if not isinstance(name, str) or not re.fullmatch(r"[\w.-]{1,64}", name) or name.startswith("."):
            self.r.fail(path, f"must be a robot's name or a file beside method.yaml, got {str(name)[:40]!r}")
        if name.endswith((".urdf", ".yaml", ".yml")):
            if not (folder / name).is_file():
                self.r.fail(path, f"{name} is not in the pack's folder")
            return str(folder / name)
        return name

    def symbols(self, items) -> dict:
        r = self.r
        if not isinstance(items, dict) or not items:
            r.fail(("symbols",), "must be a mapping of symbol names")
        out = {}
        for name, spec in items.items():
            path = ("symbols", name)
            if not isinstance(name, str) or not name.isidentifier():
                r.fail(path, "a symbol is a name (letters, digits, _)")
            r.mapping(spec, path, {"shape", "meaning", "print"}, {"shape", "meaning"})
            if "print" in spec and not re.fullmatch(r"[A-Za-z][\w,]{0,15}", str(spec["print"])):
                r.fail(path + ("print",), "must be a short name (letters, digits, _ and ,)")
            shape = spec["shape"]
            if not (isinstance(shape, list) and len(shape) == 2 and all(
                    isinstance(n, int) and not isinstance(n, bool) and 1 <= n <= 12 for n in shape)):
                r.fail(path + ("shape",), "must be [rows, columns], integers 1 to 12")
            out[name] = (tuple(shape), r.text(spec["meaning"], path + ("meaning",)))
        return out

    def law(self, text, path, names, symbols):
        from robocheck.analyses.grading.parse import ParseError
        from robocheck.analyses.grading.laws import parse_law

        if not isinstance(text, str):
            self.r.fail(path, "must be a law in the safe syntax, e.g. g + K_r @ r")
        try:
            tree = parse_law(text, names)
        except ParseError as exc:
            self.r.fail(path, str(exc))
        try:
            to_sympy(tree, {n: s for n, (s, _) in symbols.items()})
        except (ValueError, TypeError) as exc:  # sympy's ShapeError is a ValueError
            from robocheck.analyses.grading.laws import law_text

            self.r.fail(path, f"{law_text(tree)}: the sizes do not match ({exc})")
        return tree

    def state_law(self, state, spec, names, symbols) -> Law:
        r, path = self.r, ("laws", state)
        r.mapping(spec, path, _LAW, {"source", "tau"})
        tree = self.law(spec["tau"], path + ("tau",), names, symbols)
        printed_tree = None
        if "printed" in spec:
            from robocheck.analyses.grading.laws import parse_law
            from robocheck.analyses.grading.parse import ParseError

            try:  # as printed: read, not shape-checked (a printed slip may not conform)
                printed_tree = parse_law(spec["printed"], names)
            except ParseError as exc:
                r.fail(path + ("printed",), str(exc))
        slips, slip_words = self.slips(spec.get("slips"), path + ("slips",), symbols)
        errors, error_words = self.errors(spec.get("errors"), path + ("errors",), tree, names)
        return Law(state, str(spec.get("key", "")), r.text(spec["source"], path + ("source",)),
                   " ".join(str(spec["tau"]).split()), tree, " ".join(str(spec.get("meaning", "")).split()),
                   printed_tree, self.accepted(spec.get("accepted"), path + ("accepted",), names, symbols),
                   slips, self.prose(spec.get("derivation"), path + ("derivation",)), errors,
                   slip_words + error_words, self.prose(spec.get("printed_note"), path + ("printed_note",)))

    def transitions(self, items, states):
        from robocheck.analyses.grading.conditions import parse_condition
        from robocheck.analyses.grading.parse import ParseError

        r = self.r
        if not isinstance(items, list) or not items:
            r.fail(("transitions",), "must be a non-empty list of rules")
        out, pairs = [], {}
        for i, spec in enumerate(items):
            path = ("transitions", i)
            r.mapping(spec, path, _RULE, {"from", "to", "when"})
            for k in ("from", "to"):
                if spec[k] not in states:
                    r.fail(path + (k,), f"{str(spec[k])[:20]!r} is not a state ({', '.join(states)})")
            if spec["from"] == spec["to"]:
                r.fail(path, "a rule leaves its state")
            try:
                tree = parse_condition(str(spec["when"]))
            except ParseError as exc:
                r.fail(path + ("when",), str(exc))
            try:
                label = condition_label(tree)
                _band(tree, {n: float(k + 1) for k, n in enumerate(THRESHOLD_NAMES)})
            except ValueError as exc:
                r.fail(path + ("when",), str(exc))
            rule = str(spec.get("rule", ""))
            pair = (spec["from"], spec["to"])
            pairs.setdefault(pair, []).append(rule)
            out.append(Rule(str(spec.get("key", "")), spec["from"], spec["to"],
                            str(spec["when"]).strip(), tree, label, rule,
                            bool(spec.get("accepted", False))))
        rules: tuple = ()
        for pair, names in pairs.items():
            if len(names) > 1:
                if rules or not all(names) or len(set(names)) != len(names):
                    r.fail(("transitions",), f"the alternatives {pair[0]} -> {pair[1]} need each "
                                             "a different rule name (one pair of states may have them)")
                rules = tuple(names)
        return tuple(out), rules

    def setting(self, spec, symbols):
        from robocheck.analyses.arm6r.statemachine import Thresholds

        r = self.r
        r.mapping(spec, ("setting",), {"thresholds", "gains", "episodes", "robot"},
                  {"thresholds", "gains"})
        th = r.mapping(spec["thresholds"], ("setting", "thresholds"), set(THRESHOLD_NAMES),
                       set(THRESHOLD_NAMES))
        for k, v in th.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                r.fail(("setting", "thresholds", k), f"must be a number [N m], got {str(v)[:20]!r}")
        try:
            Thresholds(**{k: float(v) for k, v in th.items()})
        except ValueError as exc:
            name, _, message = str(exc).partition(": ")
            r.fail(("setting", "thresholds", name), message)
        gains = {}
        for k, v in (spec["gains"] or {}).items():
            path = ("setting", "gains", k)
            if k not in symbols:
                r.fail(path, f"{str(k)[:30]!r} is not a declared symbol")
            rows = symbols[k][0][0]
            values = v if isinstance(v, list) else [v]
            if not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                       and x > 0 for x in values) or len(values) not in (1, rows):
                r.fail(path, f"must be a positive number or {rows} of them (a diagonal)")
            gains[k] = float(values[0]) if not isinstance(v, list) else tuple(float(x) for x in values)
        return {k: float(v) for k, v in th.items()}, gains


# ---------------------------------------------------------------------------
# sympy forms (for the reports)

def to_sympy(tree, shapes: dict, conform: bool = False, names: dict | None = None):
    """The law ``tree`` as unevaluated sympy matrix expressions over ``MatrixSymbol``\\ s of
    ``shapes`` (name -> (rows, cols)), in the order written.  ``conform`` reads a square
    factor whose declared size does not fit its neighbour at the neighbour's size (how
    the printed eq. (12) can only be read); ``names`` renames symbols (name -> printed).

    >>> m = method()
    >>> str(to_sympy(m.laws["C"].tree, m.shapes()))
    'K_r*r + g'
    """
    import sympy as sp

    from robocheck.analyses.grading import laws as L

    def build(t, want_rows=None):
        if isinstance(t, L.Name):
            rows, cols = shapes[t.name]
            if conform and want_rows is not None and rows == cols and rows != want_rows:
                rows = cols = want_rows
            if t.name == "I" and rows == cols:  # the identity of the law syntax
                return sp.Identity(rows)
            return sp.MatrixSymbol((names or {}).get(t.name, t.name), rows, cols)
        if isinstance(t, L.Neg):
            return sp.MatMul(sp.S.NegativeOne, build(t.arg), evaluate=False)
        if isinstance(t, L.Scale):
            return sp.MatMul(sp.Rational(t.factor.numerator, t.factor.denominator), build(t.arg),
                             evaluate=False)
        if isinstance(t, L.Transpose):
            return build(t.arg).T
        if isinstance(t, L.Inv):
            return build(t.arg).I
        if isinstance(t, L.Add):
            return sp.MatAdd(*[build(x) for x in t.terms], evaluate=False)
        factors = [build(t.factors[0])]
        for f in t.factors[1:]:
            factors.append(build(f, factors[-1].shape[1]))
        out = sp.MatMul(*factors, evaluate=False)
        out.shape  # noqa: B018 -- validate
        for a, b in zip(factors, factors[1:]):
            if a.shape[1] != b.shape[0]:
                raise ValueError(f"{a.shape} times {b.shape}")
        return out

    return build(tree)


def condition_sympy(tree):
    """A condition tree as a sympy relation over ``||r||`` and the thresholds, in the order
    written (a chained comparison as ``And``)."""
    import sympy as sp

    from robocheck.analyses.core.symbols import Norm
    from robocheck.analyses.grading import conditions as K

    ops = {"<": sp.StrictLessThan, "<=": sp.LessThan, ">": sp.StrictGreaterThan,
           ">=": sp.GreaterThan}

    def operand(o):
        if isinstance(o, K.Var):
            return Norm(sp.Symbol("r")) if o.name == "norm_r" else sp.Symbol(o.name, positive=True)
        if isinstance(o, K.Const):
            return sp.Rational(o.value.numerator, o.value.denominator)
        a, b = operand(o.left), operand(o.right)
        return {"+": sp.Add, "-": lambda x, y: sp.Add(x, -y), "*": sp.Mul,
                "/": lambda x, y: sp.Mul(x, 1 / y)}[o.op](a, b)

    def build(t):
        if isinstance(t, K.AllOf):
            return sp.And(*[build(p) for p in t.parts], evaluate=False)
        return ops[t.op](operand(t.left), operand(t.right), evaluate=False)

    return build(tree)


_FLIP = {"<": ">", "<=": ">=", ">": "<", ">=": "<="}


def _oriented(comparison):
    """``(op, other)`` of a comparison read with ``norm_r`` on the left (``r_low > norm_r``
    is ``norm_r < r_low``); ValueError unless exactly one side is ``norm_r`` alone and the
    other does not mention it."""
    from robocheck.analyses.grading import conditions as K

    def is_norm(o):
        return isinstance(o, K.Var) and o.name == "norm_r"

    if is_norm(comparison.left):
        op, other = comparison.op, comparison.right
    elif is_norm(comparison.right):
        op, other = _FLIP[comparison.op], comparison.left
    else:
        raise ValueError("each comparison compares norm_r with the thresholds")
    if "norm_r" in K._operand_text(other):
        raise ValueError("norm_r is compared with the thresholds, not with itself")
    return op, other


def _comparisons(tree) -> tuple:
    from robocheck.analyses.grading.conditions import AllOf

    return tree.parts if isinstance(tree, AllOf) else (tree,)


def condition_label(tree) -> str:
    """The condition as traces and reports print it: ``||r||`` for ``norm_r``, two
    comparisons that share their middle operand chained.

    >>> from robocheck.analyses.grading.conditions import parse_condition
    >>> condition_label(parse_condition("norm_r >= r_mild and norm_r < r_severe"))
    'r_mild <= ||r|| < r_severe'
    """
    from robocheck.analyses.grading.conditions import _operand_text as text

    parts = [_oriented(c) for c in _comparisons(tree)]
    if len(parts) == 2 and {parts[0][0][0], parts[1][0][0]} == {"<", ">"}:
        lower, upper = (parts[0], parts[1]) if parts[0][0][0] == ">" else (parts[1], parts[0])
        return f"{text(lower[1])} {_FLIP[lower[0]]} ||r|| {upper[0]} {text(upper[1])}"
    return " and ".join(f"||r|| {op} {text(other)}" for op, other in parts)


# ---------------------------------------------------------------------------
# the transition function

def _band(tree, thresholds: dict):
    """The condition as a band of ``||r||``: ``(lo, lo_closed, hi, hi_closed)``."""
    from robocheck.analyses.grading.conditions import _value

    lo, lo_closed, hi, hi_closed = -math.inf, False, math.inf, False
    for c in _comparisons(tree):
        op, other = _oriented(c)
        bound = float(_value(other, thresholds))
        if not math.isfinite(bound):
            raise ValueError(f"a bound of norm_r is not a finite number ({bound})")
        if op in (">", ">="):
            if bound > lo or (bound == lo and op == ">"):
                lo, lo_closed = bound, op == ">="
        elif bound < hi or (bound == hi and op == "<"):
            hi, hi_closed = bound, op == "<="
    return lo, lo_closed, hi, hi_closed


def transition_table(m: Method, thresholds: dict, rule: str = "") -> dict:
    """state -> the rules leaving it, in order, as ``(target, lo, lo_closed, hi,
    hi_closed, label)``: the band of ``||r||`` where each fires, for these thresholds
    (name -> N m) and the alternative ``rule`` (default: each pair's first)."""
    return _table(m, tuple(sorted(thresholds.items())), rule)


@functools.lru_cache(maxsize=256)
def _table(m: Method, thresholds: tuple, rule: str) -> dict:
    th = dict(thresholds)
    out: dict = {s: [] for s in m.states}
    for t in m.in_force(rule):
        out[t.source].append((t.target, *_band(t.tree, th), t.label))
    return {s: tuple(v) for s, v in out.items()}


def keep_band(rows) -> tuple[float, float]:
    """``[lo, hi)`` of ``||r||`` inside which none of ``rows`` can fire (conservative: a
    value outside may still keep the state; the caller asks the table then)."""
    lo, hi = -math.inf, math.inf
    for _, a, a_closed, b, b_closed, _ in rows:
        if a == -math.inf:  # fires below b: keep from b on
            lo = max(lo, math.nextafter(b, math.inf) if b_closed else b)
    for _, a, a_closed, b, b_closed, _ in rows:
        if a != -math.inf and a >= lo:  # fires from a on
            hi = min(hi, a if a_closed else math.nextafter(a, math.inf))
    return lo, hi


# ---------------------------------------------------------------------------
# the declared observer, one control period

def declared_step(m: Method, values: dict, prev: dict, dt: float) -> dict:
    """One period of the residual as declared, discretised as the simulator's observer
    is: the held input exact over the period (zero-order hold), the rest of the integrand
    by the trapezoidal rule, solved for ``r_k`` (the integrand is affine in ``r``).

    ``values``: the symbols at ``t_k`` (``r`` is not read); ``prev``: ``{"S", "rest",
    "r", "held", "p0"}`` of ``t_{k-1}`` (``S`` the integral so far, ``rest`` the
    integrand without the held input at ``t_{k-1}``).  Returns the same keys at ``t_k``.
    """
    import numpy as np

    from robocheck.analyses.grading.laws import evaluate

    res = m.residual
    n = m.symbols["r"][0][0]
    zero = np.zeros((n, 1))
    gain = np.asarray(values[res.gain], float)

    at_rest = {**values, res.held: zero}
    rest = evaluate(res.integrand, {**at_rest, "r": zero})
    dR = _derivative(res.integrand, "r", n, at_rest)  # d integrand / d r (the identity in (9))
    base = prev["S"] + dt * prev["held"] + dt / 2 * (prev["rest"] + rest + dR @ prev["r"])
    momentum = evaluate(res.momentum, values)
    # r = K (p - p0 - base - dt/2 dR r)  =>  (I + K dR dt/2) r = K (p - p0 - base)
    r = np.linalg.solve(np.eye(n) + gain @ dR * (dt / 2), gain @ (momentum - prev["p0"] - base))
    return {"S": base + dt / 2 * dR @ r, "rest": rest, "r": r, "p0": prev["p0"]}


# ---------------------------------------------------------------------------
# the declared residual as coefficients, for the audits' closed forms

def _derivative(tree, wrt: str, n: int, values: dict):
    """The (constant) derivative of the affine ``tree`` along the ``n``-vector ``wrt`` at
    ``values``, column by column."""
    import numpy as np

    from robocheck.analyses.grading.laws import evaluate

    zero = evaluate(tree, {**values, wrt: np.zeros((n, 1))})
    return np.hstack([evaluate(tree, {**values, wrt: np.eye(n)[:, [j]]}) - zero for j in range(n)])


def _diagonal(m: Method, tree, wrt: str, values: dict, what: str):
    """The derivative of the affine ``tree`` along ``wrt``, as its diagonal (a ValueError
    names ``what`` when it is not diagonal)."""
    import numpy as np

    D = _derivative(tree, wrt, m.symbols[wrt][0][0], values)
    if np.count_nonzero(D - np.diag(np.diag(D))):
        raise ValueError(f"{what}: not diagonal in {wrt}, which the audits' closed forms need")
    return np.diag(D).copy()


def _zeros(m: Method) -> dict:
    import numpy as np

    return {name: np.zeros(shape) for name, (shape, _) in m.symbols.items()}


def residual_dynamics(m: Method, gain) -> tuple:
    """``(a, b)`` (6,) of the declared residual dynamics (10) read as ``rdot = a r + b tau_c``
    for the observer gain's diagonal ``gain`` (for (10) as printed: ``a = -K``, ``b = K``).

    >>> residual_dynamics(method(), [2.0] * 6)[0].tolist()
    [-2.0, -2.0, -2.0, -2.0, -2.0, -2.0]
    """
    import numpy as np

    values = {**_zeros(m), m.residual.gain: np.diag(np.asarray(gain, float))}
    tree = m.dynamics.tree
    return (_diagonal(m, tree, "r", values, f"{m.dynamics.source}"),
            _diagonal(m, tree, "tau_c", values, f"{m.dynamics.source}"))


def residual_feedback(m: Method, gain):
    """The diagonal of ``K d(integrand)/dr`` of the declared residual (9) (``K`` itself for
    (9) as printed): the rate at which a difference of two residual runs decays."""
    import numpy as np

    dR = _diagonal(m, m.residual.integrand, "r", _zeros(m), m.residual.source)
    return np.asarray(gain, float) * dR


def plain(tree) -> str:
    """A law as prose writes it: the law syntax with the matrix product as juxtaposition.

    >>> plain(method().dynamics.tree)
    'K (tau_c - r)'
    """
    from robocheck.analyses.grading.laws import law_text

    return law_text(tree).replace(" @ ", " ")
