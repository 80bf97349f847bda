"""The inputs and the jobs of a run: which episodes and variants are simulated, how.

A :class:`Job` is one simulation (an :class:`~analyses.arm6r.episodes.Episode`
plus the run's settings), picklable for a process pool; :func:`plan_jobs`
lists the suite's episodes first, then the extra runs the quantities and
claims need, each under a key (:class:`Plan`).

>>> episode_seed(2017, "free") == episode_seed(2017, "free") != episode_seed(2018, "free")
True
"""

from __future__ import annotations

import functools
import math
import zlib
from dataclasses import dataclass, field, replace

from robocheck.analyses.core.errors import InputError

#: the free-motion residual must stay below this fraction of r_low
FREE_MOTION_FRACTION = 0.01
#: the plant's one-period integration error (RK4, against twice the steps) tolerated [rad]
INTEGRATION_TOL = 1e-6
#: probe the integration error every n-th control period
PROBE_EVERY = 10
#: how long after B -> A the task error must have recovered [s]
RECOVERY_WINDOW = 0.5
#: the position error in B that still counts as keeping the position task [m]
POSITION_TOLERANCE_B = 0.02


@dataclass(frozen=True)
class Job:
    """One simulation: an episode and how to run it (see :func:`.worker.run_item`).

    ``robot`` and ``ee_frame`` name the arm (empty: the built-in one), ``locked`` the
    joints locked out of its URDF (``(name, value)`` pairs, :attr:`.robot.Robot.locked`:
    a worker loads the same reduced model); ``control_rate`` [Hz]; ``audit`` runs the audits and metrics, ``figure``
    also draws the episode's figure.
    """

    episode: object
    robot: str
    ee_frame: str
    control_rate: float
    substeps: int
    seed: int
    ideal_sensors: bool = False
    euler_shadow: bool = False
    probe_every: int = 0
    audit: bool = True
    figure: bool = False
    #: simulated time [s] (None: the episode's); singularity watch every n samples (0: off)
    duration: float | None = None
    watch_every: int = 10
    #: a controller variant (:func:`.coverage.make_controller`; empty: the episode's own)
    controller: tuple = ()
    #: the joints locked out of the URDF's model, ``(name, value)`` pairs (part of the arm)
    locked: tuple = ()

    def seconds(self) -> float:
        """How long this job's run simulates [s]: its ``duration``, else its episode's."""
        return self.episode.duration if self.duration is None else self.duration

    def samples(self) -> int:
        """The number of samples this job's run records."""
        from robocheck.analyses.arm6r.simulator import run_samples

        return run_samples(self.seconds(), self.control_rate)


def job_of(item) -> Job:
    """The :class:`Job` of a plan item: the item itself, or a study job's ``job``."""
    return item if isinstance(item, Job) else item.job


@dataclass(frozen=True)
class Plan:
    """The jobs in order, their progress labels, and where the extra runs are.

    ``jobs[:n_episodes]`` are the suite's episodes; ``extras`` maps a key
    (``order_dt``, ``order_2dt``, ``nofriction``) to its job's index.
    """

    jobs: tuple
    labels: tuple
    n_episodes: int
    extras: dict = field(default_factory=dict)
    b_episode: object = None
    c_episode: object = None
    #: the study jobs (:class:`.studies.StudyJob`), run after ``jobs``, and their base episodes
    studies: tuple = ()
    study_bases: dict = field(default_factory=dict)


def load_inputs(params):
    """``(robot, episodes)``: the arm and the validated episode files; ``InputError`` otherwise.

    The episodes are read for the robot's profile (:func:`robot_setup`): its home
    pose, amplitudes, friction, encoder resolution, threshold scale and sites.  The
    last inputs loaded are kept for the same files (by path, modification time, size
    and checksum), profile and exam pack: ``validate`` and ``run`` read them once.
    """
    from robocheck.analyses.arm6r.episodes import builtin_paths

    robot, profile = robot_setup(params)
    paths = list(params["episodes"]) or builtin_paths()
    if not paths:
        raise InputError("no episode files: the episode suite is empty")
    from robocheck.analyses.exams import exam

    # the exam pack's setting fills what an episode leaves out: a part of the key
    key = (str(exam().folder),) + tuple((str(p), _content_stamp(p)) for p in paths)
    hit = _LOADED.get(key)
    if hit is not None and hit[0] is robot and hit[1] is profile:
        return robot, list(hit[2])
    episodes = _load_episodes(paths, robot, profile)
    _LOADED.clear()
    if None not in (stamp for _, stamp in key[1:]):
        _LOADED[key] = (robot, profile, tuple(episodes))
    return robot, episodes


