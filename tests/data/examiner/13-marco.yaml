# mixed: text where easy, LaTeX where long, the official solution's allowances
student: "Marco Ferri"
exam: robotics2-2017-09-21
answers:
  M: "[[I1 + I2 + m2*q2**2, 0], [0, m2]]"
  c: {latex: '\begin{pmatrix} 2 m_2 q_2 \dot{q}_1 \dot{q}_2 \\ -m_2 q_2 \dot{q}_1^{2} \end{pmatrix}'}
  g: "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]"
  qdd0: {latex: '\begin{pmatrix} \frac{\tau - m_2 g_0 \sin(\alpha) q_2 \cos(q_1)}{I_1 + I_2 + m_2 q_2^2} \\ \frac{F}{m_2} - g_0 \sin(\alpha)\sin(q_1) \end{pmatrix}'}
  pdd0_norm2: {latex: '\frac{F^2}{m_2^2} + \frac{(q_2 + d_{c2})^2 \tau^2}{(I_1 + I_2 + m_2 q_2^2)^2}'}
  q2_min: "-L2/2"
  q2_max: {latex: '\sqrt{\frac{L_2^2}{3} + \frac{I_1}{m_2}} - \frac{L_2}{2}'}
  crossover_ratio: "23"
  rdot: "K @ (tau_c - r)"
  tau_A: "M @ inv(J) @ (ddx_d + K_D @ (dx_d - J @ dq) + K_P @ (x_d - f) - Jdot @ dq) + C @ dq + g + tau_f"
  tau_B: "J_p.T @ Lambda @ (ddp_d + K_Dp @ (dp_d - J_p @ dq) + K_Pp @ (p_d - f_p) - Jdot_p @ dq + J_p @ inv(M) @ (C @ dq + g + tau_f)) + (I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0"
  tau_C: {latex: 'g + K_r r - K_D \dot{q}'}
  trans_AB: {latex: 'r_{mild} \le \|r\| < r_{severe}'}
  trans_AC: "norm_r >= r_severe"
  trans_BC: "norm_r >= r_severe"
  trans_BA: {latex: '\|r\| < r_{mild}'}
