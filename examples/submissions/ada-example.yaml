# A good submission with three typical slips: the factor 2 of the Coriolis term of joint 1
# is missing, gravity has the wrong sign, and B -> A uses r_mild (allowed by the exam, but
# it removes the hysteresis).  Everything else is right, some of it in other forms.
student: "Ada Example"
exam: robotics2-2017-09-21
answers:
  M: "Matrix([[m2*q2^2 + I2 + I1, 0], [0, m2]])"
  c: "[m2*q2*dq1*dq2, -m2*q2*dq1^2]"
  g: "[-m2*g0*sin(alpha)*q2*cos(q1), -m2*g0*sin(alpha)*sin(q1)]"
  qdd0: "[(tau - m2*g0*sin(alpha)*q2*cos(q1))/(I1 + I2 + m2*q2**2), F/m2 - g0*sin(alpha)*sin(q1)]"
  pdd0_norm2: "(F/m2)**2 + tau**2*((q2 + d_c2)/(I1 + I2 + m2*q2**2))**2"
  q2_min: "-d_c2"
  q2_max: "Min(L2, -L2/2 + sqrt(L2**2/3 + I1/m2))"
  crossover_ratio: "23"
  rdot: "K @ tau_c - K @ r"
  tau_A: "M @ inv(J) @ (ddx_d + K_D @ (dx_d - J @ dq) + K_P @ (x_d - f) - Jdot @ dq) + C @ dq + g + tau_f"
  tau_B: "J_p.T @ Lambda @ (ddp_d + K_Dp @ (dp_d - J_p @ dq) + K_Pp @ (p_d - f_p) - Jdot_p @ dq) + J_p.T @ Lambda @ J_p @ inv(M) @ (C @ dq + g + tau_f) + tau_0 - J_p.T @ Lambda @ J_p @ inv(M) @ tau_0"
  tau_C: "g + K_r @ r"
  trans_AB: "norm_r >= r_mild and norm_r < r_severe"
  trans_AC: "norm_r >= r_severe"
  trans_BC: "r_severe <= norm_r"
  trans_BA: "norm_r < r_mild"
