"""The science of robocheck: one module per named analysis, plus shared kernels.

Nothing in this package prints, writes files, or imports click or jinja2.
"""
