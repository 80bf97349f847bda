# LaTeX with slips: the errors must be judged, not the typing
student: "Farid Haddad"
exam: robotics2-2017-09-21
answers:
  M: {latex: '\begin{bmatrix} I_1 + I_2 + m_2 q_2^2 & m_2 q_2 \\ m_2 q_2 & m_2 \end{bmatrix}'}
  c: {latex: '\begin{pmatrix} 2 m_2 q_2 \dot q_1 \dot q_2 \\ m_2 q_2 \dot q_1^2 \end{pmatrix}'}
  g: {latex: '\begin{pmatrix} m_2 g_0 q_2 \cos q_1 \\ m_2 g_0 \sin q_1 \end{pmatrix}'}
  qdd0: {latex: '\begin{pmatrix} \frac{\tau - m_2 g_0 \sin\alpha \, q_2 \cos q_1}{I_1 + m_2 q_2^2} \\ \frac{F - m_2 g_0 \sin\alpha \sin q_1}{m_2} \end{pmatrix}'}
  pdd0_norm2: {latex: '\frac{F^2}{m_2^2} + \frac{\tau^2 q_2^2}{(I_1 + I_2 + m_2 q_2^2)^2}'}
  q2_min: {latex: '-\frac{L_2}{2}'}
  q2_max: {latex: '\sqrt{\frac{I_1}{m_2} + \frac{L_2^2}{4}} - \frac{L_2}{2}'}
  crossover_ratio: {latex: '23'}
  rdot: {latex: 'K (r - \tau_c)'}
  tau_A: {latex: 'M J^{-1} (\ddot x_d + K_D (\dot x_d - J \dot q) + K_P (x_d - f)) + C \dot q + g + \tau_f'}
  tau_B: {latex: 'J_p^T \Lambda (\ddot p_d + K_{Dp} (\dot p_d - J_p \dot q) + K_{Pp} (p_d - f_p) - \dot J_p \dot q + J_p M^{-1} (C \dot q + g + \tau_f)) + (I - J^T \Lambda J M^{-1}) \tau_0'}
  tau_C: {latex: 'K_r r'}
  trans_AB: {latex: '\|r\| \ge r_{mild}'}
  trans_AC: {latex: '\|r\| > r_{severe}'}
  trans_BC: {latex: '\|r\| \geq r_{severe}'}
  trans_BA: {latex: '\|r\| < r_{mild}'}
