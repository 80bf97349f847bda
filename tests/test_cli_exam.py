"""robocheck exam new / exam check: a teacher's copy of the built-in pack, and a pack
read and checked with one clear line for what is wrong (exit 2), nothing overwritten."""

from pathlib import Path

import pytest
from click.testing import CliRunner

from robocheck.analyses.exams import BUILTIN_PACKS, exam
from robocheck.cli.main import cli

PACK = BUILTIN_PACKS["robotics2-2017-09-21"]


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def one_line(result) -> str:
    assert result.exit_code == 2, result.output
    lines = [l for l in result.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and lines[0].startswith("robocheck: error: "), result.stderr
    assert "Traceback" not in result.output
    return lines[0]


def test_new_copies_the_pack_and_check_reads_it(tmp_path):
    dest = tmp_path / "mine"
    done = invoke("exam", "new", dest)
    files = sorted(p.relative_to(dest).as_posix() for p in dest.rglob("*") if p.is_file())
    episodes = sorted(p.name for p in (PACK / "episodes").glob("*.yaml"))
    assert done.exit_code == 0 and f"{6 + len(episodes)} files" in done.stdout, done.output
    assert files == sorted(["exam.txt", "exam.yaml", "exercise1.yaml", "method.yaml",
                            "rp-inclined.yaml", "rubric.yaml"] + [f"episodes/{n}" for n in episodes])
    assert len(episodes) > 5
    assert all((dest / f).read_bytes() == (PACK / f).read_bytes() for f in files)
    checked = invoke("exam", "check", dest)
    e = exam()
    assert checked.exit_code == 0, checked.output
    assert checked.stdout.strip() == (f"{e.id}: {e.title}: 2 exercises, {len(e.questions)} questions, "
                                      f"{len(e.keys)} answer keys, 17 printed formulas, a method of 3 "
                                      f"laws, 5 rules and 28 statements, {len(episodes)} episodes, "
                                      "25 points")


def test_an_edited_pack_is_read_with_its_edits(tmp_path):
    dest = tmp_path / "mine"
    assert invoke("exam", "new", dest).exit_code == 0
    text = (dest / "exam.yaml").read_text().replace("title: Robotics II, 21 September 2017",
                                                     "title: Robotics II, 3 June 2031")
    (dest / "exam.yaml").write_text(text)
    rubric = (dest / "rubric.yaml").read_text().replace("  tau_B:\n    points: 3\n",
                                                         "  tau_B:\n    points: 5\n")
    (dest / "rubric.yaml").write_text(rubric)
    out = invoke("exam", "check", dest).stdout
    assert "Robotics II, 3 June 2031" in out and "27 points" in out


@pytest.mark.parametrize("setup, args, fragment", [
    (lambda d: (d.mkdir(), (d / "keep.txt").write_text("mine")), ["exam", "new", "{d}"],
     "is a folder that is not empty"),
    (lambda d: d.write_text("a file"), ["exam", "new", "{d}"], "is a file"),
    (lambda d: None, ["exam", "new", "{d}", "--from", "robotics2-2017-09-22"],
     "unknown exam pack 'robotics2-2017-09-22'; did you mean 'robotics2-2017-09-21'?"),
    (lambda d: d.mkdir(), ["exam", "check", "{d}"], "exam.yaml: exam pack not found"),
])
def test_bad_use_is_one_line_and_touches_nothing(tmp_path, setup, args, fragment):
    d = tmp_path / "dest"
    setup(d)
    before = sorted(p.name for p in tmp_path.rglob("*"))
    line = one_line(invoke(*[a.replace("{d}", str(d)) for a in args]))
    assert fragment in line
    assert sorted(p.name for p in tmp_path.rglob("*")) == before
    if d.is_dir() and (d / "keep.txt").exists():
        assert (d / "keep.txt").read_text() == "mine"


def test_a_broken_copy_is_refused_at_its_line(tmp_path):
    dest = tmp_path / "mine"
    assert invoke("exam", "new", dest).exit_code == 0
    text = (dest / "exam.yaml").read_text()
    (dest / "exam.yaml").write_text(text.replace("keys: [qdd0]", "keys: [qdd0, M]"))
    line = one_line(invoke("exam", "check", dest))
    assert "exam.yaml:" in line and "asked for by questions 1.1 and 1.2" in line
    (dest / "exam.yaml").write_text(text)
    rubric = (dest / "rubric.yaml").read_text()
    (dest / "rubric.yaml").write_text(rubric.replace("  M:\n    points: 2\n", "  M:\n    points: x\n"))
    line = one_line(invoke("exam", "check", dest))
    assert "rubric.yaml" in line and "keys.M.points: must be a number" in line


# -- --exam DIR: run, report, grade, answer-keys and examples use a teacher's pack --------


def _pack(tmp_path, edits=(), rubric_edits=(), method_edits=()):
    dest = tmp_path / "pack"
    assert invoke("exam", "new", dest).exit_code == 0
    for name, changes in (("exam.yaml", edits), ("rubric.yaml", rubric_edits),
                          ("method.yaml", method_edits)):
        text = (dest / name).read_text()
        for old, new in changes:
            assert old in text, old
            text = text.replace(old, new, 1)
        (dest / name).write_text(text)
    return dest


RETITLED = [("title: Robotics II, 21 September 2017", "title: Robotics II, 3 June 2031"),
            ("Determine the symbolic expression of", "Derive the symbolic expression of")]


def test_run_quotes_the_pack_in_use_and_puts_the_environment_back(tmp_path):
    import json
    import os

    from robocheck.analyses.exams import EXAM_ENV

    pack = _pack(tmp_path, RETITLED)
    done = invoke("run", "rp-model", "--exam", pack, "-p", "samples=20", "-f", "json,html",
                  "-o", tmp_path / "out", "-q")
    assert done.exit_code == 0, done.output
    doc = json.loads((tmp_path / "out" / "rp-model.json").read_text())
    q12 = next(q for q in doc["questions"] if q["id"] == "1.2")
    assert q12["text"].startswith("Derive the symbolic expression of")
    html = (tmp_path / "out" / "rp-model.html").read_text()
    assert "Robotics II, 3 June 2031 · Exercise 1" in html and "21 September 2017" not in html
    assert EXAM_ENV not in os.environ and exam().title == "Robotics II, 21 September 2017"


def test_grade_and_answer_keys_follow_the_pack_s_points_and_id(tmp_path):
    import json

    official = Path(__file__).resolve().parents[1] / "examples" / "submissions" / "official.yaml"
    pack = _pack(tmp_path, rubric_edits=[("  tau_B:\n    points: 3\n", "  tau_B:\n    points: 5\n")])
    done = invoke("grade", official, "--exam", pack, "-f", "json", "-o", tmp_path / "g", "-q", "-j", "1")
    assert done.exit_code == 0, done.output
    graded = json.loads(next((tmp_path / "g").glob("*.json")).read_text())
    assert '"max_score": 27.0' in json.dumps(graded) and '"max_score": 25.0' not in json.dumps(graded)
    renamed = _pack(tmp_path / "b", [("id: robotics2-2017-09-21", "id: robotics2-2031-06-03")])
    keys = invoke("answer-keys", "--exam", renamed)
    assert keys.exit_code == 0 and "exam: robotics2-2031-06-03" in keys.stdout
    # a submission naming another exam is unreadable, and the rest of a stack is graded
    other = invoke("grade", official, "--exam", renamed, "-f", "json", "-o", tmp_path / "h", "-q")
    assert other.exit_code == 1
    assert "exam must be robotics2-2031-06-03, got" in \
        (tmp_path / "h" / "grades.json").read_text()


def test_a_pack_the_judges_cannot_grade_is_refused(tmp_path):
    official = Path(__file__).resolve().parents[1] / "examples" / "submissions" / "official.yaml"
    pack = _pack(tmp_path, [("{name: q2_min, kind: expression,", "{name: q2_min, kind: law,")])
    line = one_line(invoke("grade", official, "--exam", pack, "-o", tmp_path / "g"))
    assert "answer keys q2_min: robocheck judges only the keys" in line
    assert not (tmp_path / "g").exists()
    line = one_line(invoke("grade", official, "--exam", pack, "--scheduler", "tcp://h:1",
                           "-o", tmp_path / "g"))
    assert "answer keys q2_min" in line  # the pack is checked first
    good = _pack(tmp_path / "b")
    line = one_line(invoke("grade", official, "--exam", good, "--scheduler", "tcp://h:1",
                           "-o", tmp_path / "g"))
    assert "a Dask cluster's workers do not see the pack" in line


def test_a_printed_statement_made_wrong_is_found_wrong(tmp_path):
    import json

    # eq. (3) with I2 dropped on purpose: rp-model's claim on it must follow the pack
    pack = _pack(tmp_path, [('expr: "[[I1 + I2 + m2*q2**2, 0], [0, m2]]"',
                             'expr: "[[I1 + m2*q2**2, 0], [0, m2]]"')])
    done = invoke("run", "rp-model", "--exam", pack, "-p", "samples=20", "-f", "json",
                  "-o", tmp_path / "out", "-q")
    assert done.exit_code == 0, done.output  # a false claim is a finding, not a failure
    claims = {c["id"]: c for c in json.loads((tmp_path / "out" / "rp-model.json").read_text())["claims"]}
    assert claims["eq-3"]["verdict"] == "does not hold"
    assert claims["c"]["verdict"] == "holds"  # the other statements as printed still hold
    builtin = json.loads((Path(__file__).resolve().parent / "pinned" / "rp-model.json").read_text())
    assert {c["id"]: c["verdict"] for c in builtin["claims"]}["eq-3"] == "holds"


def test_a_statement_that_does_not_parse_is_refused_at_its_line(tmp_path):
    pack = _pack(tmp_path, [('expr: "-d_c2"', 'expr: "__import__(\'os\')"')])
    line = one_line(invoke("exam", "check", pack))
    lines = (pack / "exam.yaml").read_text().splitlines()
    at = next(i for i, l in enumerate(lines, 1) if "__import__" in l)
    assert f"exam.yaml:{at}: statements.q2-min:" in line
    line = one_line(invoke("run", "rp-model", "--exam", pack, "-o", tmp_path / "out"))
    assert "statements.q2-min" in line and not (tmp_path / "out").exists()


def test_h_extrema_checks_the_pack_s_formula_for_the_maximiser(tmp_path):
    import json

    # the printed q2,max* with the L2^2/12 term dropped on purpose
    pack = _pack(tmp_path, [('expr: "-L2/2 + sqrt((L2/2)**2 + I1/m2 + L2**2/12)"',
                             'expr: "-L2/2 + sqrt((L2/2)**2 + I1/m2)"')])
    done = invoke("run", "h-extrema", "--exam", pack, "-p", "ratios=50,1,0.01", "-p", "samples=200",
                  "-f", "json", "-o", tmp_path / "out", "-q")
    assert done.exit_code == 0, done.output
    claims = {c["id"]: c["verdict"] for c in
              json.loads((tmp_path / "out" / "h-extrema.json").read_text())["claims"]}
    assert claims["q2max-formula"] == "does not hold" and claims["h-rod"] == "holds"
    pinned = json.loads((Path(__file__).resolve().parent / "pinned" / "h-extrema.json").read_text())
    assert {c["id"]: c["verdict"] for c in pinned["claims"]}["q2max-formula"] == "holds"


def test_a_pack_without_a_statement_an_analysis_checks_is_one_line(tmp_path):
    pack = _pack(tmp_path, [('  - {id: q2-min, source: "text after eq. (8)", question: "1.3.a", '
                             'expr: "-d_c2"}\n', "")])
    line = one_line(invoke("run", "rp-model", "--exam", pack, "-o", tmp_path / "out"))
    assert "statements: rp-model checks q2-min, which the pack does not state" in line
    assert not (tmp_path / "out").exists()


def test_check_names_a_declared_law_the_kernels_do_not_implement(tmp_path):
    pack = _pack(tmp_path, method_edits=[("tau: g + K_r @ r", "tau: g + 2 * K_r @ r")])
    done = invoke("exam", "check", pack)
    assert done.exit_code == 0, done.output
    notes = [l for l in done.stdout.splitlines() if l.startswith("note:")]
    assert notes == ["note: the simulator's kernels do not implement eq. (13) as this pack "
                     "declares it: collision-episodes' check kernels-follow-the-method will fail"]
    assert not [l for l in invoke("exam", "check", _pack(tmp_path / "b")).stdout.splitlines()
                if l.startswith("note:")]


def _episodes_run(out, *exam_args):
    import json

    ep = PACK / "episodes"
    done = invoke("run", "collision-episodes", *exam_args, "-p",
                  f"episodes={ep / 'mild-forearm-contact.yaml'},{ep / 'severe-ee-impact.yaml'}",
                  "-p", "studies=0", "-f", "json", "-o", out, "-q")
    doc = json.loads((out / "collision-episodes.json").read_text())
    return done, doc, {e["name"]: e for e in doc["data"]["episodes"]}


def _c_entry_row(out, name):
    """The first CSV row of episode ``name`` in state C (the transition sample is kept)."""
    import csv

    with open(out / "collision-episodes" / f"{name}.csv") as f:
        return next(row for row in csv.DictReader(f) if row["state"] == "C")


def test_episodes_and_grades_follow_an_edited_threshold_gain_and_rule(tmp_path):
    """A teacher's pack: r_mild 2 -> 4.5 N m, K_r 0.5 -> 1.5, A -> B at r_mild < ||r|| (strict).
    The expected values are the edits themselves: the runs before the edit are the built-in
    pack's, the law (13) tau = g + K_r r gives the change of the torque at the first sample
    in C, where both runs share their whole history."""
    import json

    pack = _pack(tmp_path, method_edits=[
        ("thresholds: {r_low: 1.0, r_mild: 2.0, r_severe: 6.0}",
         "thresholds: {r_low: 1.0, r_mild: 4.5, r_severe: 6.0}"),
        ("    K_r: 0.5\n", "    K_r: 1.5\n"),
        ('when: "r_mild <= norm_r < r_severe"', 'when: "r_mild < norm_r < r_severe"')])
    before, doc0, eps0 = _episodes_run(tmp_path / "o0")
    after, doc1, eps1 = _episodes_run(tmp_path / "o1", "--exam", pack)
    assert before.exit_code == 0, before.output
    # the threshold: every episode runs with it, and the 6 N forearm contact is no longer mild
    assert {e["r_mild"] for e in eps0.values()} == {2.0}
    assert {e["r_mild"] for e in eps1.values()} == {4.5}
    assert eps0["mild-forearm-contact"]["states"] == ["A", "B", "A"]
    assert eps1["mild-forearm-contact"]["states"] == ["A"]
    # ... so its expected sequence (the episode file's A, B, A) fails: a behaviour finding
    # about the method on that episode (not a failure of the tool), exit 0
    checks = {c["id"]: c for c in doc1["checks"]}
    assert after.exit_code == 0 and checks["mild-forearm-contact:expected-states"]["passed"] is False
    assert checks["mild-forearm-contact:expected-states"]["status"] == "finding"
    # the edited rule is what the simulator ran, and its kernels are still the declaration's
    assert checks["transitions-follow-the-method"]["passed"] is True
    assert checks["kernels-follow-the-method"]["passed"] is True
    shown = {q["key"]: q.get("expr") for q in doc1["quantities"]}
    assert shown["condition_A_to_B"] == "(r_mild < Norm(r)) & (Norm(r) < r_severe)"
    assert {q["key"]: q.get("expr") for q in doc0["quantities"]}["condition_A_to_B"] == \
        "(r_mild <= Norm(r)) & (Norm(r) < r_severe)"
    # the gain: the severe impact enters C at the same sample, then law (13) reacts 3x harder
    t0 = [t["t"] for t in eps0["severe-ee-impact"]["transitions"]]
    assert t0 == [t["t"] for t in eps1["severe-ee-impact"]["transitions"]]
    row0, row1 = _c_entry_row(tmp_path / "o0", "severe-ee-impact"), _c_entry_row(tmp_path / "o1", "severe-ee-impact")
    assert row0["t"] == row1["t"] and float(row0["t"]) == pytest.approx(t0[0])
    for j in range(1, 7):
        r, dtau = float(row1[f"r_{j}"]), float(row1[f"tau_{j}"]) - float(row0[f"tau_{j}"])
        assert float(row0[f"r_{j}"]) == pytest.approx(r, rel=1e-5)
        assert dtau == pytest.approx((1.5 - 0.5) * r, rel=1e-4, abs=1e-4)
    # the grades: the official answer A -> B with r_mild <= ||r|| now differs at r_mild itself
    official = Path(__file__).resolve().parents[1] / "examples" / "submissions" / "official.yaml"
    done = invoke("grade", official, "--exam", pack, "-f", "json", "-o", tmp_path / "g", "-q", "-j", "1")
    graded = json.loads(next((tmp_path / "g").glob("*.json")).read_text())
    text = json.dumps(graded)
    assert done.exit_code == 0, done.output
    answers = {a["key"]: a for s in graded.get("submissions", [graded]) for a in _answers(s)}
    assert answers["trans_AB"]["verdict"] == "incorrect"
    assert answers["trans_AC"]["verdict"] == "correct" and answers["tau_C"]["verdict"] == "correct"
    assert "r_mild < norm_r < r_severe" in text


def _answers(doc):
    """Every judged answer of a grades document (a list of dicts with key and verdict)."""
    out = []

    def walk(x):
        if isinstance(x, dict):
            if "key" in x and "verdict" in x:
                out.append(x)
            for v in x.values():
                walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)
    walk(doc)
    return out


