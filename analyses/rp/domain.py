"""The domain over which Exercise 1's expressions are compared: the exam pack's.

The ranges of the exam's symbols for :func:`analyses.core.compare.equivalent` are
declared in the pack (``exercise1.yaml``: :func:`robocheck.analyses.exams.exercise1.domain`):
for the built-in exam the stroke ``q2 in [-L2, L2]``, the end effector on the link
``d_c2 in [0, L2]``, the tilt ``alpha in [0, pi/2]``, masses, lengths and inertias
positive (log-uniform over the decades around the exam's example, m2 = 1 kg, L2 =
0.5 m), the same spans as the Pinocchio cross-check draws.

>>> from robocheck.analyses.core.compare import equivalent
>>> from robocheck.analyses.core.symbols import q2, d_c2
>>> equivalent(abs(q2 + d_c2), q2 + d_c2, exam_domain()).equivalent
False
"""


def exam_domain():
    """The comparison domain of the exam pack in use."""
    from robocheck.analyses.exams.exercise1 import domain

    return domain()


def __getattr__(name):
    if name == "EXAM_DOMAIN":  # the pack in use's, when asked for (tests, examples)
        return exam_domain()
    raise AttributeError(name)
