"""The prose and tables of an rp-model Result, built from the numbers."""

from __future__ import annotations

from robocheck.analyses.core.result import Section, Table, Verdict, round_off

#: the Pinocchio algorithm each cross-checked quantity is compared with
PINOCCHIO_FUNCTIONS = {"M": "crba", "c": "nonLinearEffects - computeGeneralizedGravity",
                       "g": "computeGeneralizedGravity", "qdd0": "aba at dq = 0",
                       "pdd0": "getFrameClassicalAcceleration (LOCAL_WORLD_ALIGNED)"}


def pinocchio_table(pin) -> Table:
    """Worst relative residual per quantity of the Pinocchio cross-check."""
    from robocheck.analyses.rp.pinocchio_check import QUANTITIES

    report, rtol = pin.report, pin.rtol
    return Table(
        "pinocchio-residuals", "Pinocchio cross-check: worst relative residual per quantity",
        [("quantity", "quantity"), ("pinocchio", "Pinocchio algorithm"),
         ("worst", "worst relative residual"), ("sample", "worst sample"),
         ("rtol", "tolerance"), ("ok", "within tolerance")],
        [{"quantity": k, "pinocchio": PINOCCHIO_FUNCTIONS[k], "worst": report.worst[k],
          "sample": report.worst_sample[k], "rtol": rtol,
          "ok": report.worst[k] <= rtol} for k in QUANTITIES],
        caption=f"{report.count} samples, seed {pin.seed}; residual = max|a - b| / "
                f"max(max|a|, max|b|).")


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
    """Derivation, verification and findings, from the evidence and the verdicts."""
    p = ev.params
    passed = sum(1 for c in checks if c.passed)
    pin, energy = ev.pinocchio, ev.energy
    worst = max(pin.report.worst.values())
    by = {v: [claim_name(c) for c in claims if c.verdict is v] for v in Verdict}
    undecided = by[Verdict.UNDECIDED]
    return [
        Section("derivation", "Derivation", [
            "The model is derived by Lagrange from the kinematics: the position of link "
            "2's centre of mass q2 (cos q1, sin q1), the end effector d_c2 beyond it, and "
            "gravity g0 (0, -sin alpha, -cos alpha) in base coordinates for the plane "
            "tilted by alpha about x0. M is the Hessian of T in the joint velocities, the "
            "Christoffel symbols of M give the factorisation C, and g = (dU/dq)^T.",
            "The derivation is symbolic; the numeric parameters (m2 = "
            f"{p['m2']:g} kg, L2 = {p['L2']:g} m, d_c2 = {p['d_c2']:g} m, I1 = {p['I1']:g} "
            f"kg m^2, I2 = {p['I2']:.4g} kg m^2, alpha = {p['alpha']:.4g} rad) feed only "
            "the figures and the numeric checks."]),
        Section("verification", "Verification", [
            f"{passed} of {len(checks)} checks pass. A second derivation with Kane's "
            "method (sympy.physics.mechanics) agrees symbolically. Pinocchio agrees at "
            f"{pin.report.count} states and parameter sets (seed {pin.seed}) with a "
            f"worst relative residual {round_off(worst, 1e-12)} (tolerance {pin.rtol:g}).",
            "Along a motion integrated with scipy under time-varying inputs, the energy "
            "balance holds to a relative error "
            f"{round_off(max(energy['integral'], energy['pointwise']), 1e-10)} "
            f"(tolerance {energy['rtol']:g})."]),
        Section("findings", "Findings on the official solution", [
            f"Hold: {'; '.join(by[Verdict.HOLDS]) or 'none'}. "
            f"Do not hold: {'; '.join(by[Verdict.DOES_NOT_HOLD]) or 'none'}."
            + (f" Undecided: {'; '.join(undecided)}." if undecided else ""),
            "Eq. (8) and the statement that the squared norm depends only on q2 are made "
            "for alpha = 0 and hold there; on a tilted plane gravity adds q1-dependent "
            "terms. The minimiser q2 = -d_c2 needs tau != 0.",
            *[f"{claim_name(c)}: {c.finding}" for c in claims
              if c.verdict in (Verdict.DOES_NOT_HOLD, Verdict.UNDECIDED)]]),
    ]