@pytest.mark.parametrize("old, new, fragment", [
    ("tau: g + K_r @ r", "tau: g + K_q @ r", "laws.C.tau: unknown name"),
    ("tau: g + K_r @ r", "tau: g + J_p @ r", "laws.C.tau: g + J_p @ r: the sizes do not match"),
    ("tau: g + K_r @ r", "tau: __import__('os')", "laws.C.tau: "),
    ('when: "norm_r >= r_severe"}', 'when: "r_low >= r_severe"}',
     "transitions.0.when: each comparison compares norm_r with the thresholds"),
    ('when: "norm_r >= r_severe"}', 'when: "norm_r >= r_huge"}', "transitions.0.when: unknown name"),
    ("{key: trans_AC, from: A, to: C,", "{key: trans_AC, from: A, to: D,", "transitions.0.to: 'D' is not a state"),
    ("r_mild: 2.0, r_severe: 6.0}", "r_mild: 0.5, r_severe: 6.0}",
     "setting.thresholds.r_mild: must be > r_low (1), got 0.5"),
    ("    K_r: 0.5\n", "    K_r: -0.5\n", "setting.gains.K_r: must be a positive number or 6 of them"),
    ("    K_Pp: 400.0\n", "    K_Pp: [1, 2]\n", "setting.gains.K_Pp: must be a positive number or 3 of them"),
    ("  gain: K\n", "  gain: Kappa\n", "residual.gain: 'Kappa' is not a declared symbol"),
    ("  M: {shape: [6, 6],", "  M: {shape: [6, 0],", "symbols.M.shape: must be [rows, columns]"),
])
def test_a_broken_method_is_refused_at_its_line(tmp_path, old, new, fragment):
    """method.yaml's problems: one line naming the file, the key path and the line."""
    pack = _pack(tmp_path, method_edits=[(old, new)])
    line = one_line(invoke("exam", "check", pack))
    assert "method.yaml:" in line and fragment in line, line
    number = int(line.split("method.yaml:")[1].split(":")[0])
    lines = (pack / "method.yaml").read_text().splitlines()
    key = fragment.split(":")[0].split(".")[-1]
    assert key in lines[number - 1] or new.split(":")[0].strip(" -{") in lines[number - 1], \
        (number, lines[number - 1])


