# The exam pack of Robotics II, 21 September 2017: every fact of this exam, once.
#
# The questions are quoted from the exam's text, kept beside this file as exam.txt (the
# exam and its official solution as given, ../shared/seed/robotics2-exam-2017-09-21.txt);
# a test holds every quoted text to it, and it to the seed where that is at hand.  A question names the answer keys it asks
# for (what a submission answers, what robocheck grade judges) and the analyses whose
# reports answer it; every answer key is asked for by exactly one question.
id: robotics2-2017-09-21
title: Robotics II, 21 September 2017
course: Robotics II
date: 2017-09-21
source: exam.txt
# the points of each answer key and the partial-credit rules (robocheck grade's default)
rubric: rubric.yaml
# Exercise 1's parameter defaults and comparison domain
exercise1: exercise1.yaml
# the method of Exercise 2 (residual, laws, transition rules, the episodes' setting)
method: method.yaml
duration: '[150 minutes; open books]'

exercises:
  - number: 1
    title: A planar RP robot
    statement: |
      Consider the RP planar robot in Fig. 1, with the coordinates $\mathbf{q} = (q_1, q_2)$, the kinematic parameter L_2 , and the dynamic parameters d_{c2} , m_2 , I_1 and I_2 defined therein.
    figure: 'Figure 1: A RP planar robot with the relevant variables and parameters.'
    questions:
      - id: "1.1"
        text: |
          Provide the symbolic expression of the inertia matrix M(q), of the Coriolis and centrifugal vector $c(q, \dot{q})$, and of the gravity vector g(q) when the plane (x_0, y_0) is inclined with respect to the horizontal plane by an angle $\alpha \in [0, \pi/2]$ around the x_0 axis.
        keys: [M, c, C, g]
        answered_by: [rp-model]
      - id: "1.2"
        text: |
          Determine the symbolic expression of $\ddot{q}_0 \in \mathbb{R}^2$, the joint acceleration when the robot starts from rest and the two actuators apply a torque τ and a force F as command inputs.
        keys: [qdd0]
        answered_by: [rp-model]
      - id: "1.3"
        text: |
          Next, assume that
           - i) $\alpha = 0$ and the robot is at rest;
           - ii) the second link is a uniform thin rod with mass m_2 and inertia $I_2 = (m_2 L_2^2)/12$;
           - iii) the torque and the force provided by the motors are bounded: $|\tau| \leq T_{max}$, $|F| \leq F_{max}$;
           - iv) the prismatic joint has a limited symmetric range, with $q_2 \in [-L_2, L_2]$.

          In these conditions:
        questions:
          - id: "1.3.a"
            text: |
              Provide the expression of the squared norm $\|\ddot{\boldsymbol{p}}_0\|^2$, where $\ddot{\boldsymbol{p}}_0 \in \mathbb{R}^2$ is the end-effector acceleration when the robot starts from rest. Verify that this quantity is a function of \boldsymbol{q} and sketch graphically this dependence.
            keys: [pdd0_norm2]
            answered_by: [rp-model]
          - id: "1.3.b"
            text: |
              Analyze at least qualitatively how the configurations q_{min}^* and q_{max}^* that provide, respectively, the minimum and maximum of $\|\ddot{p}_0\|^2$ change, when the inertia I_1 of the first link is either much larger or much smaller than I_2 (by 1-2 orders of magnitude).
            keys: [q2_min, q2_max, crossover_ratio]
            answered_by: [h-extrema]
  - number: 2
    title: Collision-aware control of a 6R arm
    statement: |
      A lightweight 6R robot with a spherical wrist operates in a working environment where a human is occasionally present. During normal operation, the robot task is to track accurately a desired smooth trajectory $p_d(t)$ for the end-effector position $p = f_p(q) \in \mathbb{R}^3$ and an associated desired trajectory $\phi_d(t)$ for a minimal representation of the end-effector orientation $\phi = f_{\phi}(q) \in \mathbb{R}^3$. Assume that:

      • The complete dynamic model of the robot in free motion is perfectly known, and is described (with the usual notations) by the following equations

      $$M(q)\ddot{q} + C(q,\dot{q})\dot{q} + g(q) = \tau - \tau_f(\dot{q}), \tag{1}$$

      where the friction term τ_f denotes a dissipative action at the joints.

      • The direct kinematic functions f_p and f_{ϕ} are known, as well as the 6×6 analytic Jacobian associated to the end-effector task

      $$J(q) = \begin{pmatrix} \frac{\partial f_p(q)}{\partial q} \\ \frac{\partial f_{\phi}(q)}{\partial q} \end{pmatrix} = \begin{pmatrix} J_p(q) \\ J_{\phi}(q) \end{pmatrix}, \tag{2}$$

      where the two matrices J_p and J_{ϕ} have dimension 3×6 , and matrix J is nonsingular in the region of interest.

      • The robot is equipped only with encoders at the joints, and the environment is *not* monitored by any external sensor.


      Figure 2: A state diagram of robot control operation in collision-aware tasks.
    questions:
      - id: "2"
        text: |
          With reference to the state diagram in Fig. 2, the following collision-aware behavior for safe Human-Robot Interaction (HRI) should be realized through a suitable set of robot control laws and conditions for the transitions:

          - During normal operation (state A in the diagram), if a mild contact occurs and is detected, the robot keeps the three-dimensional position task but relaxes the orientation task, trying to accommodate in this way a reflex reaction to the contact (state B).
          - Instead, when a severe collision occurs during normal operation, the robot abandons the task completely by bouncing away from the collision area (state C) ad then stops.
          - While in state B, the robot may either switch back to normal operation when the contact is no longer present, or abandon also the orientation task and switch to state C in case the interaction forces will increase further.

          Specify the control laws and the transition conditions to be used in the state diagram of Fig. 2.
        keys: [rdot, tau_A, tau_B, tau_C, trans_AB, trans_AC, trans_BC, trans_BA]
        answered_by: [collision-episodes, threshold-roc]

