"""Exercise 1 kernels: the planar RP robot (Lagrange and Kane derivations, the Pinocchio
cross-check, h(q2) and its extrema, figures)."""