def _exercise1_pack(tmp_path, old, new):
    pack = _pack(tmp_path)
    path = pack / "exercise1.yaml"
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))
    return pack


def test_exercise1_parameters_and_domain_follow_the_pack(tmp_path, monkeypatch):
    import json

    import sympy as sp

    pack = _exercise1_pack(tmp_path, "  m2: 1.0 ", "  m2: 2.0 ")
    done = invoke("run", "rp-model", "--exam", pack, "-p", "samples=20", "-f", "json",
                  "-o", tmp_path / "out", "-q")
    assert done.exit_code == 0, done.output
    params = {p["name"]: p for p in json.loads((tmp_path / "out" / "rp-model.json").read_text())["params"]}
    assert params["m2"]["value"] == 2.0 and params["m2"]["source"] == "default"
    assert params["I2"]["value"] == pytest.approx(2.0 * 0.5**2 / 12)  # m2*L2**2/12 follows m2
    # the domain: the stroke made one-sided, so |q2 + d_c2| and q2 + d_c2 agree on it
    from robocheck.analyses.core.compare import equivalent
    from robocheck.analyses.core.symbols import d_c2, q2
    from robocheck.analyses.exams import EXAM_ENV
    from robocheck.analyses.rp.domain import exam_domain

    one_sided = _exercise1_pack(tmp_path / "b", "  q2: [-L2, L2]", "  q2: [0, L2]")
    assert equivalent(sp.Abs(q2 + d_c2), q2 + d_c2, exam_domain()).equivalent is False
    monkeypatch.setenv(EXAM_ENV, str(one_sided))
    assert equivalent(sp.Abs(q2 + d_c2), q2 + d_c2, exam_domain()).equivalent is not False


