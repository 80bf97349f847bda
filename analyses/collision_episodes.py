"""``collision-episodes``: the 6R arm of Exercise 2 simulated through contact.

Exercise 2 is a design question; this analysis builds the design and runs
it: a lightweight 6R arm with a spherical wrist (a URDF loaded with
Pinocchio), the official solution's control laws (11), (12), (13), its
momentum residual (9) computed from encoder signals only, and its state
machine A/B/C, driven through scripted contact episodes (YAML files).
Every switch is audited: the transition rules are replayed over the recorded
``||r||``, the residual is compared with the first-order response (10) of
the true collision torque, the control laws' defining properties are
checked at every step, and the official solution's statements get a verdict.

Importing this module is cheap: NumPy, Pinocchio and matplotlib load inside
:func:`run` (through :mod:`analyses.arm6r`).

Examples
--------
>>> from robocheck.analyses.core.params import resolve
>>> p = resolve(PARAMS, options={"control_rate": "500"})
>>> p["control_rate"], p["seed"], p["episodes"]
(500.0, 2017, ())
"""

from __future__ import annotations

import copy
import math
import zlib

from robocheck.analyses.core.errors import InputError
from robocheck.analyses.core.params import integer, path_list, real, text
from robocheck.analyses.core.result import Verdict

NAME = "collision-episodes"
SUMMARY = ("6R arm of Ex. 2 through contact: laws (11)-(13), residual (9), states A/B/C; "
           "every switch audited")

PARAMS = (
    path_list("episodes", (), "episode YAML files (default: the built-in suite in examples/episodes/)"),
    text("robot", "", "URDF of a 6-DOF serial arm (default: the built-in examples/robots/lwr6r.urdf)"),
    text("ee_frame", "tool0", "end-effector frame of the robot"),
    real("control_rate", 1000.0, "Hz", "control and residual rate (zero-order hold)", ge=100, le=20000),
    integer("substeps", 1, "", "RK4 steps of the plant per control period", ge=1, le=32),
    integer("seed", 2017, "", "seed of the sensor noise (each episode: seed and its name)", ge=0,
            le=2**32 - 1),
    integer("csv_stride", 10, "", "CSV traces keep every n-th sample (plus every transition)",
            ge=1, le=1000),
)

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


def validate(params) -> None:
    """Load the robot and the episode files, so bad input fails before any run."""
    _load_inputs(params)


def _load_inputs(params):
    from robocheck.analyses.arm6r.episodes import builtin_paths, check_links, load_episode
    from robocheck.analyses.arm6r.robot import load_robot

    robot = load_robot(params["robot"] or None, params["ee_frame"] or None)
    paths = list(params["episodes"]) or builtin_paths()
    if not paths:
        raise InputError("no episode files: the built-in suite examples/episodes/ is empty")
    specs, seen = [], {}
    for p in paths:
        spec = load_episode(p)
        check_links(spec, robot)
        if spec["name"] in seen:
            raise InputError(f"{spec['source']}: name: {spec['name']!r} is also the name of "
                             f"{seen[spec['name']]} (episode names must differ)")
        seen[spec["name"]] = spec["source"]
        specs.append(spec)
    return robot, specs


def episode_seed(seed: int, name: str) -> int:
    """The noise seed of one episode: the run's seed mixed with the name.

    >>> episode_seed(2017, "free") == episode_seed(2017, "free") != episode_seed(2018, "free")
    True
    """
    return (int(seed) * 1_000_003 + zlib.crc32(name.encode())) % 2**32


def run(params, ctx=None):
    from robocheck.analyses.core.registry import RunContext

    ctx = ctx or RunContext()
    return _Run(params, ctx).result()


# ---------------------------------------------------------------------------


