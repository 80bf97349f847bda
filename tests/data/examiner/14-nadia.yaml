# half the exam left blank, the rest right
student: "Nadia Karim"
exam: robotics2-2017-09-21
answers:
  M: "[[I1 + I2 + m2*q2**2, 0], [0, m2]]"
  c: "[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]"
  g: "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]"
  qdd0: "[(tau - m2*g0*sin(alpha)*q2*cos(q1))/(I1 + I2 + m2*q2**2), (F - m2*g0*sin(alpha)*sin(q1))/m2]"
  trans_AB: "r_mild <= norm_r < r_severe"
  trans_AC: "norm_r >= r_severe"
  trans_BC: "norm_r >= r_severe"
  trans_BA: "norm_r < r_low"