def _content_stamp(path):
    """``(mtime_ns, size, crc32)`` of a regular file of at most 1 MB (the episode files'
    limit), else None (not cached: a pipe or device is never read here)."""
    import os
    import stat

    try:
        st = os.stat(path)
        if not stat.S_ISREG(st.st_mode) or st.st_size > 1_000_000:
            return None
        with open(path, "rb") as f:
            return (st.st_mtime_ns, st.st_size, zlib.crc32(f.read()))
    except OSError:
        return None


#: the inputs :func:`load_inputs` read last: files (path, stamp) -> (robot, profile, episodes)
_LOADED: dict = {}


def _load_episodes(paths, robot, profile) -> list:
    from robocheck.analyses.arm6r.episodes import check_links, load_episode

    episodes, seen = [], {}
    for p in paths:
        ep = load_episode(p, profile)
        check_links(ep, robot)
        if ep.name in seen:
            raise InputError(f"{ep.source}: name: {ep.name!r} is also the name of "
                             f"{seen[ep.name]} (episode names must differ)")
        seen[ep.name] = ep.source
        check_desired_motion(ep, robot)
        episodes.append(ep)
    return episodes


def robot_setup(params):
    """``(robot, profile)`` of a run: the ``robot`` parameter (a URDF, a robot's name, or a
    profile file naming its URDF) and its profile (given, or derived); the ``ee_frame``
    parameter overrides the profile's frame when it was set (not left at its default), the
    ``lock_joints`` parameter (``NAME[=VALUE],...``) the profile's ``lock_joints`` when
    not empty."""
    sources = getattr(params, "sources", {}) or {}
    explicit = sources.get("ee_frame", "default") != "default"
    text = str(params["robot"] or pack_robot())
    given = str(params["robot_profile"] or "") if "robot_profile" in params else ""
    locks = str(params["lock_joints"] or "").strip() if "lock_joints" in params else ""
    return _robot_setup(text, str(params["ee_frame"]) if explicit else "",
                        _files_stamp(text) + _files_stamp(given), given, locks)


def _files_stamp(text: str) -> tuple:
    """(mtime, size) of the robot file and of a profile beside it: a file edited between
    two runs in one process is read again, not served from the cache."""
    from pathlib import Path

    out = []
    if text:
        p = Path(text)
        for f in (p, p.with_name(p.stem + ".profile.yaml")):
            try:
                st = f.stat()
                out.append((st.st_mtime_ns, st.st_size))
            except OSError:
                out.append(None)
    return tuple(out)


def robot_job_fields(params) -> dict:
    """``robot``, ``ee_frame`` and ``locked`` of a :class:`Job`: the URDF to load in a
    worker (empty: the built-in arm), the frame the profile resolved and the joints locked
    (with their values, so that a worker builds the same reduced model)."""
    robot, profile = robot_setup(params)
    if not (params["robot"] or pack_robot()) and profile.ee_frame == "tool0" and not robot.locked:
        return {"robot": "", "ee_frame": params["ee_frame"], "locked": ()}
    return {"robot": robot.urdf, "ee_frame": robot.ee_frame, "locked": tuple(robot.locked)}


def pack_robot() -> str:
    """The exam pack's arm for the episodes (``method.yaml``, ``setting.robot``); "" when it
    is the default robot (the built-in exam's), so a run's jobs and JSON name none."""
    from robocheck.analyses.arm6r.robot import DEFAULT_ROBOT
    from robocheck.analyses.exams.method import method

    robot = method().robot
    return "" if robot == DEFAULT_ROBOT else robot


