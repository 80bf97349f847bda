# LaTeX with bold vectors and arrays, a few slips
student: "Viktor Horvat"
exam: robotics2-2017-09-21
answers:
  M: {latex: '\mathbf{M}(\mathbf{q}) = \left(\begin{array}{cc} I_1 + I_2 + m_2 q_2 & 0 \\ 0 & m_2 \end{array}\right)'}
  c: {latex: '\mathbf{c} = \begin{pmatrix} 2 m_2 q_2 \dot{q}_1 \dot{q}_2 \\ -m_2 q_2 \dot{q}_1^2 \end{pmatrix}'}
  g: {latex: '\mathbf{g} = \begin{pmatrix} m_2 g_0 \sin\alpha \cdot q_2 \cos q_1 \\ m_2 g_0 \sin\alpha \cdot \sin q_1 \end{pmatrix}'}
  qdd0: {latex: '\begin{pmatrix} \frac{\tau - m_2 g_0 \sin\alpha \, q_2 \cos q_1}{I_1 + I_2 + m_2 q_2^2} \\ \frac{F - m_2 g_0 \sin q_1}{m_2} \end{pmatrix}'}
  pdd0_norm2: {latex: '\frac{F^2}{m_2^2} + \frac{\tau^2 \cdot (q_2 + d_{c2})^2}{(I_1 + I_2 + m_2 q_2^2)^2}'}
  q2_min: {latex: '-d_{c2}'}
  q2_max: {latex: '\frac{-L_2 + \sqrt{\frac{4 L_2^2}{3} + \frac{4 I_1}{m_2}}}{2}'}
  crossover_ratio: {latex: '23'}
  rdot: {latex: '\dot{\mathbf{r}} = K(\boldsymbol{\tau}_c - \mathbf{r})'}
  tau_A: {latex: 'M J^{-1} (\ddot{x}_d + K_D (\dot{x}_d - J \dot{q}) + K_P (x_d - f) - \dot{J} \dot{q}) + C \dot{q} + g + \tau_f'}
  tau_B: {latex: 'J_p^T \Lambda (\ddot{p}_d + K_{Dp} (\dot{p}_d - J_p \dot{q}) + K_{Pp} (p_d - f_p) - \dot{J}_p \dot{q} + J_p M^{-1} (C \dot{q} + g + \tau_f)) + (I - J_p^T \Lambda J_p M^{-1}) \tau_0'}
  tau_C: {latex: 'g + K_r r - D \dot{q}'}
  trans_AB: {latex: 'r_{mild} \le \|r\| \le r_{severe}'}
  trans_AC: {latex: '\|r\| \ge r_{severe}'}
  trans_BC: {latex: '\|r\| \ge r_{severe}'}
  trans_BA: {latex: '\|r\| < r_{low}'}
