"""Grading submitted answers to the exam: reading, safe parsing, judging, verdicts.

``submission`` reads a submission file, ``keys`` is the table of answer keys,
``parse`` (with ``latex``, ``laws``) turns submitted text into objects
without evaluating it, ``conditions`` judges the transition conditions,
``verdict`` is the model of a judged answer and ``sandbox`` runs a judge in a
worker process under a hard time limit.
"""
