# The rubric of this exam pack, robocheck grade's default: points per answer key, and
# partial credit.  A question's points are those of the keys it asks for (exam.yaml).
#
# Per key:
#   points:  what a correct answer earns (>= 0)
#   partial: "entry" (vectors and matrices: points x the fraction of right entries,
#            the default) or "none" (all or nothing)
#   rules:   tried in order, the first whose `when` names a recognised error of the
#            answer applies (a potential response tree of depth one, as in STACK):
#            the answer earns at least `score` x `points` (the larger of that and the
#            partial credit of its right entries: a rule never lowers a score), and
#            `feedback` is added.
# `c` covers an answer given as the matrix `C` (judged through C dq = c).
#
# unreadable: the fraction of a key's points an answer that could not be read earns
# (such answers are listed for the teacher's review, who may then mark them by hand).
# 0 here: credit for text nobody could read would reward it; a course that wants a
# floor meanwhile sets, say, 0.5.
name: default
unreadable: 0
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
      # only when it is the answer's one slip (the judge recognises it only then): the
      # printed (12) has the same one, so the rest of the law earns half
      - {when: projector_full_J, score: 0.5, feedback: "Half credit: the only slip is the printed official solution's own."}
      # a name slip, nothing else: the structure of (12) is right, but as written the 6x6
      # gains of (11) cannot multiply the 3-vectors of the position task
      - {when: gains_of_6d_task, score: 0.5, feedback: "Half credit: the law is right but for the names of its gains."}
      - {when: missing_jdot_dq, score: 0.5, feedback: "Half credit: the law is right but for -Jdot_p dq."}
  tau_C:
    points: 1
    rules:
      - {when: gravity_missing_13, score: 0.5, feedback: "Half credit: K_r r alone lets the robot fall."}
  # boundary: the condition differs from the reference only at a threshold itself (< for
  # <=). The thresholds are design values and ||r|| is a noisy continuous signal, so the
  # switch is the same except on a set of measure zero: the right idea with a careless
  # comparison earns half, not nothing (and not all: the solution's conditions close the
  # bands on purpose, so that every value of ||r|| falls in exactly one).
  trans_AB:
    points: 1
    rules:
      - {when: missing_upper_bound, score: 0.5, feedback: "Half credit: without r_severe the condition overlaps A -> C."}
      - {when: boundary, score: 0.5, feedback: "Half credit: right but at the threshold itself."}
  trans_AC:
    points: 1
    rules:
      - {when: boundary, score: 0.5, feedback: "Half credit: right but at the threshold itself."}
  trans_BC:
    points: 1
    rules:
      - {when: boundary, score: 0.5, feedback: "Half credit: right but at the threshold itself."}
  trans_BA:
    points: 1
    rules:
      - {when: boundary, score: 0.5, feedback: "Half credit: right but at the threshold itself."}
