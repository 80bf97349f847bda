import numpy as np
import pytest
from hypothesis import given, strategies as st

from robocheck.analyses.arm6r.friction import Friction, NO_FRICTION

speeds = st.lists(st.floats(-20, 20, allow_nan=False), min_size=6, max_size=6)


@given(speeds)
def test_friction_is_dissipative_and_odd(v):
    f = Friction()
    v = np.array(v)
    tau = f.torque(v)
    assert float(v @ tau) >= 0
    np.testing.assert_allclose(f.torque(-v), -tau)
    assert np.all(tau * v >= 0)


def test_friction_limits():
    f = Friction(viscous=(1.0,) * 6, coulomb=(2.0,) * 6, v_smooth=0.01)
    # far above v_smooth: viscous + full Coulomb
    np.testing.assert_allclose(f.torque(np.full(6, 3.0)), 3.0 + 2.0, rtol=1e-12)
    # small speeds: the slope is F_v + F_c / v_s
    np.testing.assert_allclose(f.torque(np.full(6, 1e-7)) / 1e-7, 1.0 + 200.0, rtol=1e-6)
    assert not np.any(NO_FRICTION.torque(np.ones(6)))


def test_friction_rejects_bad_coefficients():
    with pytest.raises(ValueError):
        Friction(viscous=(-1.0,) * 6)
    with pytest.raises(ValueError):
        Friction(coulomb=(1.0,) * 5)