@functools.lru_cache(maxsize=8)
def _robot_setup(robot_text: str, ee_frame: str, _stamp: tuple = (), profile_file: str = "",
                 lock_joints: str = ""):
    from robocheck.analyses.arm6r.profile import load_profile_for

    profile = load_profile_for(robot_text or None, profile_file=profile_file or None,
                               ee_frame=ee_frame or None, lock_joints=lock_joints or None)
    return profile.robot, profile


def check_desired_motion(ep, robot) -> None:
    """Refuse (``InputError``, one line) an episode whose start is within the margin of a
    kinematic singularity, or whose desired ZYX pitch comes within the margin of +-pi/2.

    The desired pitch is ``phi_d(t) = phi(q0) + a s(t)`` sampled at 1 ms; the
    Jacobian's smallest singular value is checked at ``initial.q`` (the desired
    joint path is not known before the run; the actual one is watched).
    """
    import numpy as np

    from robocheck.analyses.arm6r.audit import PITCH_MARGIN, SIGMA_MIN_MARGIN
    from robocheck.analyses.arm6r.control import Trajectory
    from robocheck.analyses.arm6r.task import smallest_singular_value, task_pose

    from robocheck.analyses.arm6r.profile import check_inside_limits

    data = robot.new_data()
    q0 = np.asarray(ep.initial_q, float)
    check_inside_limits(robot, q0, f"{ep.where}: initial.q")
    qtext = "[" + ", ".join(f"{x:.3g}" for x in q0) + "]"
    sigma = smallest_singular_value(robot, data, q0)
    if sigma <= SIGMA_MIN_MARGIN:
        raise InputError(f"{ep.where}: initial.q: {qtext} is within {SIGMA_MIN_MARGIN:g} of a "
                         f"kinematic singularity (smallest singular value of J {sigma:.3g})")
    tr = ep.trajectory
    traj = Trajectory(task_pose(robot, data, q0), np.asarray(tr.amplitude, float),
                      float(tr.frequency), tr.mode)
    t = np.arange(0.0, ep.duration + 5e-4, 1e-3)
    pitch = traj.sampled(t)[0][:, 4]
    near = np.nonzero(np.abs(pitch) >= np.pi / 2 - PITCH_MARGIN)[0]
    if near.size:
        k = int(near[0])
        raise InputError(f"{ep.where}: trajectory: the desired ZYX pitch reaches {pitch[k]:.3f} rad "
                         f"at t = {t[k]:.3f} s, within {PITCH_MARGIN:g} rad of the representation "
                         f"singularity +-pi/2 (from initial.q = {qtext})")


def episode_seed(seed: int, name: str) -> int:
    """The noise seed of one episode: the run's seed mixed with the name."""
    return (int(seed) * 1_000_003 + zlib.crc32(name.encode())) % 2**32


def free_motion_episode(first, profile=None):
    """Free motion from the first episode's start, exact encoders: the observer-order runs
    (the robot ``profile``'s amplitudes and friction; default the built-in arm's)."""
    from robocheck.analyses.arm6r.episodes import guarded_band, parse_episode

    th = first.thresholds
    ep = parse_episode({"name": "observer-order", "duration": 1.0, "expected_states": ["A"],
                        "thresholds": {"r_low": th.r_low, "r_mild": th.r_mild, "r_severe": th.r_severe},
                        "initial": {"q": list(first.initial_q)}}, "(built-in free motion)", profile)
    # the first episode's thresholds as they are (already scaled by the profile)
    return replace(ep, thresholds=th, sensors=replace(ep.sensors, encoder_resolution=0.0),
                   audit=replace(ep.audit, residual_tolerance=0.5 * guarded_band(th)))


