"""The ``robocheck`` command: thin commands that parse, look up, run, render.

Exit status: 0 every check holds; 1 a check failed (or, with
``--strict-claims``, a claim of the official solution does not hold);
2 bad usage or bad input, reported as one line on stderr.
"""

from __future__ import annotations

import gc
import os
import sys
from pathlib import Path

import click

from robocheck.analyses.core.errors import InputError, RobocheckError
from robocheck.analyses.exams import BUILTIN as BUILTIN_EXAM

from robocheck.cli.progress import Progress

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2
DEFAULT_FORMATS = "html,pdf,json"


class RobocheckGroup(click.Group):
    """A group whose errors are one line on stderr and exit status 2."""

    def main(self, args=None, prog_name=None, **extra):
        extra.pop("standalone_mode", None)
        _stop_on_sigterm()
        try:
            rv = super().main(args=args, prog_name=prog_name or "robocheck",
                              standalone_mode=False, **extra)
        except click.exceptions.Exit as exc:  # --help, --version
            sys.exit(exc.exit_code)
        except click.UsageError as exc:
            _fail(_usage_line(exc))
        except click.ClickException as exc:
            _fail(exc.format_message())
        except RobocheckError as exc:
            _fail(str(exc))
        except click.Abort:
            click.echo("\nrobocheck: aborted", err=True)
            sys.exit(130)
        except KeyboardInterrupt:
            click.echo("\nrobocheck: aborted", err=True)
            sys.exit(130)
        except Terminated:
            click.echo("robocheck: terminated", err=True)
            sys.exit(143)
        sys.exit(rv if isinstance(rv, int) else EXIT_OK)


class Terminated(BaseException):
    """SIGTERM, raised in the main process so that pools and files are cleaned up
    exactly as for Ctrl-C."""


def _raise_terminated(signum, frame):
    raise Terminated()


def _stop_on_sigterm() -> None:
    import signal

    try:
        signal.signal(signal.SIGTERM, _raise_terminated)
    except ValueError:  # not the main thread (an embedding caller): leave it alone
        pass


