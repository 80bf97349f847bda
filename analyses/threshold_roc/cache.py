"""Finished chunks of a campaign kept on disk, so an interrupted campaign resumes.

A chunk's records are stored under a key made of everything that decides
them: the scenarios (each with its noise seed), the chunk's settings and the
code version (a hash of the simulator's and the campaign's source files and
the NumPy and Pinocchio versions).  A file is NumPy ``.npz`` read with
``allow_pickle=False``: plain arrays only, never pickled objects, and it is
checked (its key, the run names, shapes and dtypes) before use; a file that
fails any check -- truncated, corrupt, hostile, from other code -- is ignored
and its chunk recomputed.  Writes go to a temporary file then
:func:`os.replace`, so a campaign killed mid-write leaves no half file.

>>> import tempfile
>>> from robocheck.analyses.threshold_roc.runs import Chunk, RunRecord
>>> from robocheck.analyses.threshold_roc.scenarios import draw_campaign
>>> c = Chunk(tuple(draw_campaign(1, 3)[:2]), 1000.0, 1, True)
>>> recs = [RunRecord(s.name, np.arange(3.0), np.ones(3), 2.0) for s in c.scenarios]
>>> store = ChunkCache(tempfile.mkdtemp())
>>> store.load(c) is None
True
>>> store.save(c, recs)
>>> [r.peak_force for r in store.load(c)]
[2.0, 2.0]
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import astuple
from pathlib import Path

import numpy as np

from robocheck.analyses.core.errors import InputError
from robocheck.analyses.threshold_roc.runs import RunRecord

#: the packages whose source decides a run's trace
_CODE = ("robocheck.analyses.arm6r", "robocheck.analyses.threshold_roc")
_VERSION: list = []


def code_version() -> str:
    """A hash of the source files of :data:`_CODE` and the NumPy and Pinocchio versions."""
    if not _VERSION:
        import importlib

        h = hashlib.sha256()
        for name in _CODE:
            folder = Path(importlib.import_module(name).__file__).parent
            for f in sorted(folder.glob("*.py")):
                h.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
        try:
            import pinocchio

            pin = pinocchio.__version__
        except Exception:  # pragma: no cover - pinocchio is a dependency
            pin = "?"
        h.update(f"numpy {np.__version__} pinocchio {pin}".encode())
        _VERSION.append(h.hexdigest()[:16])
    return _VERSION[0]


def chunk_key(chunk) -> str:
    """The hash of a chunk: its scenarios (with their seeds), settings and the code version."""
    doc = {"scenarios": [astuple(s) for s in chunk.scenarios],
           "seeds": [s.seed for s in chunk.scenarios],
           "settings": [float(chunk.control_rate), int(chunk.stride), bool(chunk.batch)],
           "code": code_version()}
    text = json.dumps(doc, sort_keys=True, default=repr, allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


class ChunkCache:
    """The chunks of the campaign in folder ``root`` (created if missing)."""

    def __init__(self, root):
        self.root = Path(root) / "threshold-roc"
        try:
            self.root.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"cache folder {root}: cannot be created ({exc.strerror or exc})") from None
        if not os.access(self.root, os.W_OK):
            raise InputError(f"cache folder {root}: not writable")

    def path(self, chunk) -> Path:
        return self._path(chunk_key(chunk))

    def _path(self, key: str) -> Path:
        return self.root / f"{key}.npz"

    def load(self, chunk) -> list | None:
        """The chunk's records, or None when absent or not exactly a valid file of it."""
        key = chunk_key(chunk)
        path = self._path(key)
        if not path.is_file():
            return None
        try:
            with np.load(path, allow_pickle=False) as z:
                return _records(z, key, [s.name for s in chunk.scenarios])
        except Exception:  # corrupt, truncated, hostile: recompute
            return None

    def save(self, chunk, records) -> None:
        """Store the chunk's records (atomically; a failed write is only a lost cache entry)."""
        key = chunk_key(chunk)
        arrays = _arrays(key, records)
        # named before it exists, so that an interruption at any point can remove it
        tmp = self.root / f"{key}.{os.getpid()}.part"
        try:
            with open(tmp, "wb") as f:
                np.savez(f, **arrays)
            os.replace(tmp, self._path(key))
        except BaseException as exc:  # an interruption (Ctrl-C, SIGTERM) too: no .part left
            try:
                os.unlink(tmp)
            except OSError:
                pass
            if not isinstance(exc, OSError):
                raise


def _arrays(key: str, records) -> dict:
    return {"key": np.array(key), "names": np.array([r.name for r in records], dtype=str),
            "errors": np.array([r.error for r in records], dtype=str),
            "lengths": np.array([len(r.t) for r in records], dtype=np.int64),
            "t": np.concatenate([np.asarray(r.t, float) for r in records] + [np.zeros(0)]),
            "norm_r": np.concatenate([np.asarray(r.norm_r, float) for r in records] + [np.zeros(0)]),
            "peak_force": np.array([r.peak_force for r in records], dtype=float),
            "contact_end": np.array([r.contact_end for r in records], dtype=float),
            "stayed_in_a": np.array([r.stayed_in_a for r in records], dtype=bool)}


def _records(z, key: str, names: list) -> list | None:
    """The records of an opened file, after every check; None if one fails."""
    n = len(names)
    if str(z["key"][()]) != key or [str(x) for x in z["names"]] != names:
        return None
    lengths, t, y = z["lengths"], z["t"], z["norm_r"]
    if lengths.dtype != np.int64 or lengths.shape != (n,) or np.any(lengths < 0):
        return None
    if t.dtype != np.float64 or y.dtype != np.float64 or t.shape != y.shape or t.ndim != 1 \
            or int(lengths.sum()) != len(t):
        return None
    cols = [z[k] for k in ("errors", "peak_force", "contact_end", "stayed_in_a")]
    if any(c.shape != (n,) for c in cols) or cols[0].dtype.kind != "U" or \
            cols[1].dtype != np.float64 or cols[2].dtype != np.float64 or cols[3].dtype != bool:
        return None
    edges = np.concatenate([[0], np.cumsum(lengths)])
    return [RunRecord(names[i], t[edges[i]:edges[i + 1]].copy(), y[edges[i]:edges[i + 1]].copy(),
                      float(cols[1][i]), float(cols[2][i]), bool(cols[3][i]), str(cols[0][i]))
            for i in range(n)]
