"""Grading submitted answers to the exam: reading, safe parsing, judging, verdicts.

- ``keys``: the table of answer keys and their kinds;
- ``submission``: a submission file read safely (``Submission`` or ``Unreadable``);
- ``parse``: submitted text -> sympy objects without evaluating it (the
  Exercise 1 grammar, the shared limits and ``ParseError``, ``parse_answer``);
- ``latex``: LaTeX answers through sympy's Lark parser, then the same whitelist;
- ``laws``: Exercise 2 laws as a typed matrix-expression tree, evaluated with numpy;
- ``conditions``: transition conditions, evaluated on arrays of ||r|| and judged on a grid;
- ``verdict``: ``Verdict`` and ``AnswerJudgement``;
- ``sandbox``: a judge run in a worker process under a hard time limit;
- ``exercise1``: Exercise 1 answers judged entry by entry through the comparator;
- ``exercise2``: Exercise 2 laws judged at seeded random states of the 6R arm;
- ``rubric``: points per key and partial-credit rules, read from YAML;
- ``grade``: ``grade_submission``, ``grade_batch`` -> ``GradedSubmission``,
  ``ClassResult`` (the JSON of a batch), ``answer_keys``.
"""
