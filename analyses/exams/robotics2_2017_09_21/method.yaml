# The method of Exercise 2, declared once: the residual (9) and its dynamics (10), the
# control laws (11)-(13), the transition rules of Fig. 2, and the setting of the episodes
# (thresholds and gains).  Everything that implements or shows the method reads it from
# here: the typeset maths of the reports, the grader's references, and the check that
# holds the simulator's fast numeric kernels (observer step, laws, transition function)
# to this declaration at seeded random states of the real arm.
#
# Expressions are in the safe law syntax of the answers (``@`` the matrix product,
# ``inv(X)``, ``X.T``, ``+ -``, a plain number times a matrix), never evaluated as Python,
# over the symbols below; conditions compare norm_r = ||r|| with the thresholds.
exercise: 2

# name: [rows, columns], meaning, and ``print``: the name the reports typeset when it is not
# the symbol's own (dots and subscripts: reports.notation); n = 6 joints, m = 3 position task
symbols:
  M: {shape: [6, 6], meaning: "inertia matrix M(q)"}
  C: {shape: [6, 6], meaning: "Coriolis and centrifugal matrix C(q, dq)"}
  g: {shape: [6, 1], meaning: "gravity torques g(q)"}
  tau_f: {shape: [6, 1], meaning: "friction torques tau_f(dq)"}
  tau: {shape: [6, 1], meaning: "the commanded joint torques"}
  tau_c: {shape: [6, 1], meaning: "the joint torque of a collision"}
  tau_0: {shape: [6, 1], meaning: "the null-space torque of law (12)"}
  q: {shape: [6, 1], meaning: "joint positions"}
  dq: {shape: [6, 1], meaning: "joint velocities"}
  r: {shape: [6, 1], meaning: "the momentum residual"}
  J: {shape: [6, 6], meaning: "the analytic Jacobian of the task x = (p, phi)"}
  J_p: {shape: [3, 6], meaning: "the position rows of J"}
  J_phi: {shape: [3, 6], meaning: "the orientation rows of J"}
  Jdot: {shape: [6, 6], meaning: "the time derivative of J", print: dJ}
  Jdot_p: {shape: [3, 6], meaning: "the time derivative of J_p", print: dJ_p}
  Lambda: {shape: [3, 3], meaning: "the task inertia of the position task"}
  I: {shape: [6, 6], meaning: "the identity"}
  f: {shape: [6, 1], meaning: "the task x = f(q)"}
  f_p: {shape: [3, 1], meaning: "the end-effector position p = f_p(q)"}
  x: {shape: [6, 1], meaning: "the task (p, phi)"}
  dx: {shape: [6, 1], meaning: "the task velocity"}
  p: {shape: [3, 1], meaning: "the end-effector position"}
  dp: {shape: [3, 1], meaning: "the end-effector velocity"}
  x_d: {shape: [6, 1], meaning: "the desired task"}
  dx_d: {shape: [6, 1], meaning: "the desired task velocity"}
  ddx_d: {shape: [6, 1], meaning: "the desired task acceleration"}
  p_d: {shape: [3, 1], meaning: "the desired position"}
  dp_d: {shape: [3, 1], meaning: "the desired velocity"}
  ddp_d: {shape: [3, 1], meaning: "the desired acceleration"}
  K: {shape: [6, 6], meaning: "the observer gain, diagonal, > 0"}
  K_P: {shape: [6, 6], meaning: "the proportional gain of law (11), > 0"}
  K_D: {shape: [6, 6], meaning: "the derivative gain of law (11), > 0"}
  K_Pp: {shape: [3, 3], meaning: "the proportional gain of law (12), > 0", print: "K_P,p"}
  K_Dp: {shape: [3, 3], meaning: "the derivative gain of law (12), > 0", print: "K_D,p"}
  K_r: {shape: [6, 6], meaning: "the reaction gain of laws (12) and (13), > 0"}
  D: {shape: [6, 6], meaning: "a joint velocity damping gain, > 0 (the damping the text after eq. (13) allows)"}

