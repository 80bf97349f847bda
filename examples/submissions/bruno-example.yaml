# A weaker submission: I2 forgotten in M (and so in qdd0), the bare Taylor estimate for
# q2_max, gravity missing from (13), a sign error in (10), A -> B without its upper
# bound, the projector of (12) copied from the text with the 6x6 J, a scalar where a
# vector is asked, and the crossover ratio off by one (24).  pdd0_norm2 is written in
# LaTeX, as students write it.
student: "Bruno Example"
exam: robotics2-2017-09-21
answers:
  M: "[[I1 + m2*q2**2, 0], [0, m2]]"
  c: "[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]"
  g: "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]"
  qdd0: "(tau - m2*g0*sin(alpha)*q2*cos(q1))/(I1 + m2*q2**2)"
  pdd0_norm2:
    latex: "\\frac{F^2}{m_2^2} + \\frac{(q_2 + d_{c2})^2}{(I_1 + I_2 + m_2 q_2^2)^2} \\tau^2"
  q2_min: "-d_c2"
  q2_max: "L2/12"
  crossover_ratio: "24"
  rdot: "K @ (r - tau_c)"
  tau_A: "M @ inv(J) @ (ddx_d + K_D @ (dx_d - J @ dq) + K_P @ (x_d - f)) + C @ dq + g + tau_f"
  tau_B: "J_p.T @ Lambda @ (ddp_d + K_Dp @ (dp_d - J_p @ dq) + K_Pp @ (p_d - f_p) - Jdot_p @ dq + J_p @ inv(M) @ (C @ dq + g + tau_f)) + (I - J.T @ Lambda @ J @ inv(M)) @ tau_0"
  tau_C: "K_r @ r"
  trans_AB: "norm_r >= r_mild"
  trans_AC: "norm_r >= r_severe"
  trans_BC: "norm_r >= r_severe"
  trans_BA: "norm_r < r_low"
