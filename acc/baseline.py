"""The strain-node baseline the paper compares ACC with (section 3.5).

Two readings of "strain-node based" electrode placement:

``"rotation"``
    Maximise the rotation difference ``max_t |psi(x2, t) - psi(x1, t)|`` (the
    integral of the curvature over the electrode) without dividing by the length.
    For mode 1 this is full coverage; for mode 3 with ``x2 = L`` it is
    ``x1 = 0.4965 L``, the second strain node (paper section 3.5).
``"node"``
    Let the electrode end on strain nodes, so that no node lies inside it. The nodes
    of a field are the curvature zeros of its dominant shape: the first proper
    orthogonal mode (left singular vector) of ``Q`` about its time mean. For a
    single-mode field they are that mode's strain nodes (paper Table 2).
"""

from __future__ import annotations

import numpy as np
from scipy.sparse.linalg import eigsh

from ._checks import as_field, as_positive, as_stations
from .criterion import _offset_for_length
from .stations import rows_at, station_offsets

__all__ = ["dominant_shape", "strain_nodes", "strain_node_range"]


def dominant_shape(x, Q) -> np.ndarray:
    """First proper orthogonal mode of the field about its time mean.

    Parameters
    ----------
    x : (nx,) array, m
    Q : (nx, nt) array, rad

    Returns
    -------
    (nx,) array
        Unit-norm rotation shape, sign fixed so that its largest entry is positive.
    """
    x = as_stations(x)
    Q = as_field(Q, x.size)
    centred = Q - Q.mean(axis=1, keepdims=True)
    if not np.any(centred):
        raise ValueError("Q: the field does not change in time, so it has no dominant shape")
    # the first left singular vector from the leading eigenvector of the smaller Gram
    # matrix, (nx, nx) or (nt, nt), by Lanczos iteration (a full SVD or eigh costs
    # far more, and slows down badly on the tiny eigenvalues of a low-rank field)
    wide = centred.shape[0] <= centred.shape[1]
    gram = centred @ centred.T if wide else centred.T @ centred
    if gram.shape[0] > 16:
        vec = eigsh(gram, k=1, which="LA", v0=np.ones(gram.shape[0]))[1][:, 0]
    else:
        vec = np.linalg.eigh(gram)[1][:, -1]
    u = vec if wide else centred @ vec
    u = u / np.linalg.norm(u)
    return u if u[np.argmax(np.abs(u))] > 0 else -u


def strain_nodes(x, Q, *, exclude: float = 0.02) -> np.ndarray:
    """Strain nodes of a field: zeros of the curvature of its dominant shape.

    Parameters
    ----------
    x : (nx,) array, m
    Q : (nx, nt) array, rad
    exclude : float
        Zeros within ``exclude`` times the station span of either end are dropped:
        the curvature of a cantilever vanishes at its free end by the boundary
        condition, which is not a strain node.

    Returns
    -------
    (m,) array, m
        Node positions, increasing, linear interpolation between stations.
    """
    x = as_stations(x)
    shape = dominant_shape(x, Q)
    kappa = np.gradient(shape, x)
    k = np.flatnonzero(np.sign(kappa[:-1]) * np.sign(kappa[1:]) < 0)
    nodes = x[k] - kappa[k] * (x[k + 1] - x[k]) / (kappa[k + 1] - kappa[k])
    margin = exclude * (x[-1] - x[0])
    return nodes[(nodes > x[0] + margin) & (nodes < x[-1] - margin)]


