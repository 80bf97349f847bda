"""Shared machinery of every analysis: the result model, parameters, the registry,
errors, the exam's symbols and the expression comparator."""
