"""The analysis registry and the run context handed to analyses."""

import time
from concurrent.futures import ThreadPoolExecutor

import pytest

from robocheck.analyses.core import registry
from robocheck.analyses.core.errors import UnknownNameError
from robocheck.analyses.core.registry import RunContext


def slow_square(x):
    time.sleep(0.02 * (5 - x))  # later items finish first
    return x * x


@pytest.mark.parametrize("parallel", [False, True])
def test_map_keeps_order_and_reports_each_item(parallel):
    calls = []
    with ThreadPoolExecutor(5) as pool:
        ctx = RunContext(executor=pool if parallel else None,
                         progress=lambda m, d, t: calls.append((m, d, t)))
        out = ctx.map(slow_square, range(5), labels=[f"n{i}" for i in range(5)])
    assert out == [0, 1, 4, 9, 16]
    assert [d for _, d, _ in calls] == [1, 2, 3, 4, 5]
    assert {t for _, _, t in calls} == {5}
    assert sorted(m for m, _, _ in calls) == [f"n{i}" for i in range(5)]
    if parallel:  # the first to finish is the last submitted
        assert calls[0][0] == "n4"


def test_map_propagates_a_worker_error():
    def boom(x):
        raise ValueError(f"bad {x}")

    with ThreadPoolExecutor(2) as pool:
        with pytest.raises(ValueError, match="bad"):
            RunContext(executor=pool).map(boom, [1, 2, 3])


def test_every_registered_analysis_declares_the_protocol():
    assert registry.available() == list(registry.ANALYSES)
    for name in registry.available():
        module = registry.load(name)
        assert module.NAME == name
        assert module.SUMMARY and "\n" not in module.SUMMARY
        names = [s.name for s in module.PARAMS]
        assert len(names) == len(set(names))
        registry.resolve_params(module)  # the defaults are valid


def test_unknown_analysis_suggests_a_close_name():
    with pytest.raises(UnknownNameError, match="did you mean 'rp-model'"):
        registry.load("rp-modle")


def test_reference_by_name_gives_the_quantities_without_a_report():
    import sympy as sp

    from robocheck.analyses.core.symbols import I1, I2, m2, q2

    rp = registry.reference("rp-model")
    # eq. (3) of the official solution
    assert sp.simplify(rp["M"] - sp.Matrix([[I1 + I2 + m2 * q2**2, 0], [0, m2]])) == sp.zeros(2, 2)
    # by hand: q2_max = L2 when I1/I2 >= m2 L2 (L2 + 2 d_c2) / I2 - 1 = 24 - 1 for the uniform rod
    h = registry.reference("h-extrema", options={"m2": "2", "L2": "0.3"})
    assert h["crossover_ratio_rod"] == 23
    assert h["crossover_ratio_value"] == pytest.approx(23)


def test_reference_refuses_bad_names_and_parameters():
    from robocheck.analyses.core.errors import ParamError

    with pytest.raises(UnknownNameError, match="rp-model"):
        registry.reference("rp-mode")
    with pytest.raises(ParamError, match="m2"):
        registry.reference("h-extrema", options={"m2": "-1"})