@pytest.mark.parametrize("old, new, fragment", [
    ("  m2: 1.0 ", "  m2: -1.0 ", "parameter m2 ("),
    ("  d_c2: L2/2 ", "  d_c2: L3/2 ", "parameters.d_c2: "),
    ("  d_c2: L2/2 ", "  d_c2: I1/2 ", "parameters.d_c2: uses I1, not a parameter declared above it"),
    ("  q2: [-L2, L2]", "  q2: [L2]", "domain.q2: must be [low, high]"),
    ("  I1: {log: [0.001, 1]}", "  I1: {log: [-1, 1]}", "domain.I1.log: a log range needs numbers"),
    ("  q1: [-pi, pi]", "  qq: [-pi, pi]", "domain.qq: 'qq' is not a symbol"),
])
def test_a_broken_exercise1_setting_is_one_line(tmp_path, old, new, fragment):
    pack = _exercise1_pack(tmp_path, old, new)
    line = one_line(invoke("run", "rp-model", "--exam", pack, "-p", "samples=20", "-f", "json",
                           "-o", tmp_path / "out", "-q"))
    assert "exercise1.yaml:" in line and fragment in line, line
    assert not (tmp_path / "out").exists()


def _pack_with_episodes(tmp_path, episode_text):
    """A pack whose suite is a folder of its own, of one episode."""
    pack = _pack(tmp_path, method_edits=[("  episodes: episodes\n", "  episodes: mine\n")])
    (pack / "mine").mkdir()
    (pack / "mine" / "lean-on-forearm.yaml").write_text(episode_text)
    return pack