# eq. (9): r = K (M dq - int_0^t integrand ds); ``held`` is the input held over each
# control period (the commanded torque), the rest of the integrand is the state's
residual:
  source: eq. (9)
  gain: K
  momentum: M @ dq
  integrand: tau + C.T @ dq - g - tau_f + r
  held: tau
  meaning: >-
    the momentum residual from encoder signals, with K > 0 diagonal
  # the worked answer's reasoning (a report's Derivation), here and under each law
  derivation: >-
    The robot has encoders only, so a contact is seen through the momentum residual r of
    (9), computed from q, q̇ and the commanded τ, with K > 0 diagonal and the initial
    momentum p_0 = M(q(0)) q̇(0). Since Ṁ = C + Cᵀ, it obeys (10), a first-order filter of
    the collision torque τ_c = J_cᵀ(q) F, so r ≈ τ_c for a large K and r → 0 once the
    contact is lost, whatever law is active.

# eq. (10), what (9) implies: the residual is a first-order filter of tau_c
dynamics:
  key: rdot
  source: eq. (10)
  rdot: K @ (tau_c - r)
  # errors an answer is recognised by (a rubric rule may credit one): ``drop`` a term of a
  # sum missing, ``replace`` a sub-expression written as another; ``says`` the feedback
  errors:
    sign_error_10:
      replace: [tau_c - r, r - tau_c]
      says: >-
        sign error in (10): the residual obeys rdot = K (tau_c - r), so that r follows the
        collision torque tau_c with the stable first-order dynamics

