"""Grading submitted answers to the exam: reading, safe parsing, judging, verdicts.

- ``keys``: the table of answer keys and their kinds;
- ``submission``: a submission file read safely (``Submission`` or ``Unreadable``);
- ``parse``: submitted text -> sympy objects without evaluating it (the
  Exercise 1 grammar, the shared limits and ``ParseError``, ``parse_answer``);
- ``latex``: LaTeX answers through sympy's Lark parser, then the same whitelist;
- ``laws``: Exercise 2 laws as a typed matrix-expression tree, evaluated with numpy;
- ``conditions``: transition conditions, evaluated on arrays of ||r|| and judged on a grid;
- ``verdict``: ``Verdict`` and ``AnswerJudgement``;
- ``sandbox``: a judge run in a worker process under a hard time limit.
"""
