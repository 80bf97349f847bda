# LaTeX with the exam's own spellings: \ddot{q}_{1}, g_{0}, \left( \right), \cdot, \, spacing
student: "Jonas Berg"
exam: robotics2-2017-09-21
answers:
  M: {latex: '\begin{pmatrix} I_{1} + I_{2} + m_{2} \, q_{2}^{2} & 0 \\ 0 & m_{2} \end{pmatrix}'}
  c: {latex: '\begin{pmatrix} 2 \, m_{2} \, q_{2} \, \dot{q}_{1} \, \dot{q}_{2} \\ - m_{2} \, q_{2} \, \dot{q}_{1}^{2} \end{pmatrix}'}
  g: {latex: '\begin{pmatrix} m_{2} \, g_{0} \sin \alpha \, q_{2} \cos q_{1} \\ m_{2} \, g_{0} \sin \alpha \, \sin q_{1} \end{pmatrix}'}
  qdd0: {latex: '\begin{pmatrix} \dfrac{\tau - m_2 \cdot g_0 \cdot \sin(\alpha) \cdot q_2 \cdot \cos(q_1)}{I_1 + I_2 + m_2 \cdot q_2^2} \\ \dfrac{F - m_2 \cdot g_0 \cdot \sin(\alpha) \cdot \sin(q_1)}{m_2} \end{pmatrix}'}
  pdd0_norm2: {latex: '\frac{F^2}{m_2^2}\left(1\right) + \frac{\left(q_2 + d_{c2}\right)^2}{\left(I_1 + I_2 + m_2 q_2^2\right)^2} \tau^2'}
  q2_min: {latex: '-d_{c2}'}
  q2_max: {latex: '-\frac{L_2}{2} + \sqrt{\left(\frac{L_2}{2}\right)^2 + \frac{I_1}{m_2} + \frac{L_2^2}{12}}'}
  crossover_ratio: {latex: '\frac{I_1}{I_2} = 23'}
  rdot: {latex: '\dot{r} = K \left(\tau_c - r\right)'}
  tau_A: {latex: '\tau = M J^{-1} \left( \ddot{x}_d + K_D \left( \dot{x}_d - J \dot{q} \right) + K_P \left( x_d - f \right) - \dot{J} \dot{q} \right) + C \dot{q} + g + \tau_f'}
  tau_B: {latex: '\tau = J_p^{T} \Lambda \left( \ddot{p}_d + K_{Dp} \left( \dot{p}_d - J_p \dot{q} \right) + K_{Pp} \left( p_d - f_p \right) - \dot{J}_p \dot{q} + J_p M^{-1} \left( C \dot{q} + g + \tau_f \right) \right) + \left( I - J_p^{T} \Lambda J_p M^{-1} \right) \tau_0'}
  tau_C: {latex: '\tau = g + K_r \, r'}
  trans_AB: {latex: 'r_{mild} \leq \|r\| < r_{severe}'}
  trans_AC: {latex: '\lVert r \rVert \geq r_{severe}'}
  trans_BC: {latex: '\|r\| \geq r_{severe}'}
  trans_BA: {latex: '\|r\| < r_{low}'}
