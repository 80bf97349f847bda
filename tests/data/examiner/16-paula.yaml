# LaTeX from a tablet app: \Vert, \left\| \right\|, \mathrm, g(q) and M(q) in the laws
student: "Paula Gómez"
exam: robotics2-2017-09-21
answers:
  M: {latex: 'M(q) = \begin{bmatrix} I_1 + I_2 + m_2 q_2^2 & 0 \\ 0 & m_2 \end{bmatrix}'}
  c: {latex: '\begin{bmatrix} 2 m_2 q_2 \dot{q}_1 \dot{q}_2 \\ -m_2 q_2 \dot{q}_1^2 \end{bmatrix}'}
  g: {latex: 'g(q) = m_2 g_0 \sin(\alpha) \begin{bmatrix} q_2 \cos(q_1) \\ \sin(q_1) \end{bmatrix}'}
  qdd0: {latex: '\begin{bmatrix} \frac{\tau - m_2 g_0 \sin\alpha\, q_2 \cos q_1}{I_1 + I_2 + m_2 q_2^2} \\ \frac{F}{m_2} - g_0 \sin\alpha \sin q_1 \end{bmatrix}'}
  pdd0_norm2: {latex: '\left(\frac{F}{m_2}\right)^2 + \left(\frac{(q_2 + d_{c2}) \tau}{I_1 + I_2 + m_2 q_2^2}\right)^2'}
  q2_min: {latex: 'q_2^* = -d_{c2}'}
  q2_max: {latex: 'q_2^* = \sqrt{\frac{I_1}{m_2} + \frac{L_2^2}{3}} - \frac{L_2}{2}'}
  crossover_ratio: {latex: '\frac{I_1}{I_2} = 23'}
  rdot: {latex: '\dot{r} = K(\tau_c - r)'}
  tau_A: {latex: '\tau = M(q) J^{-1}(q) \left( \ddot{x}_d + K_D(\dot{x}_d - J\dot{q}) + K_P(x_d - f) - \dot{J}\dot{q} \right) + C(q, \dot{q})\dot{q} + g(q) + \tau_f'}
  tau_B: {latex: '\tau = J_p^T \Lambda \left( \ddot{p}_d + K_{Dp}(\dot{p}_d - J_p \dot{q}) + K_{Pp}(p_d - f_p) - \dot{J}_p \dot{q} + J_p M^{-1} (C \dot{q} + g + \tau_f) \right) + (I - J_p^T \Lambda J_p M^{-1}) \tau_0'}
  tau_C: {latex: '\tau = g(q) + K_r r'}
  trans_AB: {latex: 'r_{mild} \leq \Vert r \Vert < r_{severe}'}
  trans_AC: {latex: '\left\| r \right\| \geq r_{severe}'}
  trans_BC: {latex: '\left\| r \right\| \geq r_{severe}'}
  trans_BA: {latex: '\left\| r \right\| < r_{low}'}
