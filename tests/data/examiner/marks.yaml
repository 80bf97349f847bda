# The examiner's marks (points per answer key, the pack's rubric: 25 in all), written
# before the files were graded. See README.md for the reasons of the partial marks.
# An answer to C (the factorisation) is marked under c.
01-anna.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
02-bao.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
03-carla.yaml:
  {M: 1.5, c: 1, g: 0.5, qdd0: 0.5, pdd0_norm2: 0, q2_min: 0, q2_max: 0, crossover_ratio: 0, rdot: 0.5, tau_A: 1, tau_B: 0, tau_C: 0.5, trans_AB: 0.5, trans_AC: 0.5, trans_BC: 1, trans_BA: 0}
04-dmitri.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
05-elif.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 1.5, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
06-farid.yaml:
  {M: 1, c: 1, g: 0, qdd0: 1, pdd0_norm2: 0, q2_min: 1, q2_max: 0, crossover_ratio: 1, rdot: 0.5, tau_A: 1, tau_B: 1.5, tau_C: 0.5, trans_AB: 0.5, trans_AC: 0.5, trans_BC: 1, trans_BA: 1}
07-greta.yaml:
  {M: 0, c: 0, g: 2, qdd0: 0, pdd0_norm2: 0, q2_min: 1, q2_max: 0, crossover_ratio: 1, rdot: 1, tau_A: 0, tau_B: 0, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 0}
08-hiro.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
09-ines.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 0.5, trans_AC: 1, trans_BC: 0.5, trans_BA: 0.5}
10-jonas.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
11-kofi.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
12-lena.yaml:
  {M: 1.5, c: 1, g: 0, qdd0: 0, pdd0_norm2: 0, q2_min: 0, q2_max: 0, crossover_ratio: 0, rdot: 0, tau_A: 0, tau_B: 0, tau_C: 0, trans_AB: 0, trans_AC: 0, trans_BC: 0, trans_BA: 0}
13-marco.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
14-nadia.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 0, q2_min: 0, q2_max: 0, crossover_ratio: 0, rdot: 0, tau_A: 0, tau_B: 0, tau_C: 0, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
# second batch, written and committed before it was graded
15-omar.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
16-paula.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
17-quentin.yaml:
  {M: 2, c: 2, g: 0, qdd0: 2, pdd0_norm2: 0, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 0, tau_B: 1.5, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
18-rui.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
19-sara.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
20-tomas.yaml:
  {M: 2, c: 0, g: 1, qdd0: 1, pdd0_norm2: 0, q2_min: 0, q2_max: 0, crossover_ratio: 0, rdot: 0, tau_A: 2, tau_B: 0, tau_C: 1, trans_AB: 0.5, trans_AC: 1, trans_BC: 1, trans_BA: 1}
# third batch, written and committed before it was graded; no engineer saw it before
21-uma.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
22-viktor.yaml:
  {M: 1.5, c: 2, g: 2, qdd0: 1, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 0.5, trans_AC: 1, trans_BC: 1, trans_BA: 1}
23-wen.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 1, tau_A: 2, tau_B: 3, tau_C: 1, trans_AB: 1, trans_AC: 1, trans_BC: 1, trans_BA: 1}
24-xenia.yaml:
  {M: 2, c: 2, g: 2, qdd0: 2, pdd0_norm2: 2, q2_min: 1, q2_max: 2, crossover_ratio: 1, rdot: 0.5, tau_A: 0, tau_B: 3, tau_C: 0, trans_AB: 0, trans_AC: 1, trans_BC: 0, trans_BA: 1}
