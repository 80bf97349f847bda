# LaTeX as typed in a notebook, for every key
student: "Bao Nguyen"
exam: robotics2-2017-09-21
answers:
  M: {latex: '\begin{pmatrix} I_1 + I_2 + m_2 q_2^2 & 0 \\ 0 & m_2 \end{pmatrix}'}
  c: {latex: '\begin{bmatrix} 2 m_2 q_2 \dot{q}_1 \dot{q}_2 \\ -m_2 q_2 \dot{q}_1^2 \end{bmatrix}'}
  g: {latex: 'm_2 g_0 \sin\alpha \begin{pmatrix} q_2 \cos q_1 \\ \sin q_1 \end{pmatrix}'}
  qdd0: {latex: '\begin{pmatrix} \frac{\tau - m_2 g_0 \sin(\alpha) q_2 \cos(q_1)}{I_1 + I_2 + m_2 q_2^2} \\ \frac{F}{m_2} - g_0 \sin(\alpha) \sin(q_1) \end{pmatrix}'}
  pdd0_norm2: {latex: '\frac{F^2}{m_2^2} + \frac{\tau^2 (q_2 + d_{c2})^2}{\left(I_1 + I_2 + m_2 q_2^2\right)^2}'}
  q2_min: {latex: '-d_{c2}'}
  q2_max: {latex: '-\frac{L_2}{2} + \sqrt{\frac{L_2^2}{3} + \frac{I_1}{m_2}}'}
  crossover_ratio: {latex: '23'}
  rdot: {latex: 'K (\tau_c - r)'}
  tau_A: {latex: 'M J^{-1} \left(\ddot{x}_d + K_D (\dot{x}_d - J \dot{q}) + K_P (x_d - f) - \dot{J} \dot{q}\right) + C \dot{q} + g + \tau_f'}
  tau_B: {latex: 'J_p^T \Lambda \left(\ddot{p}_d + K_{Dp} (\dot{p}_d - J_p \dot{q}) + K_{Pp} (p_d - f_p) - \dot{J}_p \dot{q} + J_p M^{-1} (C \dot{q} + g + \tau_f)\right) + \left(I - J_p^T \Lambda J_p M^{-1}\right) \tau_0'}
  tau_C: {latex: 'g + K_r r'}
  trans_AB: {latex: 'r_{mild} \le \|r\| < r_{severe}'}
  trans_AC: {latex: '\|r\| \geq r_{severe}'}
  trans_BC: {latex: '\|r\| \ge r_{severe}'}
  trans_BA: {latex: '\|r\| < r_{low}'}
