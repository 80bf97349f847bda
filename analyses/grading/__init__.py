"""Grading submitted answers to the exam: reading, safe parsing, judging, verdicts.

- ``keys``: the table of answer keys and their kinds;
- ``submission``: a submission file read safely (``Submission`` or ``Unreadable``);
- ``parse``: submitted text -> sympy objects without evaluating it (the
  Exercise 1 grammar, the shared limits and ``ParseError``, ``parse_answer``);
- ``normalise``: the one typing rule applied to every answer before it is parsed (the
  unicode table, a leading ``NAME =`` of the asked quantity, norms, ``not`` before a
  comparison, products written side by side);
- ``latex``: LaTeX answers on every key: a tokenizer and translator into the key's
  text syntax, then the same parsers and whitelists;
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