def _worker_init(quiet_numerics: bool = True) -> None:
    """Pool workers leave Ctrl-C and SIGTERM to the main process, which stops them,
    and keep NumPy's floating-point warnings to themselves as the main process does."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if quiet_numerics:
        _quiet_numerics()


def _quiet_numerics() -> None:
    """No RuntimeWarning (overflow, invalid value) on stderr: a non-finite number is
    the analyses' business -- a simulation that diverges is reported as diverged, a
    check whose numbers are not finite fails -- not a stray line for the user.
    ``--verbose`` shows them."""
    import warnings

    warnings.filterwarnings("ignore", category=RuntimeWarning)


def _usage_line(exc: click.UsageError) -> str:
    cmd = exc.ctx.command_path if exc.ctx is not None else "robocheck"
    return f"{exc.format_message()} (see '{cmd} --help')"


def _fail(message: str) -> None:
    message = " ".join(str(message).split())  # exactly one line
    click.echo(f"robocheck: error: {message}", err=True)
    sys.exit(EXIT_USAGE)


def _version() -> str:
    from robocheck.reports.base import tool_version

    return tool_version()


@click.group(cls=RobocheckGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(version=None, package_name="robocheck", prog_name="robocheck",
                      message="%(prog)s %(version)s")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
@click.option("-v", "--verbose", is_flag=True, help="Print every step and the paths written.")
@click.pass_context
def cli(ctx: click.Context, quiet: bool, verbose: bool) -> None:
    """Derive, verify, report and grade a robotics exam, read from its exam pack
    (the built-in pack by default: see robocheck answer-keys).

    \b
    Examples:
      robocheck list
      robocheck run rp-model --format html,pdf --out out/
      robocheck run h-extrema -p ratios=50,20,10,1,0.1,0.01 -p m2=1 -p L2=0.5
      robocheck report --out out/
    """
    if quiet and verbose:
        raise click.UsageError("--quiet and --verbose exclude each other")
    ctx.obj = {"quiet": quiet, "verbose": verbose}


@cli.command("list")
def list_cmd() -> int:
    """List every analysis with its parameters (name, default, unit, meaning), and the
    range of every number an episode file may give.

    \b
    Example:
      robocheck list
    """
    from robocheck.analyses.core import registry

    for name in registry.available():
        module = registry.load(name)
        click.echo(f"{name}: {module.SUMMARY}")
        rows = [(s.name, s.describe_default(), s.unit or "-", s.meaning, s.allowed)
                for s in module.PARAMS]
        widths = [max(len(r[i]) for r in rows + [("name", "default", "unit", "", "")])
                  for i in range(3)]
        for pname, default, unit, meaning, allowed in rows:
            click.echo(f"  {pname:<{widths[0]}}  {default:<{widths[1]}}  {unit:<{widths[2]}}  "
                       f"{meaning}" + (f" ({allowed})" if allowed else ""))
        click.echo("")
    from robocheck.analyses.arm6r.ranges import RANGES

    click.echo("episode files (collision-episodes -p episodes=FILE): the range of every number "
               "(each entry of a list)")
    width = max(map(len, RANGES))
    for key, rng in RANGES.items():
        click.echo(f"  {key:<{width}}  {rng.text()}")
    return EXIT_OK


def _set_verbosity(ctx: click.Context, param: click.Parameter, value: bool) -> bool:
    if value:
        ctx.ensure_object(dict)[param.name] = True
        if ctx.obj.get("quiet") and ctx.obj.get("verbose"):
            raise click.UsageError("--quiet and --verbose exclude each other")
    return value


def _verbosity(fn):
    """-q/-v accepted after the command name too (``robocheck run X -v``)."""
    fn = click.option("-q", "--quiet", is_flag=True, expose_value=False, callback=_set_verbosity,
                      help="Print nothing but errors.")(fn)
    return click.option("-v", "--verbose", is_flag=True, expose_value=False,
                        callback=_set_verbosity, help="Print every step and the paths written.")(fn)


def _use_exam(ctx: click.Context, param: click.Parameter, value: Path | None):
    """--exam DIR: the pack in use for this command (read and checked first), named to
    its worker processes by $ROBOCHECK_EXAM; the variable is put back when it ends."""
    if value is None:
        return None
    from robocheck.analyses.exams import load_exam, statement_forms, using

    pack = load_exam(value)
    statement_forms(pack)  # a statement that does not parse: one line now, not in a worker
    if ctx.info_name in ("grade", "answer-keys"):
        from robocheck.analyses.grading.keys import check_judged

        check_judged(pack)
    ctx.with_resource(using(pack.folder.resolve()))  # put back when the command ends
    return pack


_exam_option = click.option(
    "--exam", "exam_pack", type=click.Path(file_okay=False, path_type=Path), callback=_use_exam,
    is_eager=True,
    expose_value=False, help="The exam pack to use (a folder, see 'robocheck exam new', or a "
                             "built-in pack's id); default: the built-in one.")
_out_option = click.option(
    "-o", "--out", "out_dir", default="out", show_default=True,
    type=click.Path(file_okay=False, path_type=Path), help="Folder to write the reports into.")
_format_option = click.option(
    "-f", "--format", "formats", default=DEFAULT_FORMATS, show_default=True,
    help="Comma-separated formats: html, pdf, json, md.")
_strict_option = click.option(
    "--strict-claims", is_flag=True,
    help="Exit 1 also when a claim of the official solution does not hold, or a behaviour "
         "audit finds the method leaving its bounds on an episode (tracking, stopping, joint "
         "limits).")
_allow_long_option = click.option(
    "--allow-long", is_flag=True,
    help="Run even past the work limit of collision-episodes (estimated before any "
         "simulation); same as -p allow_long=true.")

_jobs_option = click.option(
    "-j", "--jobs", type=click.IntRange(min=1, max=256), default=None,
    help="Parallel worker processes: episodes, campaign chunks, submissions (default: all cores).")
_scheduler_option = click.option(
    "--scheduler", default=None, metavar="local:N|tcp://HOST:PORT",
    help="Where parallel work runs: local:N, a pool of N processes (as --jobs N), or "
         "tcp://HOST:PORT, a Dask distributed scheduler (pip install 'robocheck[dask]').")
_cache_option = click.option(
    "--cache", "cache_dir", type=click.Path(file_okay=False, path_type=Path), default=None,
    metavar="DIR", help="Keep finished campaign chunks in DIR and reuse them (threshold-roc).")
_resume_option = click.option(
    "--resume", is_flag=True,
    help="Resume an interrupted campaign from its cache (--cache, default OUT/.cache).")
_junit_option = click.option(
    "--junit", "junit_file", type=click.Path(dir_okay=False, path_type=Path), default=None,
    envvar="ROBOCHECK_JUNIT", show_envvar=True, metavar="FILE",
    help="Also write the checks and claims as JUnit XML to FILE (for a CI test tab).")
_appendix_option = click.option(
    "--appendix", is_flag=True,
    help="Also write ANALYSIS-evidence.pdf, the full evidence that the PDF report only "
         "summarises on one page: every check and claim with its evidence, the evidence's "
         "tables and figures, the other quantities and the parameters.")
_github_option = click.option(
    "--github/--no-github", "github", default=None,
    help="GitHub Actions: append a job summary to $GITHUB_STEP_SUMMARY and print "
         "::error/::warning annotations (default: on when GITHUB_ACTIONS=true).")


def _github_mode(flag) -> bool:
    return flag if flag is not None else os.environ.get("GITHUB_ACTIONS") == "true"


class _annotated_errors:
    """In GitHub mode, a bad-input error is also an ::error at the file and line it names."""

    def __init__(self, github: bool):
        self.github = github

    def __enter__(self):
        return self

    def __exit__(self, kind, exc, tb):
        if self.github and isinstance(exc, RobocheckError):
            from robocheck.reports.github import error_annotation

            click.echo(error_annotation(" ".join(str(exc).split())))
        return False


def _run_options(fn):
    """The options ``run`` and ``report`` share, in the order --help lists them."""
    for option in reversed((_out_option, _format_option, _appendix_option, _strict_option,
                            _jobs_option, _scheduler_option, _cache_option, _resume_option,
                            _allow_long_option, _junit_option, _github_option)):
        fn = option(fn)
    return fn


@cli.command("run")
@click.argument("name")
@_exam_option
@_verbosity
@click.option("-p", "--param", "assignments", multiple=True, metavar="KEY=VALUE",
              help="Set a parameter; overrides the config file. Repeatable.")
@click.option("-c", "--config", "config_file", type=click.Path(dir_okay=False, path_type=Path),
              help="YAML file of parameter values; overrides the defaults.")
@click.option("--robot", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="URDF of another 6-DOF arm (collision-episodes); same as -p robot=FILE.")
@click.option("--ee-frame", default=None, metavar="NAME",
              help="End-effector frame of --robot; same as -p ee_frame=NAME.")
@click.option("--robot-profile", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Robot profile YAML; overrides the one next to the URDF "
                   "(same as -p robot_profile=FILE).")
@click.option("--lock-joints", default=None, metavar="NAME[=VALUE],...",
              help="Lock these joints of --robot (a gripper's) at VALUE [rad or m; default 0, or "
                   "the middle of the range]; same as -p lock_joints=...")
@_run_options
@click.pass_context
def run_cmd(ctx, name, assignments, config_file, out_dir, formats, strict_claims, jobs,
            robot, ee_frame, robot_profile, lock_joints, junit_file, github, scheduler, cache_dir,
            resume, allow_long, appendix) -> int:
    """Run one analysis NAME and write its report.

    Parameters come from the defaults, then --config, then -p (each overriding
    the one before); see 'robocheck list' for the names. Numbers may be
    written as arithmetic of numbers and pi, e.g. -p alpha=pi/6.

    \b
    Examples:
      robocheck run rp-model
      robocheck run rp-model -p alpha=pi/4 --format json --out results/
      robocheck run h-extrema -p ratios=0.01:100:50:log
      robocheck run collision-episodes --robot arm.urdf --ee-frame tool0 --jobs 2
      robocheck run collision-episodes --robot ur5 --robot-profile my_ur5.profile.yaml
      robocheck run collision-episodes --robot z1.urdf --ee-frame link06 --lock-joints jointGripper
      robocheck run rp-model --junit out/junit.xml --github
      robocheck run threshold-roc -p size=20 --resume --scheduler local:2
    """
    with _annotated_errors(_github_mode(github)):
        ctx.obj["work"] = _work_options(jobs, scheduler, cache_dir, resume, out_dir)
        return _run_one(ctx, name, assignments, config_file, out_dir, (formats, appendix),
                        strict_claims, jobs,
                        (robot, ee_frame, robot_profile, allow_long or None, lock_joints),
                        _CiOutputs(junit_file, _github_mode(github)))


_ROBOT_FLAGS = (("--robot", "robot"), ("--ee-frame", "ee_frame"), ("--robot-profile", "robot_profile"),
                ("--allow-long", "allow_long"), ("--lock-joints", "lock_joints"))


def _robot_options(module, values, options: dict) -> dict:
    """Put the robot flags (``values``: --robot, --ee-frame, --robot-profile,
    --allow-long and --lock-joints) into ``options``; a flag given to an analysis without
    a robot is a usage error."""
    for (flag, key), value in zip(_ROBOT_FLAGS, values):
        if value is not None:
            if key not in {s.name for s in module.PARAMS}:
                raise click.UsageError(f"{flag} applies to analyses with a robot, "
                                       f"not {module.NAME}")
            options[key] = str(value)
    return options


def _formats(formats: str, appendix: bool) -> list[str]:
    """The formats of ``--format``, and the evidence PDF when ``--appendix`` asks for it."""
    from robocheck.reports.base import parse_formats

    return parse_formats(formats) + (["evidence"] if appendix else [])


def _run_one(ctx, name, assignments, config_file, out_dir, formats, strict_claims, jobs,
             robot_values, ci) -> int:
    from robocheck.analyses.core import registry
    from robocheck.analyses.core.params import load_config, parse_assignments

    _answers_the_pack(name)
    module = registry.load(name)
    fmts = _formats(*formats)
    config, where = load_config(config_file) if config_file else ({}, {})
    options = _robot_options(module, robot_values, parse_assignments(assignments))
    params = registry.resolve_params(module, config, options, where)
    return _run_and_write(ctx, [(module, params)], fmts, out_dir, strict_claims, jobs, index=False,
                          ci=ci)


def _answers_the_pack(name: str) -> None:
    """Refuse, in one line, an analysis of the built-in exam's questions that answers none
    of the pack in use's (rp-model of a pack whose Exercise 1 is another robot)."""
    from robocheck.analyses.core.errors import InputError
    from robocheck.analyses.exams import exam, reported

    if reported([name]):
        return
    pack = exam()
    others = sorted({a for q in pack.questions for a in q.answered_by})
    raise InputError(f"{name} answers no question of the exam pack {pack.id}"
                     + (f" (its questions are answered by {', '.join(others)})" if others else ""))