LEAN = """name: lean-on-forearm
description: 4 N on the forearm, below r_mild
duration: 1.2
expected_states: [A]
contacts:
  - {site: forearm, profile: ramp, force: [0.0, 0.0, -4.0], start: 0.3, rise: 0.1, hold: 0.3, fall: 0.1}
"""


def test_a_pack_with_its_own_episodes_runs_them_and_copies_them(tmp_path):
    import json

    pack = _pack_with_episodes(tmp_path, LEAN)
    checked = invoke("exam", "check", pack)
    assert checked.exit_code == 0 and ", 1 episodes," in checked.stdout, checked.output
    done = invoke("run", "collision-episodes", "--exam", pack, "-p", "studies=0", "-f", "json",
                  "-o", tmp_path / "out", "-q")
    doc = json.loads((tmp_path / "out" / "collision-episodes.json").read_text())
    assert [e["name"] for e in doc["data"]["episodes"]] == ["lean-on-forearm"], done.output
    assert done.exit_code == 0, done.output
    copied = invoke("examples", "--exam", pack, tmp_path / "ex")
    assert copied.exit_code == 0, copied.output
    assert sorted(p.name for p in (tmp_path / "ex" / "episodes").iterdir()) == ["lean-on-forearm.yaml"]
    # without --exam the built-in suite is the default again
    builtin = invoke("examples", tmp_path / "ex2")
    assert len(list((tmp_path / "ex2" / "episodes").glob("*.yaml"))) > 1, builtin.output


