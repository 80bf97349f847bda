# The rubric of this exam pack, robocheck grade's default: points per answer key, and
# partial credit.  A question's points are those of the keys it asks for (exam.yaml).
#
# Per key:
#   points:  what a correct answer earns (>= 0)
#   partial: "entry" (vectors and matrices: points x the fraction of right entries,
#            the default) or "none" (all or nothing)
#   rules:   tried in order, the first whose `when` names a recognised error of the
#            answer applies (a potential response tree of depth one, as in STACK):
#            `score` is the fraction of `points` given instead, `feedback` is added.
# `c` covers an answer given as the matrix `C` (judged through C dq = c).
name: default
keys:
  M:
    points: 2
    rules:
      - {when: offdiagonal_M, score: 0.25, feedback: "M(q) of the RP robot has no off-diagonal terms."}
  c:
    points: 2
    rules:
      - {when: coriolis_factor_2, score: 0.5, feedback: "Half credit: only the factor 2 is missing."}
  g:
    points: 2
    rules:
      - {when: gravity_sign, score: 0.25, feedback: "A quarter of the credit: the terms are right, the sign is not."}
  qdd0:
    points: 2
    rules:
      - {when: scalar_for_vector, score: 0.25, feedback: "A quarter of the credit: qdd0 has two components."}
  pdd0_norm2: {points: 2, partial: none}
  q2_min: {points: 1, partial: none}
  q2_max: {points: 2, partial: none}
  crossover_ratio: {points: 1, partial: none}
  rdot:
    points: 1
    rules:
      - {when: sign_error_10, score: 0.5, feedback: "Half credit for the structure of (10)."}
  tau_A:
    points: 2
    rules:
      - {when: missing_jdot_dq, score: 0.5, feedback: "Half credit: the law is right but for -Jdot dq."}
  tau_B:
    points: 3
    rules:
      - {when: projector_full_J, score: 0.5, feedback: "Half credit: the printed official solution makes the same slip."}
      - {when: missing_jdot_dq, score: 0.5, feedback: "Half credit: the law is right but for -Jdot_p dq."}
  tau_C:
    points: 1
    rules:
      - {when: gravity_missing_13, score: 0.5, feedback: "Half credit: K_r r alone lets the robot fall."}
  trans_AB:
    points: 1
    rules:
      - {when: missing_upper_bound, score: 0.5, feedback: "Half credit: without r_severe the condition overlaps A -> C."}
  trans_AC: {points: 1}
  trans_BC: {points: 1}
  trans_BA: {points: 1}