# The official solution's statements, as printed, in the safe expression syntax of the
# answers (never evaluated as Python): id (rp-model: the claim that checks it; h-extrema
# names its own), source (where it is printed: the claims name it so), question (which it
# answers) and expr.  eq-4-underbrace is a pair: the factor under the brace and its label.  Eq. (6) is garbled in the text and
# (7) is printed over the joint accelerations, so rp-model composes both from (5).
statements:
  - {id: T, source: "text before eq. (3)", question: "1.1",
     expr: "I1*dq1**2/2 + (I2 + m2*q2**2)*dq1**2/2 + m2*dq2**2/2"}
  - {id: eq-3, source: "eq. (3)", question: "1.1", expr: "[[I1 + I2 + m2*q2**2, 0], [0, m2]]"}
  - {id: c, source: "text after eq. (3)", question: "1.1",
     expr: "[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]"}
  - {id: U2, source: "text before eq. (4)", question: "1.1", expr: "m2*g0*sin(alpha)*q2*sin(q1)"}
  - {id: eq-4-underbrace, source: "underbrace before eq. (4)",
     question: "1.1", expr: "[g0*sin(alpha), q2*sin(q1)]"}
  - {id: eq-4, source: "eq. (4)", question: "1.1", expr: "m2*g0*sin(alpha)*[q2*cos(q1), sin(q1)]"}
  - {id: eq-5, source: "eq. (5)", question: "1.2",
     expr: "[(tau - m2*g0*sin(alpha)*q2*cos(q1))/(I1 + I2 + m2*q2**2), (F - m2*g0*sin(alpha)*sin(q1))/m2]"}
  - {id: p, source: "text before eq. (6)", question: "1.3.a",
     expr: "(q2 + d_c2)*[cos(q1), sin(q1)]"}
  - {id: pdot, source: "text before eq. (6)", question: "1.3.a",
     expr: "dq2*[cos(q1), sin(q1)] + (q2 + d_c2)*dq1*[-sin(q1), cos(q1)]"}
  - {id: eq-8, source: "eq. (8)", question: "1.3.a",
     expr: "F**2/m2**2 + (q2 + d_c2)**2/(I1 + I2 + m2*q2**2)**2*tau**2"}
  - {id: eq-8-addends, source: "text after eq. (8)", question: "1.3.a",
     expr: "[F/m2, (q2 + d_c2)*tau/(I1 + I2 + m2*q2**2)]"}
  - {id: q2-min, source: "text after eq. (8)", question: "1.3.a", expr: "-d_c2"}
  - {id: h-general, source: "h(q2) after eq. (8), first form", question: "1.3.b",
     expr: "((q2 + d_c2)/(I1 + I2 + m2*q2**2))**2"}
  - {id: h-rod, source: "h(q2) after eq. (8), for the uniform rod", question: "1.3.b",
     expr: "((q2 + L2/2)/(I1 + m2*(L2**2/12 + q2**2)))**2"}
  - {id: dh-line1, source: "dh/dq2 = 0, first line", question: "1.3.b",
     expr: "2*((q2 + L2/2)/(I1 + m2*(L2**2/12 + q2**2)))*(I1 + m2*(L2**2/12 + q2**2) - 2*m2*q2*(q2 + L2/2))/(I1 + m2*(L2**2/12 + q2**2))**2"}
  - {id: dh-line2, source: "dh/dq2 = 0, second line", question: "1.3.b",
     expr: "(q2 + L2/2)*(m2*q2**2 + m2*L2*q2 - (I1 + m2*L2**2/12))/(I1 + m2*(L2**2/12 + q2**2))**3"}
  - {id: q2max-formula, source: "q2,max* after dh/dq2 = 0", question: "1.3.b",
     expr: "-L2/2 + sqrt((L2/2)**2 + I1/m2 + L2**2/12)"}