def test_a_pack_episode_that_is_wrong_is_refused_at_check(tmp_path):
    pack = _pack_with_episodes(tmp_path, LEAN.replace("expected_states: [A]", "expected_states: [B]"))
    line = one_line(invoke("exam", "check", pack))
    assert "lean-on-forearm.yaml: expected_states[0]: episodes start in state A" in line


def test_a_pack_without_a_method_or_setting_is_one_line(tmp_path):
    pack = _pack(tmp_path, [("exercise1: exercise1.yaml\n", ""), ("method: method.yaml\n", "")])
    line = one_line(invoke("run", "collision-episodes", "--exam", pack, "-p", "studies=0",
                           "-o", tmp_path / "o"))
    assert "exam.yaml: method: the pack declares no method (method.yaml), which Exercise 2" in line
    line = one_line(invoke("run", "rp-model", "--exam", pack, "-o", tmp_path / "o"))
    assert "exam.yaml: exercise1: the pack declares no exercise1" in line
    assert not (tmp_path / "o").exists()


def test_the_pack_names_the_arm_of_its_episodes(tmp_path):
    import json

    pack = _pack(tmp_path, method_edits=[("  robot: lwr6r\n", "  robot: ur3\n")])
    episode = pack / "episodes" / "mild-forearm-contact.yaml"
    done = invoke("run", "collision-episodes", "--exam", pack, "-p", f"episodes={episode}",
                  "-p", "studies=0", "-f", "json", "-o", tmp_path / "out", "-q")
    assert done.exit_code == 0, done.output
    robot = json.loads((tmp_path / "out" / "collision-episodes.json").read_text())["data"]["robot"]
    assert robot["name"] == "ur3" and robot["profile"]["source"] == "examples/robots/ur3.profile.yaml"
    # --robot still overrides the pack's arm
    done = invoke("run", "collision-episodes", "--exam", pack, "--robot", "lwr6r", "-p",
                  f"episodes={episode}", "-p", "studies=0", "-f", "json", "-o", tmp_path / "o2", "-q")
    assert json.loads((tmp_path / "o2" / "collision-episodes.json").read_text())["data"]["robot"]["name"] == "lwr6r"
    bad = _pack(tmp_path / "b", method_edits=[("  robot: lwr6r\n", "  robot: ur99\n")])
    line = one_line(invoke("run", "collision-episodes", "--exam", bad, "-p", f"episodes={episode}",
                           "-p", "studies=0", "-o", tmp_path / "o3"))
    assert "ur99" in line and not (tmp_path / "o3").exists()


