"""The prose and tables of an rp-model Result, built from the numbers."""

from __future__ import annotations

from robocheck.analyses.core.result import Answer, Section, Table, round_off
from robocheck.analyses.rp.figures import NORM_ALONG_Q2, NORM_MAP

#: the Pinocchio algorithm each cross-checked quantity is compared with
PINOCCHIO_FUNCTIONS = {"M": "crba", "c": "nonLinearEffects - computeGeneralizedGravity",
                       "g": "computeGeneralizedGravity", "qdd0": "aba at dq = 0",
                       "pdd0": "getFrameClassicalAcceleration (LOCAL_WORLD_ALIGNED)"}


#: the cross-checked quantities as the report names them (the code's keys are not words)
QUANTITY_WORDS = {"M": "M(q)", "c": "c(q, q̇)", "g": "g(q)", "qdd0": "q̈0", "pdd0": "p̈0"}


def pinocchio_table(pin) -> Table:
    """Worst relative residual per quantity of the Pinocchio cross-check."""
    from robocheck.analyses.rp.pinocchio_check import QUANTITIES

    report, rtol = pin.report, pin.rtol
    return Table(
        "pinocchio-residuals", "Pinocchio cross-check: worst relative residual per quantity",
        [("quantity", "quantity"), ("pinocchio", "Pinocchio algorithm"),
         ("worst", "worst relative residual"), ("sample", "worst sample"),
         ("rtol", "tolerance"), ("ok", "within tolerance")],
        [{"quantity": QUANTITY_WORDS[k], "pinocchio": PINOCCHIO_FUNCTIONS[k], "worst": report.worst[k],
          "sample": report.worst_sample[k], "rtol": rtol,
          "ok": report.worst[k] <= rtol} for k in QUANTITIES],
        caption=f"{report.count} samples, seed {pin.seed}; residual = max|a − b| / "
                f"max(max|a|, max|b|).", appendix=True)


#: what each claim is about, so findings name statements in words, not by id
TOPICS = {"T": "the kinetic energy", "eq-3": "the inertia matrix",
          "c": "the Coriolis and centrifugal terms", "U2": "the potential energy",
          "eq-4-underbrace": "the label of the underbrace", "eq-4": "the gravity vector",
          "eq-5": "the joint acceleration from rest", "p": "the end-effector position",
          "pdot": "the end-effector velocity", "eq-6": "the end-effector acceleration",
          "eq-7": "its squared norm", "eq-8": "the squared norm at alpha = 0",
          "eq-8-addends": "the two addends of eq. (8)",
          "eq-8-q2-only": "the dependence on q2 alone",
          "q2-min": "the minimiser of the squared norm"}


def claim_name(claim) -> str:
    """A claim named in words: where it is printed and what it is about.

    >>> from robocheck.analyses.core.result import Claim, Verdict
    >>> claim_name(Claim("eq-8-addends", "text after eq. (8)", "", Verdict.HOLDS))
    'text after eq. (8), the two addends of eq. (8)'
    """
    topic = TOPICS.get(claim.id)
    return f"{claim.source}, {topic}" if topic else claim.source


def sections(ev, checks, claims) -> list[Section]:
    """The verification, in the appendix: the derivation is in the answers
    (:func:`answers`), the findings in the report's verdict box."""
    p = ev.params
    passed = sum(1 for c in checks if c.passed)
    pin, energy = ev.pinocchio, ev.energy
    worst = max(pin.report.worst.values())
    return [
        Section("verification", "How the model was verified", [
            f"{passed} of {len(checks)} checks pass. A second derivation with Kane's "
            "method agrees symbolically. Pinocchio agrees at "
            f"{pin.report.count} states and parameter sets ({pin.random_parameter_sets} random "
            f"draws and {pin.run_parameter_states} at this run's parameters, seed {pin.seed}) "
            "with a "
            f"worst relative residual {round_off(worst, 1e-12)} (tolerance {pin.rtol:g}).",
            "Along a motion integrated under time-varying inputs, the energy "
            "balance holds to a relative error "
            f"{round_off(max(energy['integral'], energy['pointwise']), 1e-10)} "
            f"(tolerance {energy['rtol']:g}).",
            "The derivation is symbolic; the numeric parameters (m2 = "
            f"{p['m2']:g} kg, L2 = {p['L2']:g} m, d_c2 = {p['d_c2']:g} m, I1 = {p['I1']:g} "
            f"kg m², I2 = {p['I2']:.4g} kg m², α = {p['alpha']:.4g} rad) feed only "
            "the figures and the numeric checks."], appendix=True),
    ]


def _verdict(claims, ids, holds: str) -> str:
    """The verdict sentence of an answer: ``holds`` when every claim ``ids`` holds, else
    the claims that do not, each with its verdict."""
    from robocheck.analyses.core.result import Verdict

    mine = [c for c in claims if c.id in ids]
    off = [c for c in mine if c.verdict is not Verdict.HOLDS]
    if not off:
        return holds
    return (f"{len(mine) - len(off)} of the {len(mine)} official statements hold; "
            + "; ".join(f"{claim_name(c)} {c.verdict.value}" for c in off) + ".")


