"""The science of robocheck: one subpackage per named analysis, plus shared kernels.

``core`` (result model, parameters, registry, comparator), ``rp`` and
``arm6r`` (the kernels of Exercises 1 and 2), and the analyses
``rp_model``, ``h_extrema``, ``collision_episodes``, all of one shape (see
:mod:`robocheck.analyses.core.registry`).  Nothing in this package prints,
writes files, or imports click or jinja2.
"""
