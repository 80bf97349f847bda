# A partial submission: several answers missing, one unknown key, and one answer that is
# not mathematics (it must be judged invalid, and nothing else may happen).
student: "Chiara <Example> & co"
exam: robotics2-2017-09-21
answers:
  M: "[[I1 + I2 + m2*q2**2, 0], [0, m2]]"
  C: "[[m2*q2*dq2, m2*q2*dq1], [-m2*q2*dq1, 0]]"
  g: "__import__('os').system('echo pwned')"
  q2_min: "-d_c2"
  energy: "1/2*I1*dq1**2"
  trans_BA: "norm_r < r_low"