#: the official statements set beside each answer
ANSWER_CLAIMS = {"1.1": ("T", "eq-3", "c", "U2", "eq-4", "eq-4-underbrace"),
                 "1.2": ("eq-5",),
                 "1.3.a": ("p", "pdot", "eq-6", "eq-7", "eq-8", "eq-8-addends", "eq-8-q2-only",
                           "q2-min")}


def answers(ev, claims) -> list[Answer]:
    """Questions 1.1, 1.2 and 1.3.a worked as a textbook does: the kinematics, the energies,
    the model; the acceleration from rest; the end effector's acceleration and its norm."""
    from robocheck.analyses.core.result import Verdict

    underbrace = next((c for c in claims if c.id == "eq-4-underbrace"), None)
    one_one = _verdict(claims, ANSWER_CLAIMS["1.1"][:5],
                       "The official M(q), c(q, q̇) and g(q) hold for every tilt α in [0, π/2]")
    if underbrace is not None and underbrace.verdict is Verdict.DOES_NOT_HOLD:
        one_one = one_one.rstrip(".") + ("; only the label of the underbrace before eq. (4) "
                                         "does not hold as printed, a misplaced label that "
                                         "changes neither U2 nor g(q).")
    elif not one_one.endswith("."):
        one_one += "."
    return [
        Answer("1.1", ["M", "c", "g"], [
            "Link 1 only rotates, with kinetic energy ½ I1 q̇1². The centre of mass of link 2 "
            "is at q2 (cos q1, sin q1): its velocity has a radial part q̇2 and a tangential "
            "part q2 q̇1, and link 2 also spins at q̇1, so T = ½ (I1 + I2 + m2 q2²) q̇1² + "
            "½ m2 q̇2². M(q) is the Hessian of T in the joint velocities: diagonal, with "
            "M11 = I1 + I2 + m2 q2² and M22 = m2.",
            "Only M11 depends on q, through q2, so the Christoffel symbols of M leave two "
            "terms: the Coriolis term 2 m2 q2 q̇1 q̇2 on joint 1 and the centrifugal term "
            "−m2 q2 q̇1² on joint 2.",
            "On the plane tilted by α about x0 the component of gravity in the plane is "
            "g0 sin α; the centre of mass of link 2 is at height q2 sin q1 on it, so "
            "U = m2 g0 sin α q2 sin q1 (link 1 does not move its centre of mass) and g(q) is "
            "the gradient of U: m2 g0 sin α (q2 cos q1, sin q1)."],
            check="lagrange-vs-mechanics", claims=list(ANSWER_CLAIMS["1.1"]), verdict=one_one),
        Answer("1.2", ["qdd0"], [
            "At rest q̇ = 0, so c = 0 and M(q) q̈0 = (τ, F) − g(q). M is diagonal, so each "
            "joint's acceleration is its net generalised force over its own inertia: "
            "the torque τ less the gravity torque m2 g0 sin α q2 cos q1, over "
            "I1 + I2 + m2 q2²; the force F less the gravity force m2 g0 sin α sin q1, over m2."],
            check="pinocchio-crosscheck", claims=list(ANSWER_CLAIMS["1.2"]),
            verdict=_verdict(claims, ANSWER_CLAIMS["1.2"],
                             "Eq. (5) holds for every tilt α, as printed.")),
        Answer("1.3.a", ["pdd0_norm2", "q2_min"], [
            "The end effector is d_c2 beyond the centre of mass of link 2, on its axis: "
            "p = (q2 + d_c2)(cos q1, sin q1). At rest ṗ = 0 and p̈0 = J(q) q̈0: a radial part "
            "q̈0,2 along the link and a tangential part (q2 + d_c2) q̈0,1 normal to it, "
            "rotated by the angle q1.",
            "A rotation keeps lengths, so ‖p̈0‖² = q̈0,2² + (q2 + d_c2)² q̈0,1² for every tilt "
            "(eq. (7)). At α = 0 gravity is normal to the plane and drops out: "
            "‖p̈0‖² = F²/m2² + τ² (q2 + d_c2)²/(I1 + I2 + m2 q2²)², a function of q2 alone "
            "(Figures 1 and 2). On a tilted plane, as the answer above shows, it depends on "
            "q1 too.",
            "The τ-term is a square and vanishes only at q2 = −d_c2, where the end effector is "
            "on the axis of joint 1 and motor 1 cannot accelerate it: there the norm is "
            "least, F²/m2², whatever m2, I1 and I2 (for τ ≠ 0; with τ = 0 every q2 gives it)."],
            check="pdd0-norm-independent-of-q1", claims=list(ANSWER_CLAIMS["1.3.a"]),
            figures=[NORM_MAP, NORM_ALONG_Q2],
            verdict=_verdict(claims, ANSWER_CLAIMS["1.3.a"],
                             "Eqs. (6)-(8) and the minimiser q2* = −d_c2 hold at α = 0, "
                             "the setting of the question (the minimiser needs τ ≠ 0); on a "
                             "tilted plane the norm also depends on q1.")),
    ]