@pytest.mark.parametrize("name", ["rp-model", "h-extrema", "collision-episodes"])
def test_an_analysis_that_answers_none_of_the_pack_s_questions_is_one_line(tmp_path, name):
    # the 2R variant asks its questions of the planar 2R: the RP's analyses and Exercise 2's
    # have nothing to answer there, and say so instead of failing on the pack's parameters
    out = tmp_path / "out"
    line = one_line(invoke("run", name, "--exam", "robotics2-2017-09-21-2r", "-o", out, "-q"))
    assert f"{name} answers no question of the exam pack robotics2-2017-09-21-2r" in line
    assert "dynamic-model" in line and not out.exists()


def test_check_names_a_statement_no_study_decides(tmp_path):
    # a teacher's statement robocheck has no study for is said at check, and stays undecided
    dest = tmp_path / "pack"
    assert invoke("exam", "new", dest).exit_code == 0
    path = dest / "method.yaml"
    text = path.read_text()
    path.write_text(text + "  - id: eq14-new\n    source: \"eq. (14)\"\n    says: the arm never falls\n")
    checked = invoke("exam", "check", dest)
    assert checked.exit_code == 0, checked.output
    assert ("note: no study of robocheck decides statement eq14-new (eq. (14)): the reports "
            "show it undecided") in checked.stdout
    assert "note: no study" not in invoke("exam", "check", PACK).stdout