def _max_rotation_difference(Q: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    return np.max(np.abs(Q[j] - Q[i]), axis=1)


def _rotation_range(x, Q, x2, length, min_length) -> tuple[float, float]:
    if x2 is not None:
        cand = np.flatnonzero(x < x2)
        q2 = rows_at(x, Q, [x2])[0]
        score = np.max(np.abs(q2[None, :] - Q[cand]), axis=1)
        return float(x[cand[int(np.argmax(score))]]), float(x2)
    if length is not None:
        i, j = _offset_for_length(x, length)
        if i.size == 0:
            raise ValueError(f"length: no two stations are {length!r} m apart")
        k = int(np.argmax(_max_rotation_difference(Q, i, j)))
        return float(x[i[k]]), float(x[j[k]])
    best, pair = -1.0, None
    for d in station_offsets(x.size):
        ok = np.flatnonzero(x[d:] - x[:-d] >= min_length * (1.0 - 1e-12))
        if ok.size == 0:
            continue
        score = _max_rotation_difference(Q, ok, ok + d)
        k = int(np.argmax(score))
        if score[k] > best:
            best, pair = float(score[k]), (float(x[ok[k]]), float(x[ok[k] + d]))
    return pair


def _node_range(x, Q, x2, length, min_length, exclude) -> tuple[float, float]:
    nodes = strain_nodes(x, Q, exclude=exclude)
    if x2 is not None:
        below = nodes[nodes < x2 - min_length]
        return (float(below[-1]) if below.size else float(x[0])), float(x2)
    if length is not None:
        i, j = _offset_for_length(x, length)
        inside = (nodes[None, :] > x[i][:, None]) & (nodes[None, :] < x[j][:, None])
        free = ~np.any(inside, axis=1)
        if not np.any(free):
            raise ValueError(
                f"length: every {length!r} m electrode covers one of the strain nodes "
                f"{np.round(nodes, 4).tolist()} m"
            )
        i, j = i[free], j[free]
        k = int(np.argmax(_max_rotation_difference(Q, i, j)))
        return float(x[i[k]]), float(x[j[k]])
    ends = np.concatenate(([x[0]], nodes, [x[-1]]))
    segs = np.column_stack([ends[:-1], ends[1:]])
    segs = segs[segs[:, 1] - segs[:, 0] >= min_length * (1.0 - 1e-12)]
    if segs.size == 0:
        raise ValueError(f"min_length: no segment between strain nodes is {min_length!r} m long")
    dq = rows_at(x, Q, segs[:, 1]) - rows_at(x, Q, segs[:, 0])
    k = int(np.argmax(np.max(np.abs(dq), axis=1)))
    return float(segs[k, 0]), float(segs[k, 1])


def strain_node_range(
    x,
    Q,
    method: str = "rotation",
    *,
    x2: float | None = None,
    length: float | None = None,
    min_length: float = 0.0,
    exclude: float = 0.02,
) -> tuple[float, float]:
    """Electrode range chosen by a strain-node rule instead of ACC.

    Parameters
    ----------
    x : (nx,) array, m
    Q : (nx, nt) array, rad
    method : {"rotation", "node"}
        ``"rotation"``: the station range with the largest ``max_t |dpsi|``.
        ``"node"``: a range that ends on strain nodes (or the beam ends) and contains
        none; with ``x2`` given it runs from the last node below ``x2`` to ``x2``; with
        ``length`` given it is the node-free station range of that length with the
        largest ``max_t |dpsi|``; otherwise the node-to-node segment with the largest
        ``max_t |dpsi|``.
    x2 : float, m, optional
        Fixed end, as in the paper's study one.
    length : float, m, optional
        Fixed length, as in study two (for ``"rotation"`` this coincides with ACC).
    min_length : float, m
        Shortest admissible electrode when neither ``x2`` nor ``length`` is given (and,
        for ``"node"`` with ``x2``, the shortest node-to-tip electrode).
    exclude : float
        See :func:`strain_nodes`.

    Returns
    -------
    (x1, x2) : tuple of float, m
    """
    x = as_stations(x)
    Q = as_field(Q, x.size)
    if x2 is not None and length is not None:
        raise ValueError("x2 and length: give at most one of the two constraints")
    if x2 is not None:
        x2 = float(x2)
        if not (x[0] < x2 <= x[-1]):
            raise ValueError(
                f"x2: must satisfy x[0] < x2 <= x[-1] = [{x[0]:.6g}, {x[-1]:.6g}], got {x2!r}"
            )
    if length is not None:
        length = as_positive(length, "length")
    min_length = float(min_length)
    if not (0.0 <= min_length <= x[-1] - x[0]):
        raise ValueError(f"min_length: must lie in [0, {x[-1] - x[0]:.6g}] m, got {min_length!r}")
    if method == "rotation":
        return _rotation_range(x, Q, x2, length, min_length)
    if method == "node":
        return _node_range(x, Q, x2, length, min_length, exclude)
    raise ValueError(f"method: must be 'rotation' or 'node', got {method!r}")