def plan_jobs(params, episodes, *, quantities_only: bool = False) -> Plan:
    """The jobs of a run: every episode (audited, with its figure), then the extras.

    ``quantities_only`` plans what :func:`..reference` needs: the episodes
    unaudited and without figures, and the two observer-order runs.
    """
    base = {**robot_job_fields(params),
            "control_rate": float(params["control_rate"]), "substeps": int(params["substeps"])}
    full = not quantities_only
    jobs = [Job(ep, seed=episode_seed(params["seed"], ep.name), probe_every=PROBE_EVERY,
                audit=full, figure=full, **base) for ep in episodes]
    labels = [f"episode {ep.name}" for ep in episodes]
    extras: dict[str, int] = {}

    def extra(key, job, label=""):
        extras[key] = len(jobs)
        jobs.append(job)
        labels.append(label or f"{key.replace('_', ' ')} run")

    # observer exactness and order: free motion, exact model, ideal sensors, dt and 2 dt
    free = free_motion_episode(episodes[0], robot_setup(params)[1])
    for key, rate in (("order_dt", base["control_rate"]), ("order_2dt", base["control_rate"] / 2)):
        extra(key, Job(free, **dict(base, control_rate=rate), seed=0, ideal_sensors=True,
                       euler_shadow=True, audit=False))
    # the studies and variants take their base from the episodes with the exact model first:
    # they judge the method under the exam's premise (model (1) known); a mismatched
    # episode is a base only when no exact one fits
    ordered = sorted(episodes, key=lambda e: not exact_model(e))
    b_ep, c_ep = _b_episode(ordered), next((e for e in ordered if "C" in e.expected_states), None)
    studies, bases = (), {}
    if full:
        for key, ep, suffix, changes in _variants(b_ep, c_ep):
            variant = replace(ep, name=ep.name + suffix, **changes)
            extra(key, Job(variant, seed=episode_seed(params["seed"], ep.name), **base),
                  f"variant {variant.name}")
        from robocheck.analyses.collision_episodes.studies import plan_studies

        bases = study_bases(ordered, b_ep)

        def job_for(ep, seed, ideal, duration):
            return Job(ep, seed=seed, ideal_sensors=ideal, audit=False, duration=duration,
                       watch_every=0, **base)

        from robocheck.analyses.collision_episodes.coverage import coverage_bases, plan_coverage

        ret = bases["decay"][0]
        cover = coverage_bases(ordered, b_ep, ret)

        def cover_job(ep, seed, ideal, duration, controller):
            return Job(ep, seed=seed, ideal_sensors=ideal, audit=False, duration=duration,
                       watch_every=0, controller=tuple(controller), **base)

        if int(params["studies"]):
            studies = tuple(plan_studies(params, bases, job_for)) + tuple(
                plan_coverage(params, cover, cover_job))
        bases = {**bases, **cover}
    return Plan(tuple(jobs), tuple(labels), len(episodes), extras, b_ep, c_ep, studies, bases)


def study_bases(episodes, b_ep) -> dict:
    """``{study: (base episode or None, duration or None)}`` (see :mod:`.studies`).

    eq12: the B episode with the printed law; decay and recovery: the episode
    with the strongest contact that ends, expected to go B -> A; eq9: the
    first that starts in motion, 0.3 s; direct: the first expected to go
    A -> C, cut 0.1 s after its first contact starts.
    """
    def returns(e):
        seq = e.expected_states
        return e.contacts and any(seq[i] == "B" and seq[i + 1] == "A" for i in range(len(seq) - 1)) \
            and all(math.isfinite(c.t_end) for c in e.contacts)

    back = [e for e in episodes if returns(e)]
    ret = max(back, key=lambda e: (exact_model(e), max(math.hypot(*c.force) for c in e.contacts)),
              default=None)
    moving = next((e for e in episodes if e.trajectory.mode == "moving"), None)
    direct = next((e for e in episodes if tuple(e.expected_states[:2]) == ("A", "C") and e.contacts),
                  None)
    decay_end = None
    if ret is not None:
        K = min(ret.control.observer_gain)
        decay_end = min(ret.duration, max(c.t_end for c in ret.contacts) + 5.0 / K + 0.02)
    return {
        "eq12": (None if b_ep is None else replace(b_ep, control=replace(b_ep.control, law_b="printed")),
                 None),
        "decay": (ret, decay_end),
        "eq9": (moving, None if moving is None else min(moving.duration, 0.3)),
        "direct": (direct, None if direct is None else
                   min(direct.duration, min(c.start for c in direct.contacts) + 0.1)),
        "recovery": (ret, None),
    }


