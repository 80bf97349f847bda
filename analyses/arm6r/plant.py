"""The true robot of a simulation: its model, true friction and contact sites.

Pinocchio's split, Model (fixed) against Data (the workspace an algorithm
fills), carried one level up: a :class:`Plant` is built once for a robot, a
true friction law and the contact sites an episode uses, and is never
mutated afterwards -- an episode gets its own workspace
(:meth:`Plant.workspace`) and its own contact state (:meth:`Plant.contacts`:
the wall of a spring contact is placed there, not in the model).  The
robot's own model is copied, never modified.

Each contact site is an operational frame of the plant's model (added at
construction): ``computeFrameJacobian`` then gives ``J_c`` in one pass over
the support, which a placement-based Jacobian would not reproduce to the bit.

Examples
--------
>>> from robocheck.analyses.arm6r.robot import load_robot
>>> robot = load_robot()
>>> plant = Plant(robot, sites=[("tool0", (0.0, 0.0, 0.0))])
>>> plant.model.nframes == robot.model.nframes + 1, plant.frame_of("tool0", (0.0, 0.0, 0.0)) > 0
(True, True)
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from scipy.linalg.blas import daxpy

from robocheck.analyses.arm6r.contact import Contact
from robocheck.analyses.arm6r.friction import Friction, net_torque
from robocheck.analyses.arm6r.robot import frame_id


class Plant:
    """A robot with its true friction and contact-site frames (read-only once built).

    Parameters
    ----------
    robot : Robot
        The arm (its model is copied).
    friction : Friction
        The true joint friction.
    sites : iterable of (link, point)
        Contact points, ``point`` (3,) [m] in the frame of ``link``.
    """

    def __init__(self, robot, friction: Friction | None = None, sites=()):
        self.robot = robot
        self.friction = friction if friction is not None else Friction()
        model = pin.Model(robot.model)
        self._frames: dict = {}
        for link, point in sites:
            key = (link, tuple(float(x) for x in point))
            if key in self._frames:
                continue
            body = frame_id(model, link)
            parent = model.frames[body]
            placement = parent.placement * pin.SE3(np.eye(3), np.asarray(key[1], float))
            self._frames[key] = model.addFrame(pin.Frame(
                f"contact:{len(self._frames)}:{link}", parent.parentJoint, body, placement,
                pin.FrameType.OP_FRAME))
        self.model = model

    @classmethod
    def for_episode(cls, robot, episode) -> "Plant":
        """The plant of an :class:`.episodes.Episode`: its friction and contact sites."""
        return cls(robot, episode.friction, [(c.link, c.point) for c in episode.contacts])

    def frame_of(self, link: str, point) -> int:
        """The frame id of a contact site; ``ValueError`` if the plant lacks it."""
        key = (link, tuple(float(x) for x in point))
        if key not in self._frames:
            raise ValueError(f"the plant has no contact site {key} (build it with Plant.for_episode)")
        return self._frames[key]

    def workspace(self):
        """A fresh Pinocchio ``Data`` for this plant's model (one per episode)."""
        return self.model.createData()

    def contacts(self, specs) -> list[Contact]:
        """Per-episode contact state for :class:`.episodes.ContactSpec` s at this plant's sites."""
        return [Contact(c, self.frame_of(c.link, c.point)) for c in specs]

    def integrator(self, data, contacts, dt: float):
        """The plant over one control period (see :func:`plant_rk4`), in workspace ``data``."""
        fv, fc, inv_vs = self.friction.vectors()
        return plant_rk4(self.model, data, fv, fc, inv_vs, contacts, dt)


def plant_rk4(model, data, fv, fc, inv_vs, contacts, dt: float):
    """The true plant over one control period, as ``rk4(t, q, v, tau, nsub, tc0=None)``.

    ``M qdd + C qd + g = tau - tau_f(qd) + sum J_c^T F`` with ``tau`` [N m],
    shape (6,), held over ``[t, t + dt]``, integrated by ``nsub`` classical
    RK4 steps on ``(q, qdot)`` (Pinocchio's ABA for ``qdd``); returns the new
    ``(q, qdot)``.  ``tc0`` is the contact torque at ``(t, q)`` if already
    known (``False``: none acts), which saves one Jacobian per period.

    ``fv``, ``fc``, ``inv_vs`` (6,) [N m s/rad], [N m], [s/rad] are the true
    friction's :meth:`.friction.Friction.vectors`: its torque is inlined
    here (a test holds ``rk4.accel`` equal to ABA with ``Friction.torque``).
    Written for speed -- the accelerations are evaluated four times per RK4
    step, and each NumPy call on a 6-vector (~0.3 us) costs more than its
    arithmetic:

    * only the contacts whose window meets the period are tested at each
      stage (most periods have none);
    * every ``y + c x`` of the stages is one BLAS ``daxpy`` call (``axpy(x,
      y, nv, c)`` overwrites and returns ``y``, hence the copies) instead of
      two NumPy operations: half the time, the same values up to rounding;
    * the q update is written ``q + h v + h^2/6 (a1 + a2 + a3)``, the same
      scheme as ``q + h/6 (v1 + 2 v2 + 2 v3 + v4)`` in fewer operations.
    """
    nv = model.nv
    aba, axpy = pin.aba, daxpy

    def accel(t, q, v, tau, acting, tc):
        """``qdd`` at ``(t, q, v)``; ``tc`` the known contact torque, or None: sum ``acting``."""
        tt = net_torque(tau, fv, fc, inv_vs, v)
        if tc is None:
            for c in acting:
                if c.start < t < c.t_end:  # c.may_act(t)
                    tt += c.torque(model, data, t, q)[0]
        elif tc is not False:
            tt += tc
        return aba(model, data, q, v, tt)

    def rk4(t, q, v, tau, nsub, tc0=None):
        h = dt / nsub
        h2, h6, hh6 = h / 2, h / 6, h * h / 6
        # stage times stay within [t, t + dt]: a margin of dt either side is safe
        acting = [c for c in contacts if c.start < t + 2 * dt and c.t_end > t - dt] if contacts else ()
        for s_ in range(nsub):
            ts = t + s_ * h
            a1 = accel(ts, q, v, tau, acting, tc0 if s_ == 0 else None)
            v2 = axpy(a1, v.copy(), nv, h2)  # v + h/2 a1
            a2 = accel(ts + h2, axpy(v, q.copy(), nv, h2), v2, tau, acting, None)  # q + h/2 v
            v3 = axpy(a2, v.copy(), nv, h2)  # v + h/2 a2
            a3 = accel(ts + h2, axpy(v2, q.copy(), nv, h2), v3, tau, acting, None)  # q + h/2 v2
            v4 = axpy(a3, v.copy(), nv, h)  # v + h a3
            a4 = accel(ts + h, axpy(v3, q.copy(), nv, h), v4, tau, acting, None)  # q + h v3
            # q + h v + h^2/6 (a1 + a2 + a3);  v + h/6 ((a1 + a4) + 2 (a2 + a3))
            q = axpy(a1 + a2 + a3, axpy(v, q.copy(), nv, h), nv, hh6)
            v = axpy(axpy(a2 + a3, a1 + a4, nv, 2.0), v.copy(), nv, h6)
        return q, v

    rk4.accel = accel
    return rk4