# the laws of the states; ``key`` is the answer key that asks for the law.  ``accepted``:
# the variants the solution itself allows (an answer matching one is correct, with the
# note); ``slips``: slips an answer is recognised by, named only when correcting them
# makes the answer agree with the law (or an accepted variant) -- ``rename``: a name
# written where another belongs, ``transpose``: a matrix written transposed (or not)
# where the law has it the other way
laws:
  A:
    key: tau_A
    source: eq. (11)
    tau: M @ inv(J) @ (ddx_d + K_D @ (dx_d - J @ dq) + K_P @ (x_d - f) - Jdot @ dq) + C @ dq + g + tau_f
    slips:
      transposed_jacobian: {transpose: [J]}
    errors:
      missing_jdot_dq:
        drop: Jdot @ dq
        says: >-
          missing term: the term -Jdot dq is missing: the task acceleration is J ddq + Jdot dq,
          so the inverse has to subtract Jdot dq
    meaning: Cartesian feedback linearization of the 6-D task x = (p, phi), gains K_P, K_D > 0
    derivation: >-
      the 6-D task x = (p, φ) by Cartesian feedback linearisation, so the task error obeys
      ë + K_D ė + K_P e = 0 wherever J is nonsingular.
  B:
    key: tau_B
    source: eq. (12)
    # as implemented (and graded): the projector with the 3 x 6 J_p, which the task
    # inertia Lambda = (J_p M^-1 J_p^T)^-1 needs
    tau: >-
      J_p.T @ Lambda @ (ddp_d + K_Dp @ (dp_d - J_p @ dq) + K_Pp @ (p_d - f_p) - Jdot_p @ dq
      + J_p @ inv(M) @ (C @ dq + g + tau_f)) + (I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0
    # as printed: the projector multiplies the 6 x 6 J by the 3 x 3 Lambda
    printed: >-
      J_p.T @ Lambda @ (ddp_d + K_Dp @ (dp_d - J_p @ dq) + K_Pp @ (p_d - f_p) - Jdot_p @ dq
      + J_p @ inv(M) @ (C @ dq + g + tau_f)) + (I - J.T @ Lambda @ J @ inv(M)) @ tau_0
    printed_note: >-
      the projector uses the 6 × 6 Jacobian J with the 3 × 3 Λ, whose sizes do not match
    slips:
      # the printed slip: the 6 x 6 J where the projector needs J_p
      projector_full_J:
        rename: {J: J_p}
        says: >-
          dimensions: J^T Lambda multiplies a 6x6 J^T by the 3x3 Lambda of the position task;
          the projector needs the 3x6 J_p (I - J_p^T Lambda J_p M^-1). The official
          solution's printed (12) has the same slip
      # the 6 x 6 gains of (11) where (12) has its 3 x 3 K_Pp, K_Dp
      gains_of_6d_task:
        rename: {K_P: K_Pp, K_D: K_Dp}
        says: >-
          wrong gain names: K_P and K_D are the 6x6 gains of the 6-D task of (11); the 3-D
          position task of (12) has its own 3x3 gains K_Pp, K_Dp
      transposed_jacobian: {transpose: [J_p]}
    errors:
      missing_jdot_dq:
        drop: Jdot_p @ dq
        says: >-
          missing term: the term -Jdot dq is missing: the task acceleration is J ddq + Jdot dq,
          so the inverse has to subtract Jdot dq
      missing_projector:
        replace: ["(I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0", tau_0]
        says: >-
          missing projector: tau_0 is added without the null-space projector
          N^T = I - J_p^T Lambda J_p M^-1, so it also accelerates the end effector
    meaning: >-
      position task through J_p, tau_0 = K_r r projected by the dynamically consistent
      null-space projector
    derivation: >-
      the 3-D position task alone, through J_p and its task inertia Λ, and the reaction
      τ_0 through the dynamically consistent projector Nᵀ: J_p M⁻¹ Nᵀ τ_0 = 0, so the
      reaction cannot move the position; the orientation complies in the n - m = 6 - 3 = 3
      directions left. The exam prints the projector with the 6 × 6 J beside the 3 × 3 Λ,
      sizes that do not match; read with J_p it is the law above.
  C:
    key: tau_C
    source: eq. (13)
    tau: g + K_r @ r
    # the text after (13): "Joint velocity damping can be added so as to anticipate the
    # instant when the robot is finally at rest, but this will limit quick reaction to
    # collisions": a damping gain D > 0, or written with the name of a derivative gain
    accepted:
      - tau: g + K_r @ r - D @ dq
        note: &damping >-
          accepted with the joint velocity damping the solution allows after (13): the robot
          comes to rest sooner, at the price of a slower reaction to the collision
      - tau: g + K_r @ r - K_D @ dq
        note: *damping
    errors:
      gravity_missing_13:
        drop: g
        says: >-
          missing term: the gravity term is missing from (13): tau = g + K_r r, so that the
          robot does not fall while it reacts
    meaning: gravity compensation plus the reaction K_r r; the task is abandoned
    derivation: >-
      the task is abandoned: gravity is cancelled and the arm is pushed along r, away from
      the collision; once the contact is lost r → 0 and friction (or an added damping
      -D q̇) brings it to rest.

# what the laws use, defined by the solution
definitions:
  Lambda: {source: "after eq. (12)", expr: inv(J_p @ inv(M) @ J_p.T)}
  tau_0: {source: "after eq. (12)", expr: K_r @ r}
  x: {source: "text before eq. (2)", expr: f}
  dx: {source: "eq. (2)", expr: J @ dq}
  p: {source: "text before eq. (1)", expr: f_p}
  dp: {source: "eq. (2)", expr: J_p @ dq}

# the state diagram of Fig. 2: the first state is the initial one; a state no rule leaves
# is final.  Rules are tried in order; ``key`` is the answer key that asks for the rule.
# Two rules from the same state to the same state are alternatives: the first is the
# default, each is named by its ``rule``, and one marked ``accepted`` is a variant the
# solution allows.
states: [A, B, C]
transitions:
  - {key: trans_AC, from: A, to: C, when: "norm_r >= r_severe"}
  - {key: trans_AB, from: A, to: B, when: "r_mild <= norm_r < r_severe"}
  - {key: trans_BC, from: B, to: C, when: "norm_r >= r_severe"}
  - {key: trans_BA, from: B, to: A, when: "norm_r < r_low", rule: r_low}
  - {key: trans_BA, from: B, to: A, when: "norm_r < r_mild", rule: r_mild, accepted: true}

# the setting of the episodes: the arm (a robot robocheck knows by name, or a URDF or
# robot-profile file of the pack; collision-episodes' --robot overrides it), the thresholds
# [N m] and the diagonals of the gains (a number: the same on every joint), which an
# episode file may override, and the folder of the pack's episode suite (collision-episodes
# runs it by default)
setting:
  robot: lwr6r
  episodes: episodes
  thresholds: {r_low: 1.0, r_mild: 2.0, r_severe: 6.0}
  gains:
    K_P: [400.0, 400.0, 400.0, 100.0, 100.0, 100.0]
    K_D: [40.0, 40.0, 40.0, 20.0, 20.0, 20.0]
    K_Pp: 400.0
    K_Dp: 40.0
    K: 50.0
    K_r: 0.5

# The official solution's statements on the method, as printed: what each says and where.
# A study of robocheck's decides each by its id (collision-episodes' and threshold-roc's
# claims); one no study decides is reported undecided, and a study whose statement the
# pack does not declare is left out of the reports.
statements:
  - id: spherical-wrist
    source: "problem statement"
    says: >-
      the arm is a 6R robot with a spherical wrist (the axes of joints 4, 5 and 6 meet at
      one point)
  - id: eq12-projector
    source: "eq. (12)"
    says: >-
      the null-space torque is projected by I - Jᵀ(q) Λ(q) J(q) M⁻¹(q), with the 6 × 6
      analytic Jacobian J and the 3 × 3 task inertia Λ = (J_p M⁻¹ J_pᵀ)⁻¹
  - id: eq12-task-space-compensation
    source: "eq. (12)"
    says: >-
      in state B, law (12) keeps the 3-D position task (C q̇ + g + τ_f compensated through
      J_p M⁻¹ (C q̇ + g + τ_f)) while the orientation complies to τ_0 = K_r r
  - id: eq12-reflex-cycle
    source: "eq. (12) and the B → A condition"
    says: >-
      with law (12) and τ_0 = K_r r, a mild contact is accommodated in B and the robot
      returns to A once the contact is gone, switching once each way
  - id: eq9-initial-momentum
    source: "eq. (9)"
    says: >-
      r(t) = K (M(q) q̇ - ∫₀ᵗ (τ + Cᵀ q̇ - g - τ_f + r) ds), without the initial momentum
      M(q(0)) q̇(0), monitors collisions without false alarms from the start of the motion
  - id: eq10-first-order
    source: "eq. (10)"
    says: >-
      the residual obeys ṙ = K (τ_c - r): a first-order (low-pass) estimate of the
      collision torque, τ_c ~ r for large K
  - id: eq10-decay
    source: "text after eq. (10)"
    says: >-
      if at some time t the collision torque τ_c returns to zero, each component of r
      decays exponentially to zero (rate K, eq. (10))
  - id: eq11-recovery
    source: "text after eq. (11)"
    says: >-
      the PD action of law (11) recovers exponentially the task error left when the task
      is resumed (coming back to A from B)
  - id: detect-before-switch
    source: "text on the thresholds"
    says: >-
      with r_mild slightly above r_low, a contact can be detected (‖r‖ >= r_low) without
      being treated as a collision, so the robot continues the original task in A
  - id: direct-severe
    source: "condition A ⇒ C"
    says: >-
      when a severe collision occurs during normal operation the robot goes from A
      directly to C (condition ‖r‖ >= r_severe)
  - id: hysteresis
    source: "text after the switching conditions"
    says: >-
      using r_low for B → A (rather than r_mild) introduces hysteresis, so the robot
      avoids switching several times between A and B when ‖r‖ oscillates around r_mild
  - id: eq13-stop
    source: "text after eq. (13)"
    says: >-
      in state C, with τ = g + K_r r, once the contact is lost r goes to zero and, thanks
      to friction, the robot comes to a stop in zero gravity
  - id: c-moves-away
    source: "text on the state diagram, state C"
    says: >-
      when a severe collision occurs the robot abandons the task completely by bouncing
      away from the collision area (state C) and then stops
  - id: jacobian-nonsingular
    source: "statement, eq. (2)"
    says: >-
      the 6 × 6 analytic Jacobian J(q) is nonsingular in the region of interest
  - id: severity-spread
    source: "text on the thresholds"
    says: >-
      mild collisions generate small values of ‖r‖ and severe collisions large ones, so
      the fixed thresholds r_mild and r_severe on ‖r‖ tell them apart
  - id: r-low-floor
    source: "text on r_low"
    says: >-
      r_low is chosen above the floor of ‖r‖ left by position noise, numerical
      differentiation and model uncertainty, so contacts are detected with few or no false
      positives
  - id: eq10-large-k
    source: "text after eq. (10)"
    says: >-
      for a sufficiently large K, (10) gives τ_c ~ r: r is a proxy of the collision torque
  - id: eq11-linear
    source: "eq. (11)"
    says: >-
      law (11) makes the task error obey ë + K_D ė + K_P e = 0 exactly (Cartesian feedback
      linearisation)
  - id: b-redundancy
    source: "text on state B"
    says: >-
      in state B the task has dimension m = 3 and the robot n = 6 commands: the degree of
      redundancy is n - m = 3 (the null space that τ_0 acts in)
  - id: b-to-c
    source: "condition B ⇒ C"
    says: >-
      while in B, if the interaction force increases further (‖r‖ >= r_severe) the robot
      abandons the orientation task too and switches to C
  - id: eq12-null-space
    source: "text after eq. (12)"
    says: >-
      in state B, the torque τ_0 = K_r r projected in the dynamic null space of the
      position task gives a reaction to the collision torque consistent with that task
      (law (12) as printed: nothing else acts in the null space)
  - id: r-law-independent
    source: "text after eq. (9)"
    says: >-
      the residual (9) uses the actual control torque τ applied in any of the states A, B
      or C, so r, and its dynamics (10), do not depend on which control law is active
  - id: eq13-gravity
    source: "text before eq. (13)"
    says: >-
      in state C gravity must be cancelled (τ = g + K_r r, eq. (13)) to avoid a reaction
      biased by gravity
  - id: eq13-reaction
    source: "text before eq. (13)"
    says: >-
      in state C the robot reacts more or less strongly depending on the intensity (and
      direction in the joint space) of r
  - id: eq13-damping
    source: "text after eq. (13)"
    says: >-
      joint velocity damping added in state C anticipates the instant the robot is at
      rest, but limits the quick reaction to the collision
  - id: r-low-above-noise
    source: "text after 0 < r_low < r_mild < r_severe, on r_low"
    says: >-
      r_low, chosen above the noise of position sensing and velocity estimation and the
      model uncertainty, detects contacts reliably with few false positives
  - id: r-mild-slightly-above
    source: "text after 0 < r_low < r_mild < r_severe, on r_mild"
    says: >-
      r_mild is chosen only slightly above r_low, so that the control system may detect a
      contact but not yet consider it as a collision
  - id: hysteresis-r-low
    source: "text after 0 < r_low < r_mild < r_severe, on B → A"
    says: >-
      using r_low (rather than r_mild) for B → A introduces hysteresis, so the robot
      avoids switching several times between A and B when ‖r‖ oscillates around r_mild