def exact_model(e) -> bool:
    """Whether an episode's controller and observer use the plant's own model."""
    return e.mismatch.mass_scale == 1 and e.mismatch.friction_scale == 1


def _b_episode(episodes):
    """The first episode visiting B but not C, else the first visiting B."""
    return next((e for e in episodes if "B" in e.expected_states and "C" not in e.expected_states),
                None) or next((e for e in episodes if "B" in e.expected_states), None)


def _variants(b_ep, c_ep):
    """``(key, episode, name suffix, changed sections)`` of the claims' re-runs."""
    from robocheck.analyses.arm6r.friction import Friction

    out = []
    # the B variants (printed law, no null damping) are runs of the eq12 study now
    if c_ep is not None:
        # eq. (13) without friction (and without the optional joint damping: nothing
        # dissipates), on the first episode ending in C
        out.append(("nofriction", c_ep, "-no-friction",
                    {"friction": Friction((0.0,) * 6, (0.0,) * 6, c_ep.friction.v_smooth),
                     "control": replace(c_ep.control, damping=0.0)}))
    return out


@dataclass(frozen=True)
class SharedRun:
    """One simulation read by several plan items (:class:`Job` s and study jobs).

    Items that simulate the same run -- the same episode, seed, sensing,
    controller, rate and sub-steps -- differ at most in how long they run and in
    what they record besides the samples (the integration probe, the singularity
    watch, the Euler shadow); a shorter run is the longer one's first samples
    (:func:`~analyses.arm6r.simulator.shorter_run`).  ``job`` is the run that
    serves them all: the longest, recording whatever any item asks; ``items``
    read it (:func:`.worker.run_batch`).  ``steps``: its plant steps, for ordering.
    """

    job: Job
    items: tuple
    index: tuple  # each item's position in the plan's list
    steps: int


def _run_key(job: Job) -> tuple:
    key = (job.episode, job.seed, job.ideal_sensors, job.control_rate, job.substeps,
           job.controller, job.robot, job.ee_frame, job.locked)
    try:
        hash(key)
    except TypeError:  # an episode with an unhashable part: a run of its own
        return ("unshared", id(job))
    return key


def share_runs(items) -> list[SharedRun]:
    """The plan's ``items`` (jobs and study jobs, in plan order) grouped by the run they
    simulate (:class:`SharedRun`), the longest runs first (so that a pool's last
    minutes are not one long run).

    An item shares a run unless it would change what is recorded for another: an
    integration probe needs the whole run (a probed item shorter than the longest,
    or probes of two periods, run on their own), as do watches of two periods.

    >>> from robocheck.analyses.arm6r.episodes import parse_episode
    >>> ep = parse_episode({"thresholds": {"r_low": 1, "r_mild": 2, "r_severe": 6},
    ...                     "expected_states": ["A"], "duration": 1.0}, "demo")
    >>> jobs = [Job(ep, "", "tool0", 1000.0, 1, seed=1, probe_every=10),
    ...         Job(ep, "", "tool0", 1000.0, 1, seed=1, duration=0.5, watch_every=0),
    ...         Job(ep, "", "tool0", 1000.0, 1, seed=2)]
    >>> [(s.index, s.job.probe_every, s.job.duration) for s in share_runs(jobs)]
    [((0, 1), 10, None), ((2,), 0, None)]
    """
    groups: dict = {}
    for i, item in enumerate(items):
        groups.setdefault(_run_key(job_of(item)), []).append(i)
    runs = []
    for idx in groups.values():
        jobs = [job_of(items[i]) for i in idx]
        n_max = max(j.samples() for j in jobs)
        probes = {j.probe_every for j in jobs if j.probe_every}
        watches = {j.watch_every for j in jobs if j.watch_every}
        shared, alone = [], []
        for i, j in zip(idx, jobs):
            own = ((j.probe_every and (j.samples() != n_max or len(probes) > 1))
                   or (j.watch_every and len(watches) > 1))
            (alone if own else shared).append(i)
        for part in [shared] + [[i] for i in alone]:
            if not part:
                continue
            pj = [job_of(items[i]) for i in part]
            longest = max(pj, key=Job.samples)
            # ``audit``: the run records what an audited item's audits read (the
            # null-space record); the audits and figures themselves are the items'
            run = replace(longest, audit=any(j.audit for j in pj), figure=False,
                          probe_every=max(j.probe_every for j in pj),
                          watch_every=max(j.watch_every for j in pj),
                          euler_shadow=any(j.euler_shadow for j in pj))
            runs.append(SharedRun(run, tuple(items[i] for i in part), tuple(part),
                                  run.samples() * run.substeps))
    runs.sort(key=lambda s: -s.steps)  # stable: equal lengths keep the plan's order
    return runs