class _Run:
    def __init__(self, params, ctx):
        self.p = params
        self.ctx = ctx

    # -- orchestration ---------------------------------------------------
    def result(self):
        import numpy as np

        from robocheck.analyses.arm6r.robot import wrist_centre_distance
        from robocheck.analyses.arm6r.simulator import run_job
        from robocheck.analyses.core.result import Result

        self.np = np
        self.robot, self.specs = _load_inputs(self.p)
        self.spherical_distance = wrist_centre_distance(self.robot, self.specs[0]["initial"]["q"])
        base = {"robot": self.p["robot"], "ee_frame": self.p["ee_frame"],
                "control_rate": float(self.p["control_rate"]), "substeps": int(self.p["substeps"])}
        jobs, labels = [], []
        for spec in self.specs:
            jobs.append(dict(base, spec=spec, seed=episode_seed(self.p["seed"], spec["name"]),
                             probe_every=PROBE_EVERY, figure=True))
            labels.append(f"episode {spec['name']}")
        self.extra = {}
        # observer exactness and order: free motion, exact model, ideal sensors, dt and 2 dt
        free = self._free_spec()
        for key, rate in (("order_dt", base["control_rate"]), ("order_2dt", base["control_rate"] / 2)):
            self._extra(jobs, labels, key, dict(base, spec=free, control_rate=rate, seed=0,
                        ideal_sensors=True, euler_shadow=True, audit=False))
        # eq. (12) as printed (no null-space compensation), on the first episode visiting B
        b_spec = next((s for s in self.specs if "B" in s["expected_states"]
                       and "C" not in s["expected_states"]), None) or next(
            (s for s in self.specs if "B" in s["expected_states"]), None)
        if b_spec is not None:
            # the printed law: tau_0 = K_r r exactly, no null-space compensation or damping
            self._variant(jobs, labels, base, "literal12", b_spec, "-literal-eq12",
                          control={"null_gravity_compensation": 0.0, "null_damping": 0.0})
            # our law without its self-motion damping: what the damping is there for
            self._variant(jobs, labels, base, "undamped12", b_spec, "-no-null-damping",
                          control={"null_damping": 0.0})
        # eq. (13) without friction, on the first episode ending in C
        c_spec = next((s for s in self.specs if "C" in s["expected_states"]), None)
        if c_spec is not None:
            self._variant(jobs, labels, base, "nofriction", c_spec, "-no-friction",
                          friction={"viscous": [0.0] * 6, "coulomb": [0.0] * 6})
        self.b_spec, self.c_spec = b_spec, c_spec
        outs = self.ctx.map(run_job, jobs, labels)
        self.outs = outs[: len(self.specs)]
        for key, idx in self.extra.items():
            self.extra[key] = outs[idx]

        self.records = [self._record(spec, out) for spec, out in zip(self.specs, self.outs)]
        # derived once, before the parts of the Result that report them
        self.order = self._observer_order()
        self.integration_error, self.integration_episode, _ = self._integration_error()
        res = Result(analysis=NAME, title="Collision-aware control of a 6R arm: episodes",
                     summary=self._summary_line())
        res.params = self.p.records()
        res.data["episodes"] = self.records
        res.data["robot"] = {"file": self.robot.path, "ee_frame": self.robot.ee_frame,
                             "spherical_wrist": bool(self.spherical_distance < 1e-9),
                             "wrist_axes_distance_m": self.spherical_distance}
        res.quantities = self._quantities()
        res.checks = self._checks()
        res.claims = self._claims()
        res.tables = [self._suite_table()]
        res.figures = self._figures()
        res.attachments = self._attachments()
        res.sections = self._sections()
        return res

    def _variant(self, jobs, labels, base, key, spec, suffix, **sections):
        """Queue a copy of episode ``spec`` with some fields of its sections changed,
        under the same seed, as the extra job ``key``."""
        variant = copy.deepcopy(spec)
        variant["name"] = spec["name"] + suffix
        for section, changes in sections.items():
            variant[section].update(changes)
        self._extra(jobs, labels, key, dict(base, spec=variant,
                                            seed=episode_seed(self.p["seed"], spec["name"])),
                    label=f"variant {variant['name']}")

    def _extra(self, jobs, labels, key, job, label=""):
        self.extra[key] = len(jobs)
        jobs.append(job)
        labels.append(label or f"{key.replace('_', ' ')} run")

    def _free_spec(self):
        from robocheck.analyses.arm6r.episodes import parse_episode

        th = self.specs[0]["thresholds"]
        spec = parse_episode({"name": "observer-order", "duration": 1.0,
                              "expected_states": ["A"], "thresholds": dict(th),
                              "initial": {"q": list(self.specs[0]["initial"]["q"])}},
                             "(built-in free motion)")
        spec["sensors"]["encoder_resolution"] = 0.0
        return spec

    # -- per-episode record ------------------------------------------------
    def _record(self, spec, out):
        from robocheck.analyses.arm6r.audit import states_of
        from robocheck.analyses.arm6r.statemachine import visited

        name = spec["name"]
        rec = {"name": name, "source": spec.get("source", ""), "description": spec["description"],
               "expected_states": spec["expected_states"],
               "r_low": spec["thresholds"]["r_low"], "r_mild": spec["thresholds"]["r_mild"],
               "r_severe": spec["thresholds"]["r_severe"], "b_to_a": spec["b_to_a"],
               "duration": spec["duration"],
               "trace": f"{NAME}/{name}.csv", "trace_stride": int(self.p["csv_stride"])}
        if "error" in out:
            rec.update({"states": [], "transitions": [], "audit": {"passed": False, "error": out["error"]},
                        "metrics": {}})
            return rec
        tr = out["trace"]
        rec["states"] = visited(states_of(tr))
        rec["transitions"] = [{"t": x["t"], "from": x["from"], "to": x["to"], "norm_r": x["norm_r"],
                               "condition": x["condition"]} for x in tr["transitions"]]
        rec["audit"] = out["audit"]
        rec["metrics"] = out["metrics"]
        return rec

    # -- quantities ------------------------------------------------------
    def _observer_order(self):
        np = self.np
        if "error" in self.extra["order_dt"] or "error" in self.extra["order_2dt"]:
            nan = float("nan")
            return {"trapezoidal": (nan, nan), "euler": (nan, nan), "order_trapezoidal": nan,
                    "order_euler": nan, "max_joint_speed": nan,
                    "dt": 1.0 / float(self.p["control_rate"])}
        e1 = self.extra["order_dt"]["trace"]
        e2 = self.extra["order_2dt"]["trace"]
        trap = (float(e1["norm_r"].max()), float(e2["norm_r"].max()))
        eul = (float(e1["norm_r_euler"].max()), float(e2["norm_r_euler"].max()))
        order_t = math.log2(trap[1] / trap[0]) if trap[0] > 0 else float("nan")
        order_e = math.log2(eul[1] / eul[0]) if eul[0] > 0 else float("nan")
        speed = float(np.max(np.linalg.norm(e1["qdot"], axis=1)))
        return {"trapezoidal": trap, "euler": eul, "order_trapezoidal": order_t,
                "order_euler": order_e, "max_joint_speed": speed, "dt": e1["dt"]}

    def _integration_error(self):
        errs = [(o["trace"]["integration_error"], o["name"], o["trace"]["integration_probes"])
                for o in self.outs if "error" not in o]
        return max(errs) if errs else (float("nan"), "", 0)

    def _quantities(self):
        from robocheck.analyses.core.result import Quantity

        o = self.order
        return [
            Quantity("wrist_axes_distance", self.spherical_distance,
                     "largest distance of the best common point from the axes of joints 4, 5, 6 "
                     "(0: spherical wrist)", "m"),
            Quantity("free_motion_residual", o["trapezoidal"][0],
                     f"max ||r|| in free motion, exact model and signals, trapezoidal eq. (9) at "
                     f"{1 / o['dt']:g} Hz (discretisation error only)", "N m"),
            Quantity("free_motion_residual_euler", o["euler"][0],
                     "the same with a forward-Euler sum", "N m"),
            Quantity("observer_order", o["order_trapezoidal"],
                     "log2 of the error ratio between periods 2 dt and dt (trapezoidal)"),
            Quantity("observer_order_euler", o["order_euler"],
                     "log2 of the error ratio between periods 2 dt and dt (forward Euler)"),
            Quantity("integration_error", self.integration_error,
                     "largest one-period |q| difference between the plant's RK4 and RK4 with twice "
                     f"the steps, from the same state (every {PROBE_EVERY}th period and every period "
                     f"of a fast contact, all episodes; largest in {self.integration_episode})", "rad"),
        ]

    # -- checks ----------------------------------------------------------
    def _checks(self):
        from robocheck.analyses.arm6r.audit import NULL_SPACE_TOL
        from robocheck.analyses.core.result import Check

        checks = []
        for rec, out in zip(self.records, self.outs):
            n = rec["name"]
            if "error" in out:
                checks.append(Check(f"{n}:simulation", f"episode {n} simulates to its end", False,
                                    "simulation", {"error": out["error"]}))
                continue
            au = rec["audit"]
            checks.append(Check(
                f"{n}:expected-states",
                f"episode {n} visits {' -> '.join(rec['expected_states'])}",
                au["expected_states_matched"], "simulation, sequence of visited states",
                {"expected": rec["expected_states"], "visited": _trunc(rec["states"]),
                 "switches": rec["metrics"]["switches"]}))
            rp = au["replay"]
            checks.append(Check(
                f"{n}:replay",
                f"replaying the transition rules over the recorded ||r|| of {n} gives the recorded "
                f"state at all {rp['samples']} samples, and each of the {rp['transitions_checked']} "
                "recorded transitions' conditions holds at its sample",
                rp["passed"], "replay audit (statemachine.replay against the simulator's states)", rp))
            rs = au["residual"]
            checks.append(Check(
                f"{n}:residual",
                f"in {n}, r follows the first-order response of eq. (10) to the true tau_c within "
                f"{rs['tolerance']:.3g} N m",
                rs["passed"], "residual audit: r against the trapezoidal solution of "
                "rdot = K (tau_c - r) driven by tau_c = J_c^T F from the simulation", rs))
            ca = au["control"]
            checks.append(Check(
                f"{n}:control",
                f"in {n}: task tracking in A, bounded position error in B, stop in C",
                ca["passed"], "control audit", {k: v for k, v in ca.items()}))
            if ca["null_space_samples"]:
                checks.append(Check(
                    f"{n}:null-space",
                    f"in {n}, the null-space torque of law (12) gives no end-effector position "
                    f"acceleration, |J_p M^-1 N^T tau_0| <= {NULL_SPACE_TOL:g}, at each of the "
                    f"{ca['null_space_samples']} samples in B",
                    ca["passed_null_space"],
                    "at every control step in B: J_p times the difference of two forward "
                    "dynamics (Pinocchio's ABA) with and without N^T tau_0, independent of the "
                    "law's own M^-1",
                    {"max": ca["null_space_max"], "tolerance": NULL_SPACE_TOL,
                     "samples": ca["null_space_samples"]}))
        checks += self._model_checks()
        o = self.order
        r_low_min = min(s["thresholds"]["r_low"] for s in self.specs)
        bound = FREE_MOTION_FRACTION * r_low_min
        checks.append(Check(
            "free-motion-residual",
            f"in free motion with the exact model and exact signals, max ||r|| "
            f"({o['trapezoidal'][0]:.3g} N m) is below {FREE_MOTION_FRACTION:g} r_low "
            f"({bound:.3g} N m) and second order in dt",
            bool(o["trapezoidal"][0] <= bound and 1.6 <= o["order_trapezoidal"] <= 2.4),
            "free-motion run at dt and 2 dt, ideal sensors",
            {"max_norm_r": o["trapezoidal"], "order": o["order_trapezoidal"],
             "euler_max_norm_r": o["euler"], "euler_order": o["order_euler"],
             "max_joint_speed": o["max_joint_speed"], "bound": bound}))
        probes = {o["name"]: [o["trace"]["integration_error"], o["trace"]["integration_probes"]]
                  for o in self.outs if "error" not in o}
        checks.append(Check(
            "integration-error",
            f"the plant's one-period RK4 integration error, against twice the steps from the same "
            f"state, stays below {INTEGRATION_TOL:g} rad at every probed period",
            bool(self.integration_error <= INTEGRATION_TOL), "step doubling, one period at a time",
            {"max_abs_dq": self.integration_error, "episode": self.integration_episode,
             "tolerance": INTEGRATION_TOL, "per_episode_max_and_probes": probes}))
        return checks

    def _model_checks(self):
        from robocheck.analyses.arm6r.audit import model_crosscheck
        from robocheck.analyses.core.result import Check

        out = next((o for o in self.outs if "error" not in o), None)
        if out is None:
            return []
        tr = out["trace"]
        idx = self.np.linspace(0, len(tr["t"]) - 1, 5).astype(int)
        x = model_crosscheck(self.robot, tr["q"][idx], tr["qdot"][idx])
        ev = dict(x, episode=out["name"], times=[float(tr["t"][k]) for k in idx])
        return [
            Check("kinematics-fd",
                  "the analytic Jacobian J = (J_p; J_phi) of eq. (2) and Jdot qdot match central "
                  "differences of f = (f_p, f_phi) and of J at 5 states of an episode",
                  bool(x["jacobian_fd"] < 1e-6 and x["jdot_qdot_fd"] < 1e-5),
                  "finite differences (h = 1e-6), relative error", ev),
            Check("dynamics-rnea",
                  "M(q) qdd + C(q, qdot) qdot + g(q) from crba, computeCoriolisMatrix and "
                  "computeGeneralizedGravity equals Pinocchio's RNEA at the same states",
                  bool(x["dynamics_rnea"] < 1e-9), "cross-check of Pinocchio algorithms", ev),
            Check("coriolis-skew",
                  "Mdot = C + C^T at 5 states of an episode (the property the residual (9) "
                  "uses through C^T qdot), Mdot from central differences of crba along qdot",
                  bool(x["mdot_c_ct_fd"] < 1e-6), "finite differences (h = 1e-6) of M(q)", ev),
        ]

    # -- claims ----------------------------------------------------------
    def _claims(self):
        claims = [self._claim_projector(), *(self._claim_null_gravity() or []),
                  self._claim_initial_momentum(), self._claim_first_order(),
                  self._claim_decay(), self._claim_recovery(), self._claim_detect_before_switch(),
                  self._claim_direct_severe(), self._claim_hysteresis(), self._claim_stop()]
        return [c for c in claims if c is not None]

    # -- statements of the text around eqs. (10), (11) and the switching rules -------
    def _returns_to_a(self):
        """Indices of the episodes with a contact that go B -> A."""
        return [i for i, rec in enumerate(self.records)
                if "error" not in self.outs[i] and self.specs[i]["contacts"]
                and any(tr["from"] == "B" and tr["to"] == "A" for tr in rec["transitions"])]

    def _claim_decay(self):
        """Text after eq. (10): once tau_c is zero, r decays as e^(-K t)."""
        from robocheck.analyses.core.result import Claim

        statement = ("if at some time t the collision torque tau_c returns to zero, each "
                     "component of r decays exponentially to zero (rate K, eq. (10))")
        import numpy as np

        def end_of_contact(i):
            tc = np.linalg.norm(self.outs[i]["trace"]["tau_c"], axis=1)
            return int(np.nonzero(tc > 1e-9)[0][-1]) + 1  # first sample with tau_c = 0

        def signal_to_floor(i):
            r0 = float(self.outs[i]["trace"]["norm_r"][min(end_of_contact(i),
                                                           len(self.outs[i]["trace"]["t"]) - 1)])
            return r0 / max(self.records[i]["metrics"].get("noise_floor") or 1e-12, 1e-12)

        # the decay is seen best where r is far above its noise floor when the contact ends
        candidates = self._returns_to_a()
        i = max(candidates, key=signal_to_floor) if candidates else None
        if i is None:
            return Claim("eq10-decay", "text after eq. (10)", statement, Verdict.UNDECIDED,
                         "needs an episode whose contact ends", {}, "No such episode in this run.")
        tr, spec = self.outs[i]["trace"], self.specs[i]
        K = float(np.min(spec["control"]["observer_gain"]))
        k_end = end_of_contact(i)
        lag = int(round(1.0 / (K * tr["dt"])))  # one time constant
        if k_end + 3 * lag >= len(tr["t"]):
            return Claim("eq10-decay", "text after eq. (10)", statement, Verdict.UNDECIDED,
                         "the episode ends too soon after the contact", {"episode": spec["name"]},
                         "Too few samples after the contact to see the decay.")
        r0 = float(tr["norm_r"][k_end])
        ratios = [float(tr["norm_r"][k_end + m * lag]) / r0 for m in (1, 2, 3)]
        rates = [-math.log(x) / (m / K) for m, x in zip((1, 2, 3), ratios)]
        err = max(abs(rate - K) / K for rate in rates)
        verdict = (Verdict.HOLDS if err <= 0.01 else
                   Verdict.HOLDS_APPROXIMATELY if err <= 0.3 else Verdict.DOES_NOT_HOLD)
        return Claim(
            "eq10-decay", "text after eq. (10)", statement, verdict,
            "||r|| one, two and three time constants 1/K after the contact ends, against "
            "e^(-K t); r from encoder signals only",
            {"episode": spec["name"], "K": K, "t_contact_end": float(tr["t"][k_end]),
             "norm_r_at_end": r0, "ratios": ratios, "expected": [math.exp(-m) for m in (1, 2, 3)],
             "decay_rates": rates, "max_relative_rate_error": err},
            f"In {spec['name']} the contact ends at t = {tr['t'][k_end]:.3f} s with ||r|| = "
            f"{r0:.2f} N m; after 1, 2, 3 time constants (1/K = {1000 / K:.0f} ms) ||r|| has "
            f"fallen to {ratios[0]:.3f}, {ratios[1]:.3f}, {ratios[2]:.3f} of that, against "
            f"e^-1, e^-2, e^-3 = 0.368, 0.135, 0.050: decay rates within {100 * err:.0f} % of K. "
            "The departure comes from the velocity differentiated from encoder positions.")

    def _claim_recovery(self):
        """Text after eq. (11): the PD action recovers the orientation after B -> A."""
        import numpy as np

        from robocheck.analyses.core.result import Claim

        statement = ("the PD action of law (11) recovers exponentially the task error left "
                     "when the task is resumed (coming back to A from B)")
        candidates = self._returns_to_a()
        i = candidates[0] if candidates else None
        if i is None:
            return Claim("eq11-recovery", "text after eq. (11)", statement, Verdict.UNDECIDED,
                         "needs an episode that returns from B to A", {},
                         "No such episode in this run.")
        tr, spec = self.outs[i]["trace"], self.specs[i]
        k_ba = [x["k"] for x in tr["transitions"] if x["from"] == "B" and x["to"] == "A"][-1]
        window = int(round(RECOVERY_WINDOW / tr["dt"]))
        if k_ba + window >= len(tr["t"]) or np.any(tr["state"][k_ba:k_ba + window] != 0):
            return Claim("eq11-recovery", "text after eq. (11)", statement, Verdict.UNDECIDED,
                         "needs the episode to stay in A after B -> A", {"episode": spec["name"]},
                         f"{spec['name']} does not stay in A for {RECOVERY_WINDOW:g} s after B -> A.")
        e = np.linalg.norm(tr["e"], axis=1)
        e0, e1 = float(e[k_ba]), float(e[k_ba + window])
        half = float(e[k_ba + window // 2])
        holds = e1 <= 0.1 * e0 and half <= e0
        return Claim(
            "eq11-recovery", "text after eq. (11)", statement,
            Verdict.HOLDS if holds else Verdict.DOES_NOT_HOLD,
            "task error norm (position [m] and ZYX angles [rad]) at B -> A and after it",
            {"episode": spec["name"], "t_B_to_A": float(tr["t"][k_ba]), "error_at_switch": e0,
             "error_half_window": half, "error_after_window": e1, "window_s": RECOVERY_WINDOW},
            f"In {spec['name']} the task error is {e0:.3g} when the robot returns to A at t = "
            f"{tr['t'][k_ba]:.3f} s (mostly the relaxed orientation), {half:.3g} "
            f"{RECOVERY_WINDOW / 2:g} s later and {e1:.3g} after {RECOVERY_WINDOW:g} s.")

    def _claim_detect_before_switch(self):
        """r_mild slightly above r_low: a contact is detected but the task goes on."""
        from robocheck.analyses.core.result import Claim

        statement = ("with r_mild slightly above r_low, a contact can be detected (||r|| >= "
                     "r_low) without being treated as a collision, so the robot continues the "
                     "original task in A")
        rows = []
        for rec in self.records:
            m = rec.get("metrics", {})
            if m.get("t_detect") is not None and m.get("transition_times"):
                rows.append((rec["name"], m["t_detect"], m["transition_times"][0]))
        if not rows:
            return Claim("detect-before-switch", "text on the thresholds", statement,
                         Verdict.UNDECIDED, "needs an episode with a detected contact", {},
                         "No episode detected a contact.")
        gaps = [(n, td, tt, tt - td) for n, td, tt in rows]
        best = max(gaps, key=lambda g: g[3])
        return Claim(
            "detect-before-switch", "text on the thresholds", statement,
            Verdict.HOLDS if best[3] > 0 else Verdict.DOES_NOT_HOLD,
            "detection time (||r|| >= r_low) against the first transition, per episode",
            {"episodes": [{"name": n, "t_detect": td, "t_first_transition": tt, "in_A_for_s": g}
                          for n, td, tt, g in gaps]},
            f"In {best[0]} the contact is detected at t = {best[1]:.3f} s and the robot stays "
            f"in A, on its task, until t = {best[2]:.3f} s ({1000 * best[3]:.0f} ms).")

    def _claim_direct_severe(self):
        """A -> C needs ||r|| to jump the band [r_mild, r_severe) within one period."""
        import numpy as np

        from robocheck.analyses.core.result import Claim

        statement = ("when a severe collision occurs during normal operation the robot goes "
                     "from A directly to C (condition ||r|| >= r_severe)")
        for i in range(len(self.records)):
            if "error" in self.outs[i] or not self.specs[i]["contacts"]:
                continue
            tr, spec = self.outs[i]["trace"], self.specs[i]
            k = next((x["k"] for x in tr["transitions"] if x["from"] == "A" and x["to"] == "C"),
                     None)
            if k is None:
                continue
            K = float(np.min(spec["control"]["observer_gain"]))
            th = spec["thresholds"]
            band = th["r_severe"] - th["r_mild"]
            needed = band / (K * tr["dt"])
            before = float(tr["norm_r"][k - 1]) if k > 0 else 0.0
            return Claim(
                "direct-severe", "condition A => C", statement, Verdict.HOLDS,
                "episode with a severe impact; the residual's rise over one control period",
                {"episode": spec["name"], "t": float(tr["t"][k]), "norm_r_before": before,
                 "norm_r_at_switch": float(tr["norm_r"][k]), "band_N_m": band,
                 "tau_c_needed_for_one_period_jump_N_m": needed,
                 "peak_tau_c_N_m": float(np.linalg.norm(tr["tau_c"], axis=1).max())},
                f"In {spec['name']}, ||r|| goes from {before:.2f} to {tr['norm_r'][k]:.2f} N m in "
                f"one control period and the robot goes A -> C at t = {tr['t'][k]:.3f} s. Since "
                f"r follows rdot = K (tau_c - r), a continuous rise crosses [r_mild, r_severe) "
                f"and triggers A -> B first unless it jumps the band ({band:g} N m) within one "
                f"period: that needs ||tau_c|| of about (r_severe - r_mild)/(K dt) = "
                f"{needed:.0f} N m or more. Slower severe collisions go A -> B -> C, which the "
                "B -> C condition still catches.")
        return Claim("direct-severe", "condition A => C", statement, Verdict.UNDECIDED,
                     "needs an episode that goes A -> C", {}, "No episode of this run goes A -> C.")

    def _claim_projector(self):
        import numpy as np
        from robocheck.analyses.arm6r.control import printed_projector, solve
        from robocheck.analyses.arm6r.robot import inertia_matrix
        from robocheck.analyses.arm6r.task import task_terms
        from robocheck.analyses.core.result import Claim

        q = np.asarray(self.specs[0]["initial"]["q"], float)
        data = self.robot.new_data()
        M = inertia_matrix(self.robot, data, q)
        _, J, _, _ = task_terms(self.robot, data, q, np.zeros(6))
        Minv = solve(M, np.eye(6))
        Lambda3 = solve(J[:3] @ Minv @ J[:3].T, np.eye(3))
        defined, message, residual6 = printed_projector(J, Lambda3, Minv)
        nulls = [r["audit"]["control"]["null_space_max"] for r in self.records
                 if r.get("audit", {}).get("control", {}).get("null_space_samples")]
        n_samples = sum(r["audit"]["control"]["null_space_samples"] for r in self.records
                        if r.get("audit", {}).get("control", {}).get("null_space_samples"))
        consistent = (f" With J_p in place of J (the dynamically consistent form, used here), "
                      f"J_p M^-1 N^T tau_0 stayed below {max(nulls):.1e} at all {n_samples} "
                      "samples in B." if nulls else "")
        return Claim(
            "eq12-projector", "eq. (12)",
            "the null-space torque is projected by I - J^T(q) Lambda(q) J(q) M^-1(q), with the "
            "6x6 analytic Jacobian J and the 3x3 task inertia Lambda = (J_p M^-1 J_p^T)^-1",
            Verdict.DOES_NOT_HOLD if not defined else Verdict.UNDECIDED,
            "dimension check of the printed product at the initial configuration",
            {"defined": defined, "numpy_error": message, "J_shape": [6, 6], "Lambda_shape": [3, 3],
             "norm_projector_with_6x6_Lambda": residual6,
             "max_null_space_accel_consistent": max(nulls) if nulls else None,
             "null_space_samples": n_samples},
            "As printed the projector is undefined: J^T is 6x6 and Lambda 3x3, a dimension "
            f"mismatch. With the 6x6 task inertia (J M^-1 J^T)^-1 instead, the projector is the "
            f"zero matrix (norm {residual6:.1e}): a square nonsingular J leaves no null space, so "
            f"tau_0 would be discarded.{consistent}")

    def _claim_null_gravity(self):
        from robocheck.analyses.arm6r.audit import states_of
        from robocheck.analyses.arm6r.statemachine import visited
        from robocheck.analyses.core.result import Claim

        if self.b_spec is None:
            return []
        lit = self.extra["literal12"]
        rec = next(r for r in self.records if r["name"] == self.b_spec["name"])
        if "error" in lit or "error" in self.outs[self.specs.index(self.b_spec)]:
            return []
        ca, la = rec["audit"]["control"], lit["audit"]["control"]
        if ca["max_position_error_B"] is None or la["max_position_error_B"] is None:
            return [Claim(
                "eq12-task-space-compensation", "eq. (12)",
                "in state B, law (12) keeps the 3-D position task while the orientation complies "
                "to tau_0 = K_r r", Verdict.UNDECIDED, "episode re-run with the literal law",
                {"episode": rec["name"]}, f"{rec['name']} did not visit B in both runs.")]
        lit_visited = visited(states_of(lit["trace"]))
        und = self.extra["undamped12"]
        und_visited = visited(states_of(und["trace"]))
        lit_states, und_states = _trunc(lit_visited), _trunc(und_visited)
        expected = list(self.b_spec["expected_states"])
        damping = float(self.b_spec["control"]["null_damping"])
        gravity_comp = float(self.b_spec["control"]["null_gravity_compensation"])
        position_kept = la["max_position_error_B"] < POSITION_TOLERANCE_B
        evidence = {
            "episode": rec["name"], "expected_states": expected,
            "max_position_error_B_m": ca["max_position_error_B"],
            "orientation_drift_B_compensated_rad": ca["max_orientation_error_B"],
            "orientation_drift_B_literal_rad": la["max_orientation_error_B"],
            "position_error_B_literal_m": la["max_position_error_B"],
            "states_literal": lit_states, "switches_literal": max(len(lit_visited) - 1, 0),
            "states_without_null_damping": und_states,
            "switches_without_null_damping": max(len(und_visited) - 1, 0),
            "null_damping_default": damping, "null_gravity_compensation_default": gravity_comp,
            "position_tolerance_B_m": POSITION_TOLERANCE_B}
        method = ("episode re-run with the printed law (tau_0 = K_r r, no null-space "
                  "compensation, no damping) and with this tool's law without its damping")
        position = Claim(
            "eq12-task-space-compensation", "eq. (12)",
            "in state B, law (12) keeps the 3-D position task (C qdot + g + tau_f compensated "
            "through J_p M^-1 (C qdot + g + tau_f)) while the orientation complies to tau_0 = K_r r",
            Verdict.HOLDS if position_kept else Verdict.DOES_NOT_HOLD, method, evidence,
            "Read with the brackets balanced (the seed text has one closing parenthesis too "
            "many after J_p M^-1 (C qdot + g + tau_f), an extraction glitch). "
            f"The printed law keeps the position: in {rec['name']} its position error in B stays "
            f"below {1000 * la['max_position_error_B']:.2f} mm (tolerance "
            f"{1000 * POSITION_TOLERANCE_B:g} mm) while the orientation drifts "
            f"{la['max_orientation_error_B']:.2f} rad; gravity is compensated only in the task "
            "space and acts uncompensated in the dynamic null space.")
        reflex = Claim(
            "eq12-reflex-cycle", "eq. (12) and the B -> A condition",
            "with law (12) and tau_0 = K_r r, a mild contact is accommodated in B and the robot "
            "returns to A once the contact is gone, switching once each way",
            Verdict.HOLDS if lit_visited == expected else Verdict.DOES_NOT_HOLD, method, evidence,
            f"With the printed law, {rec['name']} (velocity from differentiated encoder "
            f"positions, low-pass {self.b_spec['sensors']['velocity_filter_hz']:g} Hz; 0 = none) "
            f"visits {' '.join(lit_states)} (expected {' '.join(expected)}). This tool's law B departs from the printed one to "
            f"get the expected cycle: it also projects C qdot + g + tau_f into the null space "
            f"(factor {gravity_comp:g}) and adds a self-motion damping -{damping:g} M qdot to "
            f"tau_0; with both it visits {' '.join(rec['states'])}. Without the damping alone it "
            f"visits {' '.join(und_states)}: undamped self-motion couples with the filtered, "
            "differentiated velocity and makes ||r|| oscillate from one sample to the next. "
            "The A/B/C behaviour therefore rests on that departure, stated here.")
        return [position, reflex]

    def _claim_initial_momentum(self):
        import numpy as np

        from robocheck.analyses.arm6r.statemachine import Thresholds, replay, visited
        from robocheck.analyses.core.result import Claim

        statement = ("r(t) = K (M(q) qdot - int_0^t (tau + C^T qdot - g - tau_f + r) ds), "
                     "without the initial momentum M(q(0)) qdot(0), monitors collisions also "
                     "for a robot that starts in motion")
        idx = next((i for i, s in enumerate(self.specs) if s["trajectory"]["mode"] == "moving"), None)
        if idx is None or "error" in self.outs[idx]:
            return Claim("eq9-initial-momentum", "eq. (9)", statement, Verdict.UNDECIDED,
                         "needs an episode that starts in motion (trajectory.mode: moving)", {},
                         "No episode of this run starts in motion.")
        spec, tr = self.specs[idx], self.outs[idx]["trace"]
        th = Thresholds(**spec["thresholds"])
        shadow = tr["norm_r_no_initial_momentum"]
        states = visited(["A"] + replay(shadow, th, spec["b_to_a"]))
        above = np.nonzero(shadow >= th.r_low)[0]
        t_above = float(tr["t"][above[-1]]) if above.size else 0.0
        r0 = float(shadow[0])
        false_alarm = r0 >= th.r_low
        return Claim(
            "eq9-initial-momentum", "eq. (9)", statement,
            Verdict.DOES_NOT_HOLD if false_alarm else Verdict.HOLDS,
            "shadow residual without p(0), computed alongside the episode's residual",
            {"episode": spec["name"], "norm_r0_without_p0": r0, "norm_r0_with_p0": float(tr["norm_r"][0]),
             "r_severe": th.r_severe, "replayed_states_without_p0": _trunc(states),
             "above_r_low_until_s": t_above, "states_with_p0": self.records[idx]["states"]},
            ("Right for a start at rest (and eq. (10) holds from any start); the omission adds "
             "the transient K M(q0) qdot0 e^(-K t). " if false_alarm else
             "The omitted term stays below r_low here. ")
            + f"In {spec['name']} (starting at speed) the printed "
            f"residual starts at ||K M(q0) qdot0|| = {r0:.1f} N m"
            + (f" >= r_severe = {th.r_severe:g}" if r0 >= th.r_severe else "")
            + f"; replaying the state machine on it gives {' -> '.join(_trunc(states))} "
            f"at t = 0 (a false collision), and it stays above r_low until t = {t_above:.3f} s "
            f"(decay e^(-K t)). Subtracting M(q0) qdot0, ||r(0)|| = 0 and the episode stays in "
            f"{' '.join(self.records[idx]['states'])}.")

    def _claim_first_order(self):
        from robocheck.analyses.core.result import Claim

        errs = [(r["name"], r["audit"]["residual"]["max_error"], r["audit"]["residual"]["peak_tau_c"],
                 r["audit"]["residual"]["max_error_t"])
                for r in self.records if "residual" in r.get("audit", {})]
        o = self.order
        worst = max(errs, key=lambda e: e[1]) if errs else None
        ok = all(r["audit"]["residual"]["passed"] for r in self.records if "residual" in r.get("audit", {}))
        ok = ok and o["trapezoidal"][0] <= FREE_MOTION_FRACTION * min(
            s["thresholds"]["r_low"] for s in self.specs)
        return Claim(
            "eq10-first-order", "eq. (10)",
            "the residual obeys rdot = K (tau_c - r): a first-order (low-pass) estimate of the "
            "collision torque, tau_c ~ r for large K",
            Verdict.HOLDS_APPROXIMATELY if ok else Verdict.DOES_NOT_HOLD,
            "residual audit against the true tau_c of every episode; free-motion run",
            {"free_motion_max_norm_r": o["trapezoidal"][0], "order": o["order_trapezoidal"],
             "episodes": [{"name": n, "max_error": e, "peak_tau_c": p, "at_t": t}
                          for n, e, p, t in errs]},
            f"In discrete time with exact signals the only departure is the discretisation error "
            f"({o['trapezoidal'][0]:.1e} N m in free motion, order {o['order_trapezoidal']:.2f} in "
            f"dt; {o['euler'][0]:.1e} N m, order {o['order_euler']:.2f}, with a forward-Euler sum). "
            "From encoders and differentiated velocities, r follows the first-order response "
            f"within each episode's tolerance; the largest gap is {worst[1]:.2f} N m in {worst[0]} "
            f"at t = {worst[3]:.3f} s (peak ||tau_c|| {worst[2]:.1f} N m): the differentiated "
            "velocity lags fast changes of torque." if worst else "No episode ran.")

    def _claim_hysteresis(self):
        from robocheck.analyses.arm6r.statemachine import Thresholds, replay
        from robocheck.analyses.core.result import Claim

        statement = ("using r_low for B -> A (rather than r_mild) introduces hysteresis, so the "
                     "robot avoids switching several times between A and B when ||r|| oscillates "
                     "around r_mild")
        pairs = []
        for i, a in enumerate(self.specs):
            for j, b in enumerate(self.specs):
                if a["b_to_a"] == "r_low" and b["b_to_a"] == "r_mild" and _same_episode(a, b):
                    pairs.append((i, j))
        if not pairs:
            return Claim("hysteresis", "text after the switching conditions", statement,
                         Verdict.UNDECIDED, "needs two episodes that differ only in b_to_a", {},
                         "No such pair of episodes in this run.")
        ev, holds = [], True
        for i, j in pairs:
            if "error" in self.outs[i] or "error" in self.outs[j]:
                continue
            si, sj = self.records[i]["metrics"]["switches"], self.records[j]["metrics"]["switches"]
            th = Thresholds(**self.specs[i]["thresholds"])
            same_trace = replay(self.outs[i]["trace"]["norm_r"], th, "r_mild")
            n_same = sum(1 for k in range(1, len(same_trace)) if same_trace[k] != same_trace[k - 1])
            # switches that follow the previous one within 3 control periods are chatter of
            # the sampled, differentiated signal, not the slow oscillation the text means
            t_sw = [tr["t"] for tr in self.records[j]["transitions"]]
            period = 1.0 / float(self.p["control_rate"])
            fast = sum(1 for a_, b_ in zip(t_sw, t_sw[1:]) if b_ - a_ <= 3.5 * period)
            ev.append({"with_hysteresis": self.records[i]["name"], "switches_r_low": si,
                       "without": self.records[j]["name"], "switches_r_mild": sj,
                       "switches_r_mild_replayed_on_hysteresis_trace": n_same,
                       "switches_within_3_periods_of_previous": fast})
            holds &= sj > si
        if not ev:
            return None
        e = ev[0]
        return Claim(
            "hysteresis", "text after the switching conditions", statement,
            Verdict.HOLDS if holds else Verdict.DOES_NOT_HOLD,
            "paired episodes differing only in the B -> A threshold; replay of the r_mild rule "
            "on the hysteresis episode's own ||r|| trace",
            {"pairs": ev},
            f"{e['with_hysteresis']}: {e['switches_r_low']} switches with B -> A at r_low; "
            f"{e['without']}: {e['switches_r_mild']} switches at r_mild. Replaying the r_mild "
            f"rule on the first episode's own ||r|| trace gives "
            f"{e['switches_r_mild_replayed_on_hysteresis_trace']} switches. Of the "
            f"{e['switches_r_mild']} switches without hysteresis, "
            f"{e['switches_within_3_periods_of_previous']} follow the previous one within 3 "
            "control periods: most are sample-to-sample chatter of the residual computed from "
            "differentiated encoder positions, which hysteresis suppresses as well as the slow "
            "oscillation around r_mild the text describes.")

    def _claim_stop(self):
        import numpy as np

        from robocheck.analyses.core.result import Claim

        statement = ("in state C, with tau = g + K_r r, once the contact is lost r goes to zero "
                     "and, thanks to friction, the robot comes to a stop in zero gravity")
        cs = [(r, o) for r, o in zip(self.records, self.outs)
              if "error" not in o and "C" in r["states"]]
        if not cs:
            return Claim("eq13-stop", "text after eq. (13)", statement, Verdict.UNDECIDED,
                         "needs an episode reaching C", {}, "No episode of this run reached C.")
        stops = [{"name": r["name"], "t_enter_C": r["audit"]["control"].get("t_enter_C"),
                  "time_to_stop": r["audit"]["control"].get("time_to_stop")} for r, _ in cs]
        all_stop = all(s["time_to_stop"] is not None for s in stops)
        nf = self.extra.get("nofriction")
        nf_ev, nf_stopped = {}, None
        if nf is not None and "error" not in nf:
            speed = np.linalg.norm(nf["trace"]["qdot"], axis=1)
            nf_stopped = nf["trace"]["t_stop"] is not None
            inC = np.nonzero(nf["trace"]["state"] == 2)[0]
            k_after = min(len(speed) - 1, int(inC[0] + round(0.05 / nf["trace"]["dt"]))) if inC.size else 0
            nf_ev = {"episode": nf["name"], "stopped": nf_stopped,
                     "joint_speed_50ms_into_C": float(speed[k_after]),
                     "final_joint_speed": float(speed[-1]), "max_joint_speed": float(speed.max())}
        elif nf is not None:
            nf_ev = {"episode": nf["name"], "error": nf["error"]}
            nf_stopped = False
        verdict = Verdict.HOLDS if all_stop and nf_stopped is False else (
            Verdict.HOLDS_APPROXIMATELY if all_stop else Verdict.DOES_NOT_HOLD)
        ctrl = self.c_spec["control"] if self.c_spec else {}
        text_nf = ""
        if nf_ev.get("error"):
            text_nf = f" Without friction the simulation of {nf_ev['episode']} diverged."
        elif nf_ev:
            grew = nf_ev["max_joint_speed"] > 1.5 * nf_ev["joint_speed_50ms_into_C"]
            text_nf = (f" The same episode without friction does not stop: ||qdot|| is "
                       f"{nf_ev['joint_speed_50ms_into_C']:.3g} rad/s 50 ms into C and still "
                       f"{nf_ev['final_joint_speed']:.3g} rad/s at the end"
                       + (f" (up to {nf_ev['max_joint_speed']:.3g} rad/s: with nothing to "
                          "dissipate energy, the residual's small errors fed back through K_r r "
                          "add to it)." if grew else "."))
        return Claim(
            "eq13-stop", "text after eq. (13)", statement, verdict,
            f"episodes reaching C (joint damping d = {ctrl.get('damping', 0):g} 1/s), "
            f"stop when ||qdot|| < {ctrl.get('stop_speed', 0):g} rad/s for "
            f"{ctrl.get('stop_hold', 0):g} s; and a re-run without friction",
            {"episodes": stops, "without_friction": nf_ev},
            "; ".join(f"{s['name']} stops {s['time_to_stop']:.2f} s after entering C"
                      if s["time_to_stop"] is not None else f"{s['name']} does not stop"
                      for s in stops) + "." + text_nf)

    # -- table, figures, attachments, sections ----------------------------
    def _suite_table(self):
        from robocheck.analyses.core.result import Table

        cols = [("name", "episode"), ("expected", "expected"), ("visited", "visited"),
                ("detection_delay_ms", "detection delay [ms]"), ("switches", "switches"),
                ("peak_force", "peak force [N]"), ("noise_floor", "noise floor [N m]"),
                ("time_to_stop", "stop after C [s]"), ("audit", "audit")]
        rows = []
        for rec in self.records:
            m = rec.get("metrics", {})
            ctrl = rec.get("audit", {}).get("control", {})
            dd = m.get("detection_delay")
            rows.append({
                "name": rec["name"], "expected": " ".join(rec["expected_states"]),
                "visited": " ".join(_trunc(rec["states"])),
                "detection_delay_ms": None if dd is None else round(1000 * dd, 1),
                "switches": m.get("switches"),
                "peak_force": None if not m else round(m["peak_force"], 1),
                "noise_floor": None if m.get("noise_floor") is None else round(m["noise_floor"], 3),
                "time_to_stop": None if ctrl.get("time_to_stop") is None else round(ctrl["time_to_stop"], 2),
                "audit": "passed" if rec["audit"].get("passed") else "FAILED"})
        return Table("suite", "Episode suite", cols, rows,
                     "One row per episode: the expected and the visited state sequences, the delay "
                     "from contact start to ||r|| >= r_low, number of switches, peak contact force, "
                     "noise floor of ||r|| away from contacts, time to stop after entering C, and "
                     "whether every audit passed.")

    def _figures(self):
        from robocheck.analyses.core.result import Figure

        figs = []
        for rec, out in zip(self.records, self.outs):
            if "error" in out:
                continue
            figs.append(Figure(
                f"episode-{rec['name']}", f"Episode {rec['name']}",
                f"{rec['description'] or rec['name']}. Top left: ||r|| with the thresholds "
                f"r_low = {rec['r_low']:g}, r_mild = {rec['r_mild']:g}, r_severe = "
                f"{rec['r_severe']:g} N m, time in B shaded yellow, in C red. Top right: r (solid) "
                "and the true collision torque tau_c (dashed) per joint. Bottom: task errors "
                "(position, orientation) and joint torques.", out["figure_svg"]))
        return figs

    def _attachments(self):
        from robocheck.analyses.core.result import Attachment

        np = self.np
        atts = []
        stride = int(self.p["csv_stride"])
        head = (["t", "state", "norm_r"] + [f"r_{i}" for i in range(1, 7)]
                + [f"tau_c_{i}" for i in range(1, 7)] + [f"q_{i}" for i in range(1, 7)]
                + [f"qdot_{i}" for i in range(1, 7)]
                + ["e_px", "e_py", "e_pz", "e_yaw", "e_pitch", "e_roll"]
                + [f"tau_{i}" for i in range(1, 7)])
        for rec, out in zip(self.records, self.outs):
            if "error" in out:
                continue
            tr = out["trace"]
            n = len(tr["t"])
            keep = set(range(0, n, stride)) | {x["k"] for x in tr["transitions"]}
            keep |= {x["k"] - 1 for x in tr["transitions"] if x["k"] > 0} | {n - 1}
            idx = np.array(sorted(keep))
            num = np.hstack([tr["r"][idx], tr["tau_c"][idx], tr["q"][idx], tr["qdot"][idx],
                             tr["e"][idx], tr["tau"][idx]])
            lines = [",".join(head)]
            for row, k in zip(num, idx):
                lines.append(f"{tr['t'][k]:.4f},{'ABC'[tr['state'][k]]},{tr['norm_r'][k]:.6g},"
                             + ",".join(f"{v:.6g}" for v in row))
            atts.append(Attachment(name=rec["trace"], text="\n".join(lines) + "\n"))
        return atts

    def _sections(self):
        from robocheck.analyses.core.result import Section

        o = self.order
        sph = self.spherical_distance < 1e-9
        robot = [
            f"Robot: {self.robot.path}, end-effector frame {self.robot.ee_frame}, 6 revolute "
            "joints in a serial chain, rigid-body dynamics from Pinocchio (crba, "
            "computeCoriolisMatrix, computeGeneralizedGravity, aba). "
            + (f"The wrist is spherical: the axes of joints 4, 5 and 6 meet in one point "
               f"(distance {self.spherical_distance:.1e} m)." if sph else
               f"The wrist is not spherical: the axes of joints 4, 5 and 6 miss a common point by "
               f"{self.spherical_distance:.3g} m."),
            "Task: p = f_p(q), and phi = f_phi(q) as ZYX Euler angles (yaw, pitch, roll), "
            "R = Rz(yaw) Ry(pitch) Rx(roll). omega = T(phi) phidot with det T = -cos(pitch): the "
            "representation is singular at pitch = +-pi/2 (tool x-axis vertical); the episodes stay "
            "far from it. J = (J_p; T^-1 J_omega) is the analytic Jacobian of eq. (2); Jdot qdot "
            "comes from Pinocchio's classical frame acceleration at qddot = 0, without differencing.",
            "Friction tau_f = F_v qdot + F_c tanh(qdot / v_s) per joint (viscous plus smooth "
            "Coulomb, dissipative).",
        ]
        design = [
            "Residual: eq. (9) at the control rate from measured signals only: encoder positions "
            "(quantised, optional Gaussian noise), velocities by a second-order backward difference "
            "and an optional first-order low-pass filter. With the torque held over each period the "
            "torque integral is exact; the state-dependent terms and r are integrated by the "
            "trapezoidal rule (r implicitly, K being diagonal). The initial momentum M(q0) qdot0 "
            "is subtracted (see the claim on eq. (9)).",
            f"In free motion with the exact model and exact signals, max ||r|| is "
            f"{o['trapezoidal'][0]:.2e} N m at {1 / o['dt']:g} Hz (joint speeds up to "
            f"{o['max_joint_speed']:.2f} rad/s), against {o['euler'][0]:.2e} N m for a "
            f"forward-Euler sum; halving the rate multiplies them by "
            f"{o['trapezoidal'][1] / o['trapezoidal'][0]:.2f} and {o['euler'][1] / o['euler'][0]:.2f} "
            f"(orders {o['order_trapezoidal']:.2f} and {o['order_euler']:.2f}).",
            f"Plant: RK4 with {self.p['substeps']} step(s) per control period, more (up to 64) "
            "while a contact whose force changes faster than 4 control periods acts. Integrating "
            "a period again with twice the steps from the same state changes q by at most "
            f"{self.integration_error:.1e} rad ({self.integration_episode}). Whole trajectories "
            "are not compared: a discrete switch one sample earlier or later makes them part "
            "ways for reasons that are not integration error.",
            "Law (12) is implemented in the dynamically consistent form N^T = I - J_p^T Lambda J_p "
            "M^-1, with N^T applied to tau_0 + C qdot + g + tau_f (so gravity is compensated in the "
            "null space too; the literal law is re-run for the claim). tau_0 = K_r r - d_0 M qdot: "
            "the exam's K_r r plus a damping of the self-motion (control.null_damping, 0 gives the "
            "exam's tau_0). The optional joint damping of law (13) is written -d M(q) qdot so a light "
            "wrist joint cannot be destabilised by the sampled loop.",
            "A severe impact can only go A -> C directly if ||r|| jumps over the band "
            "[r_mild, r_severe) within one control period; r rises at most by about K dt ||tau_c|| "
            "per period, and the differentiated velocity sees a torque step one or two samples late, "
            "so a slower impact passes through B for a few milliseconds (A -> B -> C).",
        ]
        suite = []
        for rec in self.records:
            m = rec.get("metrics", {})
            if not m:
                suite.append(f"{rec['name']}: the simulation failed ({rec['audit'].get('error')}).")
                continue
            parts = [f"{rec['name']}: visited {' -> '.join(_trunc(rec['states']))} "
                     f"(expected {' -> '.join(rec['expected_states'])})"]
            if m.get("detection_delay") is not None:
                parts.append(f"contact detected {1000 * m['detection_delay']:.0f} ms after it began")
            if m["switches"]:
                parts.append(f"{m['switches']} switch(es), first at t = {m['transition_times'][0]:.3f} s")
            if m["peak_force"]:
                parts.append(f"peak contact force {m['peak_force']:.1f} N")
            if m.get("noise_floor") is not None:
                parts.append(f"noise floor of ||r|| {m['noise_floor']:.3f} N m "
                             f"({100 * m['noise_floor_over_r_low']:.0f} % of r_low)")
            if m.get("false_alarms"):
                parts.append(f"{m['false_alarms']} false alarm(s)")
            ctrl = rec["audit"]["control"]
            if ctrl.get("time_to_stop") is not None:
                parts.append(f"stopped {ctrl['time_to_stop']:.2f} s after entering C")
            parts.append("all audits passed" if rec["audit"]["passed"] else "an audit FAILED")
            suite.append("; ".join(parts) + ".")
        return [Section("robot", "The robot and the task", robot),
                Section("design", "Residual, plant and control: what was built", design),
                Section("episodes", "The episodes", suite)]

    def _summary_line(self):
        recs = self.records
        ok = sum(1 for r in recs if r["audit"].get("passed"))
        return (f"{len(recs)} episodes on {self.robot.path}: {ok} with every audit passed; "
                f"states matched in {sum(1 for r in recs if r['audit'].get('expected_states_matched'))}.")


def _trunc(states, n=12):
    states = list(states)
    return states if len(states) <= n else states[:n] + [f"... ({len(states) - 1} switches)"]


def _same_episode(a: dict, b: dict) -> bool:
    keys = ("duration", "thresholds", "initial", "trajectory", "contacts", "sensors", "mismatch",
            "friction", "control")
    return all(a[k] == b[k] for k in keys)
