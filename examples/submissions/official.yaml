# The official solution of 21 September 2017 written as a submission: eqs. (3), (4), (5),
# (8), the maxima of h(q2), (10)-(13) and the switching conditions.  The one slip of the
# printed text is corrected: the null-space projector of (12) uses the 3x6 J_p, not the
# 6x6 J (with J the projector is zero, or undefined with the 3x3 Lambda).  It must score
# full marks.
student: "Official solution (projector of (12) corrected)"
exam: robotics2-2017-09-21
answers:
  M: "[[I1 + I2 + m2*q2**2, 0], [0, m2]]"
  c: "[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]"
  g: "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]"
  qdd0: "[(tau - m2*g0*sin(alpha)*q2*cos(q1))/(I1 + I2 + m2*q2**2), (F - m2*g0*sin(alpha)*sin(q1))/m2]"
  pdd0_norm2: "F**2/m2**2 + (q2 + d_c2)**2/(I1 + I2 + m2*q2**2)**2*tau**2"
  q2_min: "-d_c2"
  q2_max: "-L2/2 + sqrt((L2/2)**2 + I1/m2 + L2**2/12)"
  crossover_ratio: "23"
  rdot: "K @ (tau_c - r)"
  tau_A: "M @ inv(J) @ (ddx_d + K_D @ (dx_d - J @ dq) + K_P @ (x_d - f) - Jdot @ dq) + C @ dq + g + tau_f"
  tau_B: "J_p.T @ Lambda @ (ddp_d + K_Dp @ (dp_d - J_p @ dq) + K_Pp @ (p_d - f_p) - Jdot_p @ dq + J_p @ inv(M) @ (C @ dq + g + tau_f)) + (I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0"
  tau_C: "g + K_r @ r"
  trans_AB: "r_mild <= norm_r < r_severe"
  trans_AC: "norm_r >= r_severe"
  trans_BC: "norm_r >= r_severe"
  trans_BA: "norm_r < r_low"