#: the most runs one lockstep batch simulates (:func:`batch_runs`)
BATCH_SIZE = 32
#: a batched run's cost per plant step against the same run alone (N = 1), roughly
#: (``benchmarks/run.py "lockstep batch"``): only for ordering the work, longest first
BATCH_COST = 0.4


@dataclass(frozen=True)
class Batch:
    """Shared runs (:class:`SharedRun`) simulated together, in lockstep
    (:func:`~analyses.arm6r.simulator.simulate_batch`; one run: a batch of one), each
    giving the trace its own run gives to 1e-9.  ``cost``: the estimated work, for
    ordering."""

    runs: tuple
    cost: float

    @property
    def items(self) -> int:
        """How many plan items the batch serves (the progress it counts)."""
        return sum(len(r.items) for r in self.runs)


def batchable(job: Job) -> bool:
    """Whether a run records nothing the lockstep batch does not: no forward-Euler shadow
    (the audits' integration probe, singularity watch and null-space record are made
    from the batch's records, :func:`~analyses.arm6r.simulator.audited`)."""
    return not job.euler_shadow


def batch_runs(runs, size: int = BATCH_SIZE) -> list[Batch]:
    """:func:`share_runs`' runs in batches: the batchable runs of one arm (file, frame,
    locked joints), control rate and
    sub-steps in lockstep batches of at most ``size`` (split evenly, runs of similar
    length together: a batch lasts as long as its longest run), every other run alone;
    the costliest first.

    >>> from robocheck.analyses.arm6r.episodes import parse_episode
    >>> ep = parse_episode({"thresholds": {"r_low": 1, "r_mild": 2, "r_severe": 6},
    ...                     "expected_states": ["A"], "duration": 1.0}, "demo")
    >>> jobs = [Job(ep, "", "tool0", 1000.0, 1, seed=s, audit=False, watch_every=0,
    ...             duration=0.1 * (s + 1)) for s in range(5)] + [
    ...     Job(ep, "", "tool0", 1000.0, 1, seed=9, euler_shadow=True)]
    >>> [[r.job.seed for r in b.runs] for b in batch_runs(share_runs(jobs), size=3)]
    [[9], [4, 3], [2, 1, 0]]
    """
    groups: dict = {}
    out = []
    for run in runs:
        j = run.job
        if batchable(j):
            groups.setdefault((j.robot, j.ee_frame, j.locked, j.control_rate, j.substeps),
                              []).append(run)
        else:
            out.append(Batch((run,), float(run.steps)))
    for group in groups.values():
        group.sort(key=lambda r: -r.steps)  # stable
        parts = -(-len(group) // size)
        cut = [len(group) * p // parts for p in range(parts + 1)]
        for a, b in zip(cut, cut[1:]):
            chunk = tuple(group[a:b])
            steps = sum(r.steps for r in chunk)
            out.append(Batch(chunk, float(steps) if len(chunk) == 1 else BATCH_COST * steps))
    out.sort(key=lambda b: -b.cost)  # stable
    return out