@cli.command("report")
@_exam_option
@_verbosity
@_run_options
@click.option("--robot", default=None, metavar="NAME|FILE",
              help="Render the collision-episodes suite for this robot (a built-in name, a URDF "
                   "or a profile naming its URDF); the other analyses are unaffected.")
@click.option("--ee-frame", default=None, metavar="NAME", help="End-effector frame of --robot.")
@click.option("--robot-profile", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Robot profile YAML for collision-episodes; overrides the one next to the URDF.")
@click.option("--lock-joints", default=None, metavar="NAME[=VALUE],...",
              help="Lock these joints of --robot (a gripper's) at VALUE [rad or m].")
@click.pass_context
def report_cmd(ctx, out_dir, formats, strict_claims, jobs, junit_file, github,
               robot, ee_frame, robot_profile, lock_joints, scheduler, cache_dir, resume,
               allow_long, appendix) -> int:
    """Run every analysis with its defaults and write all reports and an index.

    This is what 'make report' calls. out/index.html links every file.

    \b
    Example:
      robocheck report --out out/ --format html,pdf,json
      robocheck report --robot ur5 --format html
      ROBOCHECK_JUNIT=out/junit.xml make report
    """
    from robocheck.analyses.core import registry
    from robocheck.analyses.exams import reported

    with _annotated_errors(_github_mode(github)):
        ctx.obj["work"] = _work_options(jobs, scheduler, cache_dir, resume, out_dir)
        fmts = _formats(formats, appendix)
        robot_values = (robot, ee_frame, robot_profile, allow_long or None, lock_joints)
        work, options = [], []
        for m in (registry.load(n) for n in reported(registry.available())):
            # the URDF arms' flags (an analysis with an end-effector frame): dynamic-model's
            # robot is a DH description, not --robot's URDF
            options.append(_robot_options(m, robot_values, {})
                           if "ee_frame" in {s.name for s in m.PARAMS} else {})
            work.append((m, registry.resolve_params(m, options=options[-1])))
        return _run_and_write(ctx, work, fmts, out_dir, strict_claims, jobs, index=True,
                              ci=_CiOutputs(junit_file, _github_mode(github)), options=options)


@cli.command("examples")
@click.argument("dest", type=click.Path(path_type=Path))
@_exam_option
@_verbosity
@click.pass_context
def examples_cmd(ctx, dest) -> int:
    """Copy the built-in episodes, robot and example submissions into DEST, to start from.

    DEST must be new or an empty folder; nothing is overwritten. The copies
    are plain files: edit an episode, then run it with
    'robocheck run collision-episodes -p episodes=DEST/episodes/NAME.yaml'.

    \b
    Example:
      robocheck examples my-episodes/
    """
    from robocheck.analyses.core.data import copy_examples

    return _said_written(ctx, lambda n: f"copied {n} files into {dest}", copy_examples(dest))


def _said_written(ctx, summary, written: list[Path]) -> int:
    """Echo ``summary(number of files)`` unless quiet, and each file if verbose."""
    if not ctx.obj["quiet"]:
        click.echo(summary(len(written)))
        if ctx.obj["verbose"]:
            for p in written:
                click.echo(f"  wrote {p}")
    return EXIT_OK


@cli.group("exam")
def exam_group() -> None:
    """Exam packs: every fact of an exam as files (questions, answer keys, rubric, Exercise
    1's parameters and domain, Exercise 2's method, thresholds and gains).

    \b
    Examples:
      robocheck exam new my-exam/
      robocheck exam check my-exam/
    """


@exam_group.command("new")
@click.argument("dest", type=click.Path(path_type=Path))
@click.option("--from", "source", default=BUILTIN_EXAM, show_default=True,
              help="The built-in exam pack to copy.")
@_verbosity
@click.pass_context
def exam_new_cmd(ctx, dest, source) -> int:
    """Copy a built-in exam pack into DEST (new or empty), to edit.

    The copy holds exam.yaml (the questions quoted from the exam, the answer
    keys each asks for), exam.txt (the exam's text) and rubric.yaml (the
    points and partial credit). Check an edited pack with 'robocheck exam
    check DEST'.

    \b
    Example:
      robocheck exam new my-exam/ && robocheck exam check my-exam/
    """
    from robocheck.analyses.exams import copy_pack

    return _said_written(ctx, lambda n: f"copied exam pack {source} ({n} files) into {dest}",
                         copy_pack(source, dest))


@exam_group.command("check")
@click.argument("folder", type=click.Path(file_okay=False, path_type=Path))
@_verbosity
@click.pass_context
def exam_check_cmd(ctx, folder) -> int:
    """Read and check the exam pack in FOLDER: exam.yaml, the rubric, exercise1.yaml, method.yaml.

    A problem is one line naming the file, the key and the line (exit 2);
    a sound pack prints what it holds, and names any declared law or residual
    the simulator's kernels do not implement (their episodes then check false).

    \b
    Example:
      robocheck exam check my-exam/
    """
    from robocheck.analyses.exams import load_exam, statement_forms
    from robocheck.analyses.grading.rubric import load_rubric

    pack = load_exam(folder)
    statement_forms(pack)
    rubric = load_rubric(pack.rubric) if pack.rubric is not None else None
    suite = _check_pack_episodes(pack)
    if not ctx.obj["quiet"]:
        points = f", {rubric.max_score:g} points" if rubric else ", no rubric"
        m = pack.method
        method = (f", a method of {len(m.laws)} laws, {len(m.transitions)} rules and "
                  f"{len(m.statements)} statements"
                  if m is not None else "") + (f", {suite} episodes" if suite else "")
        click.echo(f"{pack.id}: {pack.title}: {len(pack.exercises)} exercises, "
                   f"{len(pack.questions)} questions, {len(pack.keys)} answer keys, "
                   f"{len(pack.statements)} printed formulas{method}{points}")
        for line in _kernel_notes(pack) + _unstudied_notes(pack):
            click.echo(line)
    return EXIT_OK


def _unstudied_notes(pack) -> list[str]:
    """A note per statement of ``pack``'s method that no study of robocheck's decides."""
    if pack.method is None:
        return []
    from robocheck.analyses.collision_episodes.claims import unstudied

    return [f"note: no study of robocheck decides statement {cid} ({pack.method.said(cid)[0]}): "
            "the reports show it undecided" for cid in unstudied(pack.method)]


def _check_pack_episodes(pack) -> int:
    """Read every episode of the pack's own suite with the pack's setting (InputError at
    the first bad one); the number read (0: the pack uses the built-in suite)."""
    if pack.method is None or pack.method.episodes is None:
        return 0
    from robocheck.analyses.arm6r.episodes import load_episode
    from robocheck.analyses.exams import using

    paths = sorted(pack.method.episodes.glob("*.yaml"))
    with using(pack.folder):
        for p in paths:
            load_episode(p)
    return len(paths)


def _kernel_notes(pack) -> list[str]:
    """A note per declared law or residual of ``pack`` the simulator's kernels differ from."""
    if pack.method is None:
        return []
    from robocheck.analyses.arm6r.declared import TOLERANCE, kernel_deviations
    from robocheck.analyses.exams import using

    with using(pack.folder):
        rows = kernel_deviations(0, 1)
    off = sorted({r["declared"] for r in rows if not r["deviation"] < TOLERANCE})
    return [f"note: the simulator's kernels do not implement {src} as this pack declares it: "
            "collision-episodes' check kernels-follow-the-method will fail" for src in off]


@cli.command("grade")
@click.argument("paths", nargs=-1, required=True, type=click.Path(path_type=Path))
@_exam_option
@_verbosity
@click.option("--rubric", "rubric_file", type=click.Path(dir_okay=False, path_type=Path),
              help="YAML rubric (points per question, partial-credit rules); default: the built-in one.")
@click.option("-o", "--out", "out_dir", default="out/grades", show_default=True,
              type=click.Path(file_okay=False, path_type=Path), help="Folder to write the grades into.")
@click.option("-f", "--format", "formats", default="csv,json,html", show_default=True,
              help="Comma-separated: csv, json, html, pdf, gradescope.")
@_jobs_option
@_scheduler_option
@click.option("--min-score", type=click.FloatRange(min=0), default=None, metavar="X",
              help="Exit 1 when a submission scores below X points.")
@click.option("--timeout", type=click.FloatRange(min=0.5, max=600), default=None, metavar="S",
              help="Hard time limit per judged answer, seconds (default 10).")
@click.pass_context
def grade_cmd(ctx, paths, rubric_file, out_dir, formats, jobs, scheduler, min_score, timeout) -> int:
    """Grade exam submissions (YAML files, or folders of them) against the reference results.

    Every answer is read by a safe parser (never evaluated), judged in a worker
    process under a hard time limit, and scored by the rubric. A file that cannot
    be read is listed as unreadable with the reason; the others are graded and
    every output is written. Every answer that could not be read or judged is
    on the teacher's review list in every format; a folder entry that is not a
    file (a FIFO, a link to a device) is skipped, listed, never read. Exit 0
    when every file was graded (and scored at least --min-score), 1 otherwise,
    2 for bad usage.

    \b
    Examples:
      robocheck grade submissions/ --out grades/
      robocheck grade a.yaml b.yaml --format csv,gradescope --min-score 10
      robocheck grade submissions/ --format pdf     # a feedback PDF per student
      robocheck grade submissions/ --scheduler tcp://10.0.0.5:8786   # on a Dask cluster
      robocheck answer-keys > key.yaml
    """
    from robocheck.analyses.core.registry import RunContext
    from robocheck.analyses.grading.grade import DEFAULT_TIMEOUT, find_submissions, grade_batch
    from robocheck.analyses.grading.rubric import default_rubric, load_rubric
    from robocheck.reports.grades import parse_grade_formats, render_grade_files
    from robocheck.reports.writer import check_writable, write_files

    import re

    quiet, verbose = ctx.obj["quiet"], ctx.obj["verbose"]
    fmts = parse_grade_formats(formats)
    spec = _work_options(jobs, scheduler, None, False, out_dir)["scheduler"]
    rubric = load_rubric(rubric_file) if rubric_file else default_rubric()
    files, skipped = find_submissions(paths)  # a missing path is bad usage: before any work
    if not files:
        raise click.UsageError(f"no .yaml submission files in {', '.join(map(str, paths))}"
                               + (f" ({len(skipped)} skipped: not files)" if skipped else ""))
    for item in skipped if not quiet else ():  # never read (a FIFO would block): listed
        click.echo(f"robocheck: warning: skipped {item['file']}: {item['reason']}", err=True)
    check_writable(out_dir)
    progress = Progress(enabled=not quiet, verbose=verbose)
    progress.start(f"grading {len(files)} submission{'' if len(files) == 1 else 's'}")
    pool = _executor(jobs, scheduler=spec)
    with pool as executor:
        batch = grade_batch(files, rubric, RunContext(executor=executor, progress=progress.update,
                                                      workers=pool.workers),
                            timeout=timeout or DEFAULT_TIMEOUT, skipped=skipped)
    progress.done("grading", "done")
    doc = batch.as_json()
    review = doc["summary"]["review"]
    # the teacher's log: what failed inside the tool, with the detail no student page shows
    for item in review if not quiet else ():
        if item.get("detail"):
            detail = re.sub(r"[\x00-\x1f\x7f-\x9f]", "?", item["detail"])[:300]
            click.echo(f"robocheck: warning: {item['file']}: {item['key']}: judging failed "
                       f"({detail}); listed for review", err=True)
    if "pdf" in fmts:
        progress.start("typesetting")
    rendered = render_grade_files(doc, fmts, batch.parsed(), threads=jobs or os.cpu_count() or 1,
                                  progress=progress.update)
    if "pdf" in fmts:
        progress.done("typesetting", "done")
    written = write_files(out_dir, rendered)
    low = [s for s in batch.graded if min_score is not None and s.score < min_score]
    unreadable = [s for s in batch.submissions if s.status != "graded"]
    if not quiet:
        s = doc["summary"]
        click.echo(f"graded {s['graded']} of {s['submissions']} submissions (mean {s['mean_score']:g} "
                   f"of {s['max_score']:g})" + (f"; {len(unreadable)} unreadable" if unreadable else "")
                   + (f"; {len(skipped)} skipped (not files)" if skipped else "")
                   + (f"; {len(low)} below {min_score:g}" if low else "")
                   + (f"; {len(review)} answer{'' if len(review) == 1 else 's'} to review"
                      if review else ""))
        for p in (written if verbose else [p for p in written if p.parent == Path(out_dir)]):
            click.echo(f"  wrote {p}")
    return EXIT_FAILED if unreadable or skipped or low else EXIT_OK


@cli.command("answer-keys")
@_exam_option
@_verbosity
def answer_keys_cmd() -> int:
    """Print the reference answers as a submission file (YAML) that scores full marks.

    \b
    Example:
      robocheck answer-keys > key.yaml && robocheck grade key.yaml
    """
    from robocheck.analyses.grading.grade import answer_keys_yaml

    click.echo(answer_keys_yaml(), nl=False)
    return EXIT_OK


class _CiOutputs:
    """The CI side outputs of a run: a JUnit file, GitHub annotations and job summary."""

    def __init__(self, junit: Path | None, github: bool):
        self.junit, self.github = junit, github

    def check(self) -> None:
        """Refuse, before any work, a JUnit path that could not be written."""
        from robocheck.reports.writer import check_writable

        if self.junit is None:
            return
        if self.junit.is_dir():
            raise InputError(f"--junit {self.junit}: is a folder")
        try:
            check_writable(self.junit.parent)
        except InputError as exc:
            raise InputError(f"--junit {self.junit}: cannot be written "
                             f"({str(exc).split(': ', 1)[-1]})") from None

    def write(self, results, written: list[Path], strict_claims: bool) -> list[Path]:
        """Write the JUnit file, print the annotations, append the job summary."""
        from robocheck.reports.writer import write_files

        if self.junit is not None:
            from robocheck.reports.junit import junit_document

            written = written + write_files(self.junit.parent,
                                            {self.junit.name: junit_document(results, strict_claims)})
        if self.github:
            from robocheck.reports.github import annotations, job_summary

            for line in annotations(results, strict_claims):
                click.echo(line)
            _append_summary(job_summary(results, written, strict_claims))
        return written


def _append_summary(text: str) -> None:
    from robocheck.reports.github import append_summary

    try:
        append_summary(text)
    except OSError as exc:  # the reports are written: say so, but do not fail the run for it
        click.echo(f"robocheck: warning: cannot append the job summary to $GITHUB_STEP_SUMMARY "
                   f"({exc.strerror or exc.__class__.__name__})", err=True)


@cli.command("diff")
@click.argument("old", type=click.Path(path_type=Path))
@click.argument("new", type=click.Path(path_type=Path))
@_verbosity
@click.option("-f", "--format", "fmt", type=click.Choice(["md", "json"]), default="md",
              show_default=True, help="Markdown for people, JSON for machines.")
@click.option("--rtol", type=click.FloatRange(min=0, max=1), default=1e-6, show_default=True,
              help="Relative tolerance for numbers (quantities, episode metrics, parameters).")
@click.option("--atol", type=click.FloatRange(min=0), default=1e-12, show_default=True,
              help="Absolute tolerance for numbers.")
@_github_option
@click.pass_context
def diff_cmd(ctx, old, new, fmt, rtol, atol, github) -> int:
    """Show what changed from the results OLD to NEW; exit 1 on a regression.

    OLD and NEW are result JSON files or output folders (NAME.json or
    NAME/NAME.json inside).  A regression: a check that now fails, a claim
    whose verdict changed, a quantity that is a different expression (compared
    symbolically, not as text), or a check, claim, quantity or analysis that
    disappeared.  Numbers that moved beyond --rtol/--atol and changed episode
    states are listed but are no regression.

    \b
    Examples:
      robocheck diff baseline/ out/
      robocheck diff old/rp-model.json out/rp-model.json --format json
    """
    from robocheck.reports.diff import diff_results, load_results, render_json, render_markdown

    github = _github_mode(github)
    with _annotated_errors(github):
        changes = diff_results(load_results(old), load_results(new), rtol=rtol, atol=atol)
    render = render_json if fmt == "json" else render_markdown
    if not ctx.obj["quiet"]:
        click.echo(render(changes, str(old), str(new), rtol), nl=False)
    if github:
        from robocheck.reports.github import workflow_command

        for c in (c for c in changes if c.regression):
            click.echo(workflow_command("error", f"{c.kind} {c.key}: {c.old} -> {c.new} ({c.note})",
                                        title=f"robocheck diff: {c.analysis} regression"))
        _append_summary(render_markdown(changes, str(old), str(new), rtol))
    return EXIT_FAILED if any(c.regression for c in changes) else EXIT_OK


@cli.command("robot-profile")
@click.argument("robot")
@click.option("--ee-frame", default=None, metavar="NAME",
              help="End-effector frame (default: the robot's, tool0 for a URDF file).")
@click.option("--lock-joints", default=None, metavar="NAME[=VALUE],...",
              help="Lock these joints (a gripper's) at VALUE [rad or m; default 0, or the middle "
                   "of the range]; default: the gripper's joints of an arm of 6 joints plus a "
                   "gripper, proposed.")
@_verbosity
def robot_profile_cmd(robot, ee_frame, lock_joints) -> int:
    """Print the profile derived from ROBOT's URDF as YAML, to start a profile from.

    ROBOT is a URDF file or a built-in name (lwr6r, ur3, ur5, ur10, jaco). Every
    key is derived, even where a profile exists: home pose (largest smallest
    singular value of J inside the limits), trajectory amplitudes, friction,
    threshold scale (noise floor and a reference contact) and contact sites.
    An arm of 6 joints plus a gripper's gets lock_joints: its gripper's joints,
    proposed (a comment says so). Save it as NAME.profile.yaml next to
    NAME.urdf, edit, and run with --robot (or --robot-profile FILE).

    \b
    Example:
      robocheck robot-profile ur5 > ur5.profile.yaml
      robocheck robot-profile z1.urdf --ee-frame link06 > z1.profile.yaml
    """
    from robocheck.analyses.arm6r.profile import derived_profile

    click.echo(derived_profile(robot, ee_frame, lock_joints or None).as_yaml(), nl=False)
    return EXIT_OK


def _run_and_write(ctx, work, formats, out_dir, strict_claims, jobs, index,
                   ci: _CiOutputs | None = None, options=None) -> int:
    """Run ``work`` (``(module, params)`` items), render and write every file; the exit
    status.  ``options[i]``, if given, are the options ``work[i]``'s parameters were
    resolved from (over the defaults, no config file).

    With a local process pool and more than one analysis, the report is one pool:
    an analysis that does not spread its own work over the executor (see
    :func:`~analyses.core.registry.fans_out`) and whose parameters can be resolved
    again from ``options`` runs whole in a worker and renders its files there
    (:func:`_analysis_task`): the first of them as soon as the first one that fans out
    starts planning here, the others queued behind its jobs (``RunContext.queued``);
    its claims and files are made here while the workers run the others.  Before the
    pool forks its workers, what they all need is imported here once
    (:func:`_preload`).  The files are the same bytes as one after another.
    """
    from robocheck.analyses.core.registry import RunContext, fans_out
    from robocheck.reports.writer import check_writable, render_result_files

    quiet, verbose = ctx.obj["quiet"], ctx.obj["verbose"]
    ci = ci or _CiOutputs(None, False)
    check_writable(out_dir)
    ci.check()
    if not verbose:
        _quiet_numerics()
    progress = Progress(enabled=not quiet, verbose=verbose)
    work = [(m, p, None if options is None else options[i]) for i, (m, p) in enumerate(work)]
    results, rendered = [None] * len(work), [None] * len(work)
    opts = ctx.obj.get("work") or {}
    pool = _executor(jobs, quiet_numerics=not verbose, scheduler=opts.get("scheduler"))
    preloaded = pool.forks and (len(work) > 1 or fans_out(work[0][0]))  # workers will be forked
    if preloaded:
        _preload(formats)
    try:
        with pool as executor:
            workers = _WholeAnalyses(work, formats, executor, pool.local, progress)
            for i, (module, params, _) in enumerate(work):
                if workers.takes(i):
                    continue
                progress.start(module.NAME)
                workers.start_one()  # a worker busy while this one plans its jobs
                run_ctx = RunContext(executor=executor, progress=progress.update,
                                     workers=pool.workers, cache_dir=opts.get("cache_dir"),
                                     queued=workers.queue)
                results[i] = module.run(params, run_ctx)
                workers.queue()  # if it queued nothing: now
                progress.done(module.NAME, results[i].status)
                progress.start(f"rendering {module.NAME}: " + ",".join(formats))
                rendered[i] = render_result_files(results[i], formats)
                progress.done(f"rendering {module.NAME}", "rendered")
            workers.collect(results, rendered, verbose)
    finally:
        if preloaded:  # the frozen objects are this process's to collect again (an embedder's)
            gc.unfreeze()
    return _write_and_summarise(results, rendered, formats, out_dir, index, ci, strict_claims,
                                progress, quiet, verbose)


class _WholeAnalyses:
    """The analyses of a report that run whole in a worker of the pool: those that do
    not fan out and can be resolved again from their options, with a local pool and
    more than one analysis; the first of them at once (:meth:`start_one`), the others
    queued (:meth:`queue`) behind the first runs that fan out, or all at once if none
    does.  The first :meth:`queue` also warms the renderers up here (the wait for the
    pool starts then)."""

    def __init__(self, work, formats, executor, local: bool, progress):
        from robocheck.analyses.core.registry import fans_out

        self.work, self.formats, self.executor, self.progress = work, formats, executor, progress
        self.futures, self.pending = {}, []
        if local and executor is not None and len(work) > 1:
            self.pending = [i for i, (m, _, options) in enumerate(work)
                            if options is not None and not fans_out(m)]
        self.cold = executor is not None
        if not any(fans_out(m) for m, _, _ in work):
            self.queue()

    def takes(self, i: int) -> bool:
        return i in self.futures or i in self.pending

    def start_one(self) -> None:
        """Queue the first whole analysis now, before the analysis that fans out has
        queued its jobs: it plans them (reads its inputs, sizes its runs) in this process
        for a while, and meanwhile a worker has this to do; the rest wait for
        :meth:`queue`, so that they and the rendering here end the report together."""
        if self.pending and not self.futures:
            self._submit(self.pending.pop(0))

    def queue(self) -> None:
        from robocheck.reports.writer import warm_up

        while self.pending:
            self._submit(self.pending.pop(0))
        if self.cold:  # waiting for the pool from here on: load the renderers meanwhile
            self.cold = False
            warm_up(self.formats)

    def _submit(self, i: int) -> None:
        name = self.work[i][0].NAME
        self.progress.update(f"{name} queued for a worker")
        self.futures[i] = self.executor.submit(_analysis_task, name, self.work[i][2], self.formats)

    def collect(self, results, rendered, verbose: bool) -> None:
        """Each whole analysis's result and files (its PDFs compiled here) into place, in
        the order they finish (a PDF is compiled while the other workers still run)."""
        from concurrent.futures import as_completed

        from robocheck.reports.writer import finish_files

        index = {future: i for i, future in self.futures.items()}
        for future in as_completed(index):
            i = index[future]
            results[i], (files, links), seconds = future.result()
            rendered[i] = (finish_files(files), links)
            if verbose:  # as Progress.done says it, with the time the worker took
                click.echo(f"{results[i].analysis}: {results[i].status} in {seconds:.1f} s "
                           "(in a worker)", err=True)


def _write_and_summarise(results, rendered, formats, out_dir, index, ci, strict_claims,
                         progress, quiet: bool, verbose: bool) -> int:
    """Write every file and the CI outputs, print the summary lines; the exit status."""
    from robocheck.reports.writer import assemble_files, write_files

    progress.start("writing " + ",".join(formats))
    files = assemble_files(results, rendered, index=index)
    written = ci.write(results, write_files(out_dir, files), strict_claims)
    progress.done("writing", "written")
    code = EXIT_OK
    for r in results:
        if r.failed_checks or (strict_claims and (r.failed_claims or r.behaviour_findings)):
            code = EXIT_FAILED
        if not quiet:
            click.echo(_summary_line(r), err=False)
    if not quiet:
        main_files = [p for p in written if p.parent == Path(out_dir) or p == ci.junit]
        shown = written if verbose else main_files
        for p in shown:
            click.echo(f"  wrote {p}")
    return code


def _preload(formats) -> None:
    """Import, before a local pool forks its workers, what every worker and this
    process would each import for themselves: matplotlib (every analysis draws
    figures) and the renderers of ``formats``, warmed up short of compiling a PDF
    (Typst must not have run in the process a worker is forked from).  A worker is
    forked with them, so they are loaded once instead of three times on two cores
    (about 0.5 s each time).  What only one worker needs (one analysis's own
    modules) is left to that worker: importing it here would only make the pool
    start later.

    What is loaded by then is frozen out of the cyclic garbage collector
    (:func:`gc.freeze`): the modules' objects live as long as the process, and
    each full collection in a worker would otherwise walk all of them (and write
    to their inherited pages) -- about 0.4 s of CPU per worker in a report."""
    from robocheck.analyses.core.result import pyplot
    from robocheck.reports.writer import warm_up

    pyplot()
    warm_up(formats, finish=False)
    gc.freeze()


def _analysis_task(name: str, options: dict, formats):
    """One whole analysis in a worker of the pool: ``(result, (files, links), seconds)``.

    Its parameters are resolved again from ``options`` (parameters are not picklable;
    the caller resolved the same ones, so bad input was refused before any work), it
    runs on one core (no executor) and its files are rendered here, in the worker:
    a result's sympy objects need not survive pickling for the reports to be right
    (the result itself only feeds the index, the summary and the CI outputs).  A PDF
    is prepared here (its Typst source) and compiled by the caller
    (:meth:`~reports.base.Exporter.prepare`)."""
    from robocheck.analyses.core import registry
    from robocheck.analyses.core.registry import RunContext
    from robocheck.reports.writer import render_result_files

    import time

    start = time.monotonic()
    module = registry.load(name)
    result = module.run(registry.resolve_params(module, options=options), RunContext())
    files = render_result_files(result, formats, prepare_only=True)
    return result, files, time.monotonic() - start


def _summary_line(result) -> str:
    """``rp-model: 9 of 9 checks pass; claims: 12 hold, 1 undecided`` (nothing counted twice)."""
    from robocheck.reports.present import check_counts, verdict_counts

    c = check_counts(result.checks)
    checks = f"{c['pass']} of {len(result.checks)} checks pass"
    if c["undecided"]:
        checks += f", {c['undecided']} not exercised or undecided"
    if c["finding"]:
        checks += (f", {c['finding']} behaviour finding{'s' if c['finding'] > 1 else ''} "
                   "(the method on an episode, not the tool)")
    claims = ""
    if result.claims:
        claims = "; claims: " + ", ".join(f"{n} {v}" for v, n in verdict_counts(result.claims).items() if n)
    return f"{result.analysis}: {checks}{claims}" + (f" -- {c['FAIL']} CHECKS FAILED" if c["FAIL"] else "")


def _work_options(jobs, scheduler, cache_dir, resume, out_dir) -> dict:
    """--scheduler and --cache/--resume, checked: ``{scheduler, cache_dir}``."""
    if scheduler is not None and jobs is not None:
        raise click.UsageError("--jobs and --scheduler exclude each other (local:N is --jobs N)")
    spec = None if scheduler is None else _parse_scheduler(scheduler)
    if resume and cache_dir is None:
        cache_dir = Path(out_dir) / ".cache"
    return {"scheduler": spec, "cache_dir": None if cache_dir is None else str(cache_dir)}


def _parse_scheduler(text: str):
    """``("local", N)`` or ``("tcp", "tcp://HOST:PORT")``; anything else is bad usage."""
    import re

    m = re.fullmatch(r"local:(\d{1,3})", text)
    if m and 1 <= int(m.group(1)) <= 256:
        return ("local", int(m.group(1)))
    if re.fullmatch(r"tcp://[A-Za-z0-9_.\-]+:\d{1,5}|tcp://\[[0-9A-Fa-f:]+\]:\d{1,5}", text) \
            and 1 <= int(text.rpartition(":")[2]) <= 65535:
        from robocheck.analyses.exams import EXAM_ENV

        if os.environ.get(EXAM_ENV):  # a cluster's workers would read the built-in pack
            raise click.UsageError("--exam with --scheduler tcp://: a Dask cluster's workers do "
                                   "not see the pack; use --scheduler local:N")
        return ("tcp", text)
    from robocheck.analyses.core.params import shown

    raise click.UsageError(f"--scheduler {shown(text)}: expected local:N (1-256) or tcp://HOST:PORT")


class _executor:
    """Where parallel work runs: a local process pool (None when one job suffices) or,
    for ``--scheduler tcp://``, a Dask cluster behind a concurrent.futures executor."""

    def __init__(self, jobs, quiet_numerics: bool = True, scheduler=None):
        if scheduler is not None and scheduler[0] == "local":
            jobs = scheduler[1]
        self.jobs = jobs if jobs is not None else (os.cpu_count() or 1)
        self.address = scheduler[1] if scheduler is not None and scheduler[0] == "tcp" else None
        self.quiet_numerics = quiet_numerics
        self.workers = 1 if self.address else self.jobs
        self.local = self.address is None  # a process pool on this machine (or none)
        #: a local process pool: its workers are forked from this process
        self.forks = self.local and self.jobs > 1
        self.pool = None
        self.client = None

    def __enter__(self):
        if self.address:
            self.client, self.pool, self.workers = _dask_executor(self.address)
        elif self.jobs > 1:
            from concurrent.futures import ProcessPoolExecutor

            self.pool = ProcessPoolExecutor(max_workers=self.jobs, initializer=_worker_init,
                                            initargs=(self.quiet_numerics,))
        return self.pool

    def __exit__(self, exc_type, exc, tb):
        if self.client is not None:
            self.client.close()
            return False
        if self.pool is None:
            return False
        if exc_type is not None and not issubclass(exc_type, Exception):
            # interrupted (Ctrl-C, SIGTERM): stop the workers now, do not wait for them
            processes = list((getattr(self.pool, "_processes", None) or {}).values())
            manager = getattr(self.pool, "_executor_manager_thread", None)
            self.pool.shutdown(wait=False, cancel_futures=True)
            for p in processes:
                p.terminate()
            for p in processes:
                p.join(timeout=5)
            # Wait for the pool's manager thread to see its workers gone and close its wakeup
            # pipe: otherwise Python's exit hook for process pools writes to that pipe while
            # the thread closes it (unlocked in CPython 3.11, gh-125451), and the user sees
            # "OSError: [Errno 9] Bad file descriptor" after "robocheck: aborted"
            if manager is not None:
                manager.join(timeout=5)
        else:
            self.pool.shutdown(wait=True, cancel_futures=True)
        return False


def _dask_executor(address: str):
    """``(client, executor, workers)`` of the Dask scheduler at ``address``; Dask is
    imported only here.  Missing Dask or no scheduler there: one line, exit 2."""
    try:
        from distributed import Client
    except ImportError:
        raise InputError(f"--scheduler {address}: needs Dask distributed "
                         "(pip install 'robocheck[dask]')") from None
    import socket

    host, _, port = address[len("tcp://"):].rpartition(":")
    try:  # a refused connection fails at once here; Dask itself would retry until its timeout
        socket.create_connection((host.strip("[]"), int(port)), timeout=5).close()
        client = Client(address, timeout="10s", set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise InputError(f"--scheduler {address}: no Dask scheduler answers there "
                         f"({type(exc).__name__})") from None
    try:
        client.wait_for_workers(1, timeout=30)
    except TimeoutError:
        client.close()
        raise InputError(f"--scheduler {address}: the scheduler has no workers (waited 30 s)") from None
    workers = max(1, sum(client.nthreads().values()))
    return client, client.get_executor(pure=False), workers


def main() -> None:
    """Console-script entry point."""
    cli.main()