# What a submission answers: name, kind (how the answer is written and judged:
# expression, vector, matrix, law, condition), names (what an answer may call the
# quantity in a leading "NAME = ...", text or LaTeX, compared after
# robocheck.analyses.grading.normalise.canonical_name; the first is the one messages
# suggest), shape (rows, columns) of an Exercise 1 answer, and its meaning.
answer_keys:
  - {name: M, kind: matrix, names: [M, "M(q)"], shape: [2, 2], meaning: "inertia matrix M(q)"}
  - {name: c, kind: vector, names: [c, "c(q, dq)"], shape: [2, 1], meaning: "Coriolis and centrifugal vector c(q, dq)"}
  - {name: C, kind: matrix, names: [C, "C(q, dq)"], shape: [2, 2], meaning: "a factorisation C(q, dq) with C dq = c"}
  - {name: g, kind: vector, names: [g, "g(q)"], shape: [2, 1], meaning: "gravity vector g(q) on the plane tilted by alpha"}
  - {name: qdd0, kind: vector, names: [qdd0, ddq, qdd, "ddq(0)", ddq_0, qdd_0, "\\ddot{q}_0", "\\ddot{q}(0)"], shape: [2, 1], meaning: "joint acceleration from rest"}
  - {name: pdd0_norm2, kind: expression, names: [pdd0_norm2, "||ddp_0||^2", "||pdd0||^2", "||ddp||^2", "||ddp(0)||^2", "\\|\\ddot{p}_0\\|^2"], meaning: "||pdd0||^2 from rest for alpha = 0"}
  - {name: q2_min, kind: expression, names: [q2_min, q2, q2min, q_min, "q_{2,min}^*", "q_2^*"], meaning: "minimiser q2* of ||pdd0||^2"}
  - {name: q2_max, kind: expression, names: [q2_max, q2, q2max, q_max, "q_{2,max}^*", "q_2^*"], meaning: "maximiser q2* of h(q2) for the uniform rod"}
  - {name: crossover_ratio, kind: expression, names: [I1/I2, crossover_ratio, "\\frac{I_1}{I_2}"], meaning: "I1/I2 at which the maximum reaches q2 = L2"}
  - {name: rdot, kind: law, names: [rdot, dr, r_dot, "dr/dt", "\\dot{r}"], meaning: "residual dynamics (10)"}
  - {name: tau_A, kind: law, names: [tau_A, tau], meaning: "control law of state A (11)"}
  - {name: tau_B, kind: law, names: [tau_B, tau], meaning: "control law of state B (12)"}
  - {name: tau_C, kind: law, names: [tau_C, tau], meaning: "control law of state C (13)"}
  - {name: trans_AB, kind: condition, names: [trans_AB], meaning: "transition A -> B"}
  - {name: trans_AC, kind: condition, names: [trans_AC], meaning: "transition A -> C"}
  - {name: trans_BC, kind: condition, names: [trans_BC], meaning: "transition B -> C"}
  - {name: trans_BA, kind: condition, names: [trans_BA], meaning: "transition B -> A"}
