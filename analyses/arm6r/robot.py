"""The 6R arm: loading a URDF with Pinocchio, and its rigid-body quantities.

The robot description (:class:`Robot`: a Pinocchio ``Model``, the file it came
from, the end-effector frame) is kept apart from any simulation state.  The
kernels are named after the quantity they return and compute everything
they need from their arguments (no hidden call order):

* :func:`inertia_matrix` ``M(q)`` (``crba``, symmetrised),
* :func:`coriolis_matrix` ``C(q, qdot)`` (``computeCoriolisMatrix``, the
  factorisation with ``Mdot - 2C`` skew-symmetric, which eq. (9) needs),
* :func:`gravity_torques` ``g(q)`` (``computeGeneralizedGravity``),
* :func:`forward_dynamics` ``qddot`` (``aba``).

Examples
--------
>>> robot = load_robot()
>>> robot.model.nq, robot.ee_frame
(6, 'tool0')
>>> wrist_is_spherical(robot)
True
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from robocheck.analyses.core.data import builtin_path, display_path
from robocheck.analyses.core.errors import InputError

#: the built-in arm shipped with robocheck
DEFAULT_URDF = builtin_path("robots", "lwr6r.urdf")
DEFAULT_EE_FRAME = "tool0"
#: a nominal configuration of the built-in arm (elbow and wrist bent, ZYX
#: pitch q2 + q3 + q5 = 0.7 rad, far from every singularity)
HOME = (0.0, 0.5, 1.2, 0.0, -1.0, 0.0)


@dataclass
class Robot:
    """A 6-DOF serial arm: Pinocchio model plus the end-effector frame."""

    model: object
    path: str
    ee_frame: str
    ee_id: int
    #: names of the links (BODY frames) a contact may be applied to
    links: tuple[str, ...] = field(default_factory=tuple)
    #: which joints are continuous in the URDF (revolute without limits here)
    continuous: tuple[bool, ...] = (False,) * 6
    #: the URDF file, absolute (what a worker process loads again)
    urdf: str = ""
    #: the joints locked out of the URDF's model (``pin.buildReducedModel``), ``(name,
    #: value)`` pairs [rad or m], in the order given: part of the robot's identity
    locked: tuple = ()
    #: the unit of each locked joint's value (``rad`` or ``m``), parallel to ``locked``
    locked_units: tuple = ()

    def new_data(self):
        """A fresh Pinocchio ``Data`` workspace for this model."""
        return self.model.createData()


@contextlib.contextmanager
def _native_stderr_silenced():
    """Send what C++ code writes to file descriptor 2 to /dev/null meanwhile.

    Our own message says what is wrong in one line; the parser's multi-line
    diagnostics would break that promise.
    """
    sys.stderr.flush()
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


#: the robot of a run that names none: robocheck's own arm
DEFAULT_ROBOT = "lwr6r"
#: the arms robocheck knows by name: the built-in one, and URDFs shipped by the
#: ``example-robot-data`` package (PyPI), each with its default end-effector frame
BUILTIN_ROBOTS = {
    "lwr6r": ("robocheck", "lwr6r.urdf", "tool0"),
    "ur3": ("example-robot-data", "ur_description/urdf/ur3_robot.urdf", "tool0"),
    "ur5": ("example-robot-data", "ur_description/urdf/ur5_robot.urdf", "tool0"),
    "ur10": ("example-robot-data", "ur_description/urdf/ur10_robot.urdf", "tool0"),
    "jaco": ("example-robot-data", "kinova_description/robots/kinova.urdf", "j2s6s200_end_effector"),
}
_ERD_ROOT = "cmeel.prefix/share/example-robot-data/robots"


def robot_file(name_or_path: str | Path | None) -> tuple[Path, str, str]:
    """``(URDF path, default end-effector frame, name)`` of a robot named in
    :data:`BUILTIN_ROBOTS` or given by path (frame ``tool0``, name the file's stem).

    >>> path, frame, name = robot_file("lwr6r")
    >>> path.name, frame, name
    ('lwr6r.urdf', 'tool0', 'lwr6r')
    """
    text = str(name_or_path) if name_or_path else DEFAULT_ROBOT
    if text in BUILTIN_ROBOTS:
        source, rel, frame = BUILTIN_ROBOTS[text]
        if source == "robocheck":
            return builtin_path("robots", rel), frame, text
        import importlib.metadata as md

        try:
            path = Path(str(md.distribution(source).locate_file(f"{_ERD_ROOT}/{rel}")))
        except md.PackageNotFoundError:
            raise InputError(f"robot {text!r} needs the package {source} "
                             f"(pip install {source})") from None
        return path, frame, text
    p = Path(text)
    if not p.suffix and not p.exists():
        raise InputError(f"robot {text[:60]!r}: neither a URDF file nor a known robot "
                         f"(known: {', '.join(BUILTIN_ROBOTS)})")
    return p, DEFAULT_EE_FRAME, p.stem


def load_robot(path: str | Path | None = None, ee_frame: str | None = None,
               lock_joints=None, lock_source: str = "") -> Robot:
    """Load a 6-DOF serial arm from a URDF file (or a robot's name) and check it.

    Parameters
    ----------
    path : str or Path, optional
        URDF file, or a name of :data:`BUILTIN_ROBOTS`; the built-in
        ``examples/robots/lwr6r.urdf`` when empty.
    ee_frame : str, optional
        Name of the end-effector frame (default: the named robot's, else ``tool0``).
    lock_joints : str, mapping or sequence of (name, value), optional
        Joints to lock before the arm is checked (a gripper's): ``"NAME[=VALUE],..."``
        (:func:`parse_lock_joints`), ``{name: value or None}`` or pairs; see
        :func:`locked_model`.  ``lock_source`` names where they were given, for messages
        (default ``FILE: lock_joints``).

    Continuous joints (Pinocchio's unbounded revolute joints, ``(cos, sin)`` in
    ``q``) are replaced by revolute joints about the same axis without position
    limits (:func:`angle_model`): everything downstream works in angles.

    Raises
    ------
    InputError
        One line naming the file and what is wrong: unreadable or malformed
        URDF, a bad lock, not 6 one-DOF joints in a serial chain (naming the
        joints that look like a gripper's, to lock), a link without positive
        mass and positive-definite inertia, no frame of that name, a frame
        that not every joint moves, or a frame on a gripper's jaw.
    """
    p, where, urdf_model, ee = _read_urdf(path, ee_frame)
    mimic = mimic_joints(p)
    locked, units = (), ()
    if lock_joints:
        urdf_model, locked, units = locked_model(urdf_model, lock_joints, where,
                                                 lock_source or f"{where}: lock_joints")
    _check_chain(urdf_model, where, ee, mimic)
    model, continuous = angle_model(urdf_model)
    _check_inertias(model, where)
    if not model.existFrame(ee):
        bodies = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
        raise InputError(f"{where}: no frame {ee[:60]!r} (links: {', '.join(bodies)})")
    fid = frame_id(model, ee)
    last = model.frames[fid].parentJoint
    if last != model.njoints - 1:
        moved = {0: "no joint", 1: "joint 1"}.get(last, f"joints 1..{last}")
        tail = model.names[model.njoints - 1]
        hint = (f"; {tail} moves a gripper (its name says so), so the arm has "
                f"{model.njoints - 2} joints and Exercise 2's arm has 6"
                if looks_like_gripper(tail) or tail in mimic else "")
        raise InputError(f"{where}: frame {ee!r} is moved by {moved} only, not by all 6: the "
                         f"end-effector frame must sit after the last joint ({tail}){hint}")
    links = tuple(f.name for f in model.frames if f.type == pin.FrameType.BODY)
    return Robot(model=model, path=where, ee_frame=ee, ee_id=fid, links=links,
                 continuous=tuple(continuous), urdf=str(p.resolve()), locked=locked,
                 locked_units=units)


def _read_urdf(path, ee_frame):
    """``(file, where, Pinocchio model, end-effector frame)`` of a robot's URDF as
    written (no joint locked, nothing checked), or one line saying why not."""
    p, default_frame, name = robot_file(path)
    ee = ee_frame or default_frame
    where = display_path(p)
    if str(path) in BUILTIN_ROBOTS and BUILTIN_ROBOTS[name][0] != "robocheck":
        where = f"{BUILTIN_ROBOTS[name][0]}/{BUILTIN_ROBOTS[name][1]}"  # not the site-packages path
    if not p.is_file():
        raise InputError(f"{where}: robot file not found")
    if p.stat().st_size > 10_000_000:
        raise InputError(f"{where}: robot file larger than 10 MB")
    try:
        with _native_stderr_silenced():  # urdfdom prints parse errors on fd 2
            urdf_model = pin.buildModelFromUrdf(str(p))
    except Exception as exc:  # Pinocchio raises ValueError/RuntimeError with long text
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "unreadable"
        raise InputError(f"{where}: not a readable URDF robot ({first[:120]})") from None
    return p, where, urdf_model, ee


# ---------------------------------------------------------------------------
# grippers: told apart from the arm, and locked


#: words of a joint's name that say it moves a gripper, not the arm
GRIPPER_WORDS = ("gripper", "grip", "finger", "fingers", "fingertip", "jaw", "jaws", "hand",
                 "knuckle", "claw", "thumb")


def looks_like_gripper(name: str) -> bool:
    """Whether a joint's name says it moves a gripper: one of its words (split at
    non-letters and at lower-to-upper case changes) is in :data:`GRIPPER_WORDS`.

    >>> [looks_like_gripper(n) for n in ("jointGripper", "panda_finger_joint1", "gripper",
    ...                                  "wrist_3_joint", "arm_left_7_joint", "handle_joint")]
    [True, True, True, False, False, False]
    """
    words = re.findall(r"[A-Z]?[a-z]+|[A-Z]+(?![a-z])", str(name))
    return any(w.lower() in GRIPPER_WORDS for w in words)


def mimic_joints(path) -> frozenset:
    """The names of the URDF's joints that carry a ``<mimic>`` element (they follow
    another joint: a gripper's linkage), empty if the file cannot be read as XML.

    The file has been parsed by urdfdom already and is at most 10 MB; expat (2.4 or
    later) refuses entity-expansion bombs and reads no external entity.
    """
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(str(path)).getroot()
    except (ET.ParseError, OSError, ValueError):
        return frozenset()
    return frozenset(j.get("name", "") for j in root.iter("joint") if j.find("mimic") is not None)


def _ancestors(model, joint: int) -> set:
    """``joint`` and the joints it hangs from (not the universe)."""
    out = set()
    while joint > 0:
        out.add(joint)
        joint = int(model.parents[joint])
    return out


def gripper_joints(model, ee_frame: str | None = None, mimic=frozenset()) -> dict:
    """``{joint name: why}`` of the joints of ``model`` that look like a gripper's, in the
    model's order: a joint that moves no frame the end-effector frame depends on (not
    the frame's parent joint nor one it hangs from; only when the frame exists and is
    moved by some joint), a joint whose name says gripper, finger, jaw, hand ...
    (:func:`looks_like_gripper`), or one the URDF marks as mimic (``mimic``: names).
    """
    ancestors = None
    if ee_frame and model.existFrame(ee_frame):
        parent = model.frames[frame_id(model, ee_frame)].parentJoint
        if parent > 0:
            ancestors = _ancestors(model, parent)
    out = {}
    for i in range(1, model.njoints):
        name, why = model.names[i], []
        if ancestors is not None and i not in ancestors:
            why.append(f"it moves no frame {ee_frame} depends on")
        if looks_like_gripper(name):
            why.append("its name says so")
        if name in mimic:
            why.append("the URDF marks it as mimic")
        if why:
            out[name] = ", ".join(why)
    return out


def proposed_locks(path=None, ee_frame: str | None = None) -> dict:
    """``{joint name: why}``: the joints to lock so that the URDF's arm is a 6-DOF one --
    its gripper's (:func:`gripper_joints`), when exactly 6 one-DOF joints remain -- else
    ``{}`` (nothing to propose: a 6-DOF arm already, a redundant arm, too few joints).
    What ``robocheck robot-profile`` proposes; InputError if the file is unreadable."""
    p, _, model, ee = _read_urdf(path, ee_frame)
    grip = gripper_joints(model, ee, mimic_joints(p))
    arm = [i for i in range(1, model.njoints) if model.names[i] not in grip]
    if not grip or len(arm) != 6 or any(model.joints[i].nv != 1 for i in range(1, model.njoints)):
        return {}
    return grip


def parse_lock_joints(text: str, where: str = "lock_joints") -> tuple:
    """``"NAME[=VALUE],..."`` as ``((name, value text or None), ...)``; ``InputError`` on
    an empty name.  The values are read by :func:`locked_model` (the safe number reader).

    >>> parse_lock_joints("jointGripper, finger = pi/4")
    (('jointGripper', None), ('finger', 'pi/4'))
    """
    out = []
    parts = str(text).split(",")
    for part in parts:
        name, eq, value = part.partition("=")
        name = name.strip()
        if not name:
            if len(parts) == 1 and not eq:
                continue  # the empty text: nothing locked
            raise InputError(f"{where}: a joint name is missing in {_shown(text)} "
                             "(expected NAME[=VALUE],...)")
        out.append((name, value.strip() if eq else None))
    return tuple(out)


def _shown(text, n: int = 60) -> str:
    text = str(text)
    return repr(text if len(text) <= n else text[:n] + "...")


def lock_items(lock_joints, where: str = "lock_joints") -> tuple:
    """``((name, raw value or None), ...)`` of a lock specification: the text
    ``NAME[=VALUE],...``, a mapping ``{name: value or None}``, or pairs."""
    if lock_joints is None:
        return ()
    if isinstance(lock_joints, str):
        return parse_lock_joints(lock_joints, where)
    if isinstance(lock_joints, dict):
        items = tuple(lock_joints.items())
    else:
        items = tuple(tuple(x) for x in lock_joints)
    for item in items:
        if len(item) != 2 or not isinstance(item[0], str) or not item[0].strip():
            raise InputError(f"{where}: expected joint names, each with a value or nothing "
                             "(a mapping NAME: VALUE or null)")
    return tuple((name.strip(), value) for name, value in items)


def lock_default(lower: float, upper: float) -> float:
    """The value a joint is locked at when none is given: 0 if it lies within the joint's
    limits, else the middle of its range.

    >>> lock_default(-1.5707, 0.0), lock_default(0.2, 0.6)
    (0.0, 0.4)
    """
    if lower <= 0.0 <= upper:
        return 0.0
    return round(0.5 * (lower + upper), 12)


def locked_model(model, lock_joints, where: str, source: str = ""):
    """``(reduced model, locked, units)``: ``model`` with the named joints locked at their
    values (``pin.buildReducedModel``: the locked joints' bodies are merged into the link
    they hang from, their frames kept), ``locked`` the ``(name, value)`` pairs and
    ``units`` their units (``rad``, ``m``).

    A value is read by the safe number reader (:func:`~analyses.core.params.to_real`:
    numbers and arithmetic of numbers and pi), must lie within the joint's URDF limits
    (a continuous joint: any angle) and defaults to :func:`lock_default`.  An unknown
    joint, a joint locked twice, a joint of more than one degree of freedom, a value that
    is not a number or out of range: ``InputError``, one line naming the joint.
    """
    from robocheck.analyses.core.params import to_real

    source = source or f"{where}: lock_joints"
    items = lock_items(lock_joints, source)
    inwhere = "" if source.startswith(where) else f" in {where}"
    q = pin.neutral(model)
    ids, locked, units, seen = [], [], [], set()
    for name, raw in items:
        shown = _shown(name, 40)
        if name == "universe" or not model.existJointName(name):
            names = ", ".join(model.names[1:])
            raise InputError(f"{source}: {shown}: no such joint{inwhere} (joints: {names[:300]})")
        if name in seen:
            raise InputError(f"{source}: {shown} is locked twice")
        seen.add(name)
        i = model.getJointId(name)
        joint = model.joints[i]
        kind = joint_kind(joint)
        if joint.nv != 1 or kind not in ("revolute", "prismatic"):
            raise InputError(f"{source}: {shown} is a {kind} joint of {joint.nv} degrees of "
                             "freedom: only a revolute or prismatic joint can be locked")
        unit = "m" if kind == "prismatic" else "rad"
        continuous = joint.nq == 2
        lo, hi = ((-np.inf, np.inf) if continuous else
                  (float(model.lowerPositionLimit[joint.idx_q]),
                   float(model.upperPositionLimit[joint.idx_q])))
        if raw is None:
            value = lock_default(lo, hi) if np.isfinite(lo + hi) else 0.0
        else:
            try:
                value = to_real(raw)
            except ValueError as exc:
                raise InputError(f"{source}: {shown}: {exc}") from None
        if not lo <= value <= hi:
            raise InputError(f"{source}: {shown} = {value:.6g} {unit} is outside the joint's "
                             f"limits [{lo:.6g}, {hi:.6g}] {unit}{inwhere}")
        if continuous:
            q[joint.idx_q:joint.idx_q + 2] = (np.cos(value), np.sin(value))
        else:
            q[joint.idx_q] = value
        ids.append(i)
        locked.append((name, float(value) + 0.0))
        units.append(unit)
    if not ids:
        return model, (), ()
    try:
        reduced = pin.buildReducedModel(model, sorted(ids), q)
    except (ValueError, RuntimeError) as exc:  # e.g. a link and a joint of one name
        first = (str(exc).strip().splitlines() or ["refused"])[0]
        raise InputError(f"{source}: Pinocchio cannot lock {_names([n for n, _ in locked])} in "
                         f"this model ({first[:120]})") from None
    return reduced, tuple(locked), tuple(units)


def locked_text(robot) -> str:
    """The locked joints and their values, for the report: ``"jointGripper = 0 rad"``."""
    units = robot.locked_units or ("rad",) * len(robot.locked)
    return ", ".join(f"{name} = {value:.4g} {unit}"
                     for (name, value), unit in zip(robot.locked, units))


#: which of several frames of one name :func:`frame_id` takes: a link first
_FRAME_PREFERENCE = ("BODY", "FIXED_JOINT", "OP_FRAME", "JOINT", "SENSOR")


def frame_id(model, name: str) -> int:
    """The id of the frame called ``name``.  A URDF names its links and its joints apart,
    and Pinocchio makes a frame of each, so a link and a joint may share a name
    (``model.getFrameId`` then raises "Several frames match"): the link's frame is the
    one meant, then a fixed joint's, an operational frame's, a joint's.  ValueError if
    no frame has the name.

    >>> m = pin.Model(); j = m.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "tip")
    >>> _ = m.addFrame(pin.Frame("tip", j, 0, pin.SE3.Identity(), pin.FrameType.JOINT))
    >>> _ = m.addFrame(pin.Frame("tip", j, 0, pin.SE3.Identity(), pin.FrameType.BODY))
    >>> m.frames[frame_id(m, "tip")].type == pin.FrameType.BODY
    True
    """
    ids = [i for i, f in enumerate(model.frames) if f.name == name]
    if not ids:
        raise ValueError(f"no frame {name!r}")
    rank = {getattr(pin.FrameType, t): k for k, t in enumerate(_FRAME_PREFERENCE)}
    return min(ids, key=lambda i: (rank.get(model.frames[i].type, len(rank)), i))


def joint_kind(joint) -> str:
    """``"revolute"`` (about a principal or any axis, bounded or not), ``"prismatic"``, or
    Pinocchio's name of the joint type.

    >>> joint_kind(pin.JointModelRZ()), joint_kind(pin.JointModelPX())
    ('revolute', 'prismatic')
    """
    name = joint.shortname()
    if name.startswith(("JointModelR", "JointModelRevolute")):
        return "revolute"
    if name.startswith(("JointModelP", "JointModelPrismatic")) and "Planar" not in name:
        return "prismatic"
    return name.removeprefix("JointModel")


def chain_text(model) -> str:
    """The arm's chain as the model has it, for the report: ``"6 revolute joints (joint_1,
    ..., joint_6) in a serial chain"``."""
    kinds = [joint_kind(model.joints[i]) for i in range(1, model.njoints)]
    counts = {k: kinds.count(k) for k in dict.fromkeys(kinds)}
    what = " and ".join(f"{n} {k} joint{'s' * (n != 1)}" for k, n in counts.items())
    return f"{what} ({', '.join(model.names[1:])}) in a serial chain"


def _names(names) -> str:
    """``a``, ``a and b``, ``a, b and c`` (each name cut to 60 characters)."""
    names = [str(n)[:60] for n in names]
    if not names:
        return "none"
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def _check_chain(model, where: str, ee_frame: str | None = None, mimic=frozenset()) -> None:
    """6 revolute joints in a serial chain, or one line saying what the model is instead.

    Too many joints: the joints that look like a gripper's (:func:`gripper_joints`) are
    named, with the flag that locks them, or the arm's own joints are counted (a
    redundant arm stays refused).  An end-effector frame that a gripper's joint moves
    (a jaw) is refused: a gripper's jaw is not an arm joint.
    """
    n = model.njoints - 1
    if model.nv != 6 or n != 6:
        raise InputError(_count_message(model, where, ee_frame, mimic))
    for i in range(1, model.njoints):
        if model.parents[i] != i - 1:
            raise InputError(f"{where}: not a serial chain: joint {model.names[i]} hangs from "
                             f"{model.names[model.parents[i]]}, not {model.names[i - 1]}")
        if model.joints[i].nv != 1:
            raise InputError(f"{where}: joint {model.names[i]} is not a 1-DOF joint")
        kind = joint_kind(model.joints[i])
        if kind != "revolute":
            raise InputError(f"{where}: joint {model.names[i]} is {kind}: Exercise 2's arm is 6R "
                             "(six revolute joints), and its analyses (the task Jacobian, the "
                             "joint-space reflex of law (13), the profiles) assume revolute joints")
    if ee_frame and model.existFrame(ee_frame):
        chain = sorted(_ancestors(model, model.frames[frame_id(model, ee_frame)].parentJoint))
        jaw = [i for i in chain if looks_like_gripper(model.names[i]) or model.names[i] in mimic]
        if jaw:
            g = jaw[0]
            arm = int(model.parents[g])
            instead = (f"use a frame of the arm instead, e.g. {link_of_joint(model, arm)!r} "
                       f"(the link of {model.names[arm]})" if arm > 0 else "use a frame of the arm")
            raise InputError(f"{where}: frame {ee_frame!r} is moved by {model.names[g]}, a "
                             f"gripper's joint: a gripper's jaw is not an arm joint; {instead}, "
                             f"and the arm then has {arm} joint{'s' * (arm != 1)} "
                             "(Exercise 2's arm has 6)")


def _count_message(model, where, ee_frame, mimic) -> str:
    """Why a model with other than 6 one-DOF joints is not the exam's arm, and the way
    forward: the gripper's joints to lock, or the count of the arm's own joints."""
    n = model.njoints - 1
    head = f"{where}: not a 6-DOF arm: {n} actuated joint{'s' * (n != 1)}"
    generic = f"{head} ({model.nv} degrees of freedom); robocheck needs 6 one-DOF joints"
    grip = gripper_joints(model, ee_frame, mimic)
    arm = [model.names[i] for i in range(1, model.njoints) if model.names[i] not in grip]
    flag = f"--lock-joints {','.join(grip)}"
    they = "it" if len(grip) == 1 else "them"
    moves = f"{_names(grip)} {'moves' if len(grip) == 1 else 'move'} a gripper, not the arm"
    if grip and len(arm) == 6:
        return f"{head}; {moves}: lock {they} with {flag} (or lock_joints: in the robot profile)"
    if len(arm) > 6:
        known = model.existFrame(ee_frame) if ee_frame else False
        why = ("" if grip or known else
               f" (none looks like a gripper's by its name or a mimic tag, and no frame "
               f"{str(ee_frame)[:60]!r} tells which ones move the end effector)")
        count = f"all {n} arm joints" if len(arm) == n else f"{len(arm)} arm joints"
        out = (f"{head}, {count} (a redundant arm){why}: Exercise 2's arm has 6; "
               "locking an arm joint changes the arm")
        return out + (f"; {moves}: lock {they} besides ({flag})" if grip else "")
    if grip:
        return (f"{head}, {len(arm)} of them the arm's ({_names(arm) if arm else 'none'}) and "
                f"{_names(grip)} a gripper's: Exercise 2's arm has 6 joints")
    return generic


def link_of_joint(model, i: int) -> str:
    """The name of the link (first BODY frame) that joint ``i`` (1..6) moves."""
    for f in model.frames:
        if f.type == pin.FrameType.BODY and f.parentJoint == i:
            return f.name
    return model.names[i]


def _check_inertias(model, where: str) -> None:
    """Every moving body has a positive mass and a positive-definite rotational inertia."""
    for i in range(1, model.njoints):
        I = model.inertias[i]
        link = link_of_joint(model, i)
        if not I.mass > 0:
            raise InputError(f"{where}: link {link} (moved by joint {model.names[i]}) has mass "
                             f"{I.mass:g} kg (missing <inertial> data?); the dynamics need a "
                             "positive mass and inertia on every moving link")
        eig = np.linalg.eigvalsh(I.inertia)
        if not eig[0] > 0:
            raise InputError(f"{where}: link {link} (moved by joint {model.names[i]}) has an "
                             f"inertia that is not positive definite (eigenvalues "
                             f"{', '.join(f'{e:.3g}' for e in eig)} kg m^2)")


_UNBOUNDED = {"JointModelRUBX": "JointModelRX", "JointModelRUBY": "JointModelRY",
              "JointModelRUBZ": "JointModelRZ"}


def angle_model(model):
    """``(model, continuous)``: ``model`` with every continuous joint replaced by a
    revolute joint about the same axis (angle in ``q``, no position limits, ``inf``).

    Pinocchio gives a continuous joint two configuration entries ``(cos, sin)``
    (``nq != nv``); the same joint as a revolute one has the same kinematics and
    dynamics with the angle itself in ``q`` (a test compares the two through
    ``pin.integrate`` from the neutral configuration).  ``continuous`` (6,) marks
    the replaced joints.  A model without continuous joints is returned as is.
    """
    kinds = [model.joints[i].shortname() for i in range(1, model.njoints)]
    continuous = [k in _UNBOUNDED or k == "JointModelRevoluteUnboundedUnaligned" for k in kinds]
    if not any(continuous):
        return model, continuous
    out = pin.Model()
    out.name, out.gravity = model.name, model.gravity
    lower, upper = [], []
    for i in range(1, model.njoints):
        j, kind = model.joints[i], kinds[i - 1]
        if kind in _UNBOUNDED:
            jm = getattr(pin, _UNBOUNDED[kind])()
        elif kind == "JointModelRevoluteUnboundedUnaligned":
            jm = pin.JointModelRevoluteUnaligned(j.extract().axis)
        else:
            jm = j
        out.addJoint(int(model.parents[i]), jm, model.jointPlacements[i], model.names[i])
        out.inertias[i] = model.inertias[i]
        iq = model.idx_qs[i]
        lower.append(-np.inf if continuous[i - 1] else model.lowerPositionLimit[iq])
        upper.append(np.inf if continuous[i - 1] else model.upperPositionLimit[iq])
    for f in list(model.frames)[1:]:
        out.addFrame(pin.Frame(f), False)  # the inertias are copied above
    out.lowerPositionLimit, out.upperPositionLimit = np.array(lower), np.array(upper)
    for name in ("effortLimit", "velocityLimit", "armature", "friction", "damping"):
        setattr(out, name, getattr(model, name).copy())
    return out, continuous


def scaled_model(model, mass_scale: float):
    """A copy of ``model`` with every link's mass and rotational inertia scaled.

    >>> m = scaled_model(load_robot().model, 2.0)
    >>> round(m.inertias[1].mass / load_robot().model.inertias[1].mass, 12)
    2.0
    """
    m = pin.Model(model)
    if mass_scale != 1.0:
        for i in range(1, m.njoints):
            I = m.inertias[i]
            m.inertias[i] = pin.Inertia(I.mass * mass_scale, I.lever.copy(), I.inertia * mass_scale)
    return m


# ---------------------------------------------------------------------------
# rigid-body quantities (each computes what it needs)


def inertia_matrix(robot: Robot, data, q) -> np.ndarray:
    """The 6x6 joint-space inertia matrix ``M(q)`` [kg m^2], symmetric."""
    M = pin.crba(robot.model, data, np.asarray(q, dtype=float))
    return symmetrised(M)


def symmetrised(M: np.ndarray) -> np.ndarray:
    """Fill the strictly lower triangle of the square ``M`` from the upper one (in place).

    ``crba`` fills only the upper triangle (Pinocchio 4's Python binding
    already copies it down; this keeps the guarantee whatever the version).
    Copying through precomputed flat indices of a C-contiguous ``M`` costs
    about 0.4 us on a 6x6, a third of 2-D fancy indexing, far less than
    ``np.triu``; it runs every control period.

    >>> symmetrised(np.array([[1.0, 2.0], [0.0, 3.0]])).tolist()
    [[1.0, 2.0], [2.0, 3.0]]
    """
    n = M.shape[0]
    lower, upper = _triangle_indices(n)
    if M.flags.c_contiguous:
        flat = M.reshape(-1)  # a view, so the assignment writes into M
        flat[lower] = flat[upper]
    else:
        il = np.tril_indices(n, -1)
        M[il] = M.T[il]
    return M


def crba_fills_both_triangles(model) -> bool:
    """Whether this Pinocchio's Python ``crba`` returns ``M`` already symmetric.

    A property of the binding, not of the robot: checked once per process at
    a generic configuration of ``model`` (an upper-triangle-only result is not
    symmetric there).  The simulator then skips :func:`symmetrised`, an
    identity on a symmetric matrix, in its loop.
    """
    if not _CRBA_FULL:
        q = np.random.default_rng(0).uniform(-2.0, 2.0, model.nq)
        M = pin.crba(model, model.createData(), q)
        _CRBA_FULL.append(bool(np.array_equal(M, M.T) and np.count_nonzero(np.tril(M, -1))))
    return _CRBA_FULL[0]


_CRBA_FULL: list = []
_TRIANGLES: dict = {}


def _triangle_indices(n: int):
    """Flat indices of the strictly lower triangle of an ``n x n`` C-ordered
    matrix and of the mirrored upper entries (cached per ``n``)."""
    if n not in _TRIANGLES:
        i, j = np.tril_indices(n, -1)
        _TRIANGLES[n] = (i * n + j, j * n + i)
    return _TRIANGLES[n]


def coriolis_matrix(robot: Robot, data, q, qdot) -> np.ndarray:
    """``C(q, qdot)`` [N m s] with ``Mdot - 2C`` skew-symmetric (Christoffel)."""
    return pin.computeCoriolisMatrix(robot.model, data, np.asarray(q, float),
                                     np.asarray(qdot, float)).copy()


def gravity_torques(robot: Robot, data, q) -> np.ndarray:
    """``g(q)`` [N m], the gradient of the potential energy."""
    return pin.computeGeneralizedGravity(robot.model, data, np.asarray(q, float)).copy()


def forward_dynamics(robot: Robot, data, q, qdot, tau) -> np.ndarray:
    """Joint accelerations [rad/s^2] from ``M qddot + C qdot + g = tau`` (ABA)."""
    return pin.aba(robot.model, data, np.asarray(q, float), np.asarray(qdot, float),
                   np.asarray(tau, float)).copy()


# ---------------------------------------------------------------------------
# structure


def joint_axes(robot: Robot, q) -> list[tuple[np.ndarray, np.ndarray]]:
    """World (point, unit direction) of each joint axis at configuration ``q``."""
    model, data = robot.model, robot.new_data()
    pin.forwardKinematics(model, data, np.asarray(q, float))
    axes = []
    for i in range(1, model.njoints):
        M = data.oMi[i]
        # the motion subspace of a 1-DOF revolute joint, in the joint frame
        S = model.joints[i].shortname()
        if S.endswith("RX"):
            local = np.array([1.0, 0, 0])
        elif S.endswith("RY"):
            local = np.array([0, 1.0, 0])
        elif S.endswith("RZ"):
            local = np.array([0, 0, 1.0])
        else:  # unaligned revolute or other: read the axis from the Jacobian
            J = pin.computeJointJacobian(model, data, np.asarray(q, float), i)
            local = M.rotation.T @ J[3:, i - 1]
            n = np.linalg.norm(local)
            local = local / n if n > 0 else local
        axes.append((M.translation.copy(), M.rotation @ local))
    return axes


def wrist_is_spherical(robot: Robot, q=None, tol: float = 1e-9) -> bool:
    """Whether the axes of joints 4, 5, 6 meet at one point.

    The common point is the least-squares closest point to the three lines;
    the wrist is spherical when its distance to each line is below ``tol``
    [m] and the axes are not all parallel.

    >>> wrist_is_spherical(load_robot(), q=HOME)
    True
    """
    return wrist_centre_distance(robot, q) < tol


def wrist_centre_distance(robot: Robot, q=None) -> float:
    """Largest distance [m] of the best common point from the axes 4, 5, 6."""
    q = np.asarray(HOME if q is None else q, float)
    axes = joint_axes(robot, q)[3:6]
    A = np.zeros((3, 3))
    b = np.zeros(3)
    dirs = []
    for point, d in axes:
        if not np.any(d):  # prismatic-like axis: not a wrist
            return float("inf")
        P = np.eye(3) - np.outer(d, d)
        A += P
        b += P @ point
        dirs.append(d)
    if np.linalg.matrix_rank(np.array(dirs), tol=1e-9) < 2:
        return float("inf")
    c = np.linalg.solve(A, b)
    return float(max(np.linalg.norm((np.eye(3) - np.outer(d, d)) @ (c - p)) for p, d in axes))
