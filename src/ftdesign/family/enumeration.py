"""The distinct robots of one optimal Jacobian: sign flips, joint orders, level sets.

Every locally optimal Jacobian ``J`` (m x n) comes with a family of robots that have the
same local fault tolerance (Section III.B of Xie & Maciejewski 2018):

- flipping the sign of column ``i`` keeps ``J J^T`` and the magnitudes of the null vector,
  hence every post-failure singular value;
- permuting the columns together with their failure weights keeps them too.

Convention (as in :mod:`ftdesign.realize.variants`): ``J' = (J diag(s))[:, order]`` and
``w' = w[order]``; new joint ``k`` is original joint ``order[k]``. There are ``2^n n!``
such combinations (the sign-and-order *variants* of :mod:`ftdesign.realize.variants`, where
a mirror image is a variant of its own); many are the same robot. A *member* of a family
(:class:`Member`) is one distinct robot: variants with the same :func:`gram_key` (the same
robot up to base rotation and mirror image) are one member.

Which combinations are the same robot (the Gram-matrix argument)
----------------------------------------------------------------
Two task Jacobians ``J1``, ``J2`` (m x n) have equal Gram matrices ``J1^T J1 = J2^T J2``
exactly when ``J2 = Q J1`` for an orthogonal ``Q`` (m x m): the Gram matrix fixes every
column length and every angle between columns, and two frames of vectors with the same
lengths and angles differ by a rotation or a reflection (polar decomposition). For a
positioning task (planar ``m = 2``, positioning ``m = 3``), ``Q J`` is the Jacobian of the
robot turned by ``Q`` about the base: a base rotation when ``det Q = 1``, the mirror image
otherwise. So members with the same ``J'^T J'`` (and the same weights in joint order) are
the same robot, in the same design configuration, up to base rotation and mirror image;
members with different Gram matrices differ in a joint position relative to the others.
In particular ``J -> -J`` (every sign flipped) leaves the Gram matrix alone (for a planar
arm it is a base rotation by 180 degrees), which halves the count at once.

A planar arm's geometry is its link lengths ``l_i = ||j_i - j_{i+1}||``, ``l_n = ||j_n||``;
they follow from the Gram matrix (``l_i^2 = G_ii - 2 G_i,i+1 + G_i+1,i+1``), but two
different Gram matrices can give the same link lengths: the same arm in two different
optimal configurations. Such members are merged into one robot (with its joint weights
equal too), because nothing global depends on the design configuration.

Spatial (6 x n) columns are twists ``[v; omega]`` of joint axes. A base rotation ``R``
maps them to ``[R v; R omega]``; a mirror ``M`` to ``[M v; -M omega]`` (the angular
velocity is an axial vector); and a sign flip reverses a joint's positive sense on the same
axis line, which leaves the robot unchanged. The three blocks ``V^T V``, ``W^T W`` and
``V^T W`` of the Gram matrix of the 3 x 2n matrix ``[V, W]`` are invariant under base
rotations and determine ``[V, W]`` up to an orthogonal ``Q`` (``Q`` improper is ``-Q``
proper times a sign flip of every column); the mirror changes the sign of ``V^T W``. The key
of a spatial member is therefore the smallest of these blocks over all sign patterns and
both signs of ``V^T W``.

Hand-derived counts (tested):

- Planar 3R, equal probabilities (Fig. 1(a), sigma = 1): ``G_ii = 2/3``, ``G_ij = -1/3``.
  A sign pattern multiplies ``G_ij`` by ``s_i s_j``; up to the global sign either no
  off-diagonal entry changes sign or exactly two do (one column flipped), in 3 ways: 48
  combinations, 4 Gram classes, 4 robots with link lengths ``[sqrt2, sqrt2, sqrt(2/3)]``,
  ``[sqrt2, sqrt(2/3), sqrt(2/3)]``, ``[sqrt(2/3), sqrt2, sqrt(2/3)]`` and
  ``[sqrt(2/3)] * 3`` (``l_i^2 = 4/3 - 2 G_i,i+1``, ``l_3^2 = 2/3``).
- Any isotropic design with equal weights: ``G = sigma^2 (I - u u^T)`` with ``u`` the unit
  null vector of equal entries, so ``S P^T G P S = sigma^2 (I - (S u)(S u)^T)``: a member is
  fixed by the partition of the joints by the sign of ``(S u)_i``, up to exchanging the two
  parts: ``2^(n-1)`` Gram classes (4 for the planar 3R, 8 for the positioning 4R of Fig. 2).
- Positioning robots: a column ``v`` fixes its axis only up to a circle of directions, and
  ``-v`` is realized by the same axis line with the opposite sense (``omega x v`` is the
  same point). Flipping only the last column leaves the earlier axes as they were, and the
  realizer (consecutive axes orthogonal) then puts the last axis on the same line: the 8
  classes of Fig. 2 pair up by the last sign, 4 robots. Realized members are compared by
  their axis lines (the spatial key of their full Jacobian).
- Planar 3R, one joint certain to fail (Fig. 1(b)-(d)): the optimal ``J`` has a zero column
  and two orthonormal ones, so ``G`` is diagonal with one zero: 3 Gram classes, the zero
  column (and its weight 1) in each position: exactly the three designs of Figs. 1(b)-(d).

Level sets of the Section IV objective are families too:
:mod:`ftdesign.family.level_set`.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field
from math import factorial
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_jacobian, check_weights
from ..kinematics.task import check_robot_kind
from ..probabilities import normalized_weights
from ..progress import ProgressCallback, no_progress
from ..realize import RobotDesign, realize
from ..tolerances import DECIMALS_FAMILY_KEY, RTOL_FAMILY_KEY

__all__ = [
    "Family",
    "Member",
    "SOURCES",
    "enumerate_family",
    "gram_key",
]

#: How a family was formed: ``"signs and order"`` (Section III.B) or ``"level set"``
#: (Section IV).
SOURCES = ("signs and order", "level set")

#: Largest ``n`` enumerated (``2^n n!`` combinations: 645,120 for n = 8).
MAX_JOINTS = 8

@dataclass(frozen=True, eq=False)
class Member:
    """One distinct robot of a family.

    Attributes
    ----------
    index : int
        Position in the family (0-based), in the order of enumeration.
    signs : tuple of int
        +1/-1 per original column (the first combination found for this robot).
    order : tuple of int
        0-based: new joint ``k`` is original joint ``order[k]``.
    weights : ndarray, shape (n,)
        Failure weights in the member's joint order (sum to one).
    design : RobotDesign
        The realized robot (verified against ``J'``).
    combinations : int
        How many of the ``2^n n!`` sign/order combinations give this robot.
    configurations : int
        How many Gram classes were merged into it: more than one when one planar arm is
        optimal in several configurations, or when several positioning classes are realized
        on the same axis lines.
    source : str
        One of :data:`SOURCES`.
    objective : float or None
        Level-set members: the sweep objective of the design.
    """

    index: int
    signs: tuple[int, ...]
    order: tuple[int, ...]
    weights: NDArray[np.float64]
    design: RobotDesign
    combinations: int = 1
    configurations: int = 1
    source: str = "signs and order"
    objective: float | None = None

    @property
    def kind(self) -> str:
        return self.design.kind

    @property
    def n(self) -> int:
        return self.design.n

    @property
    def label(self) -> str:
        """A short name: ``"#1 l = [0.33, 0.33, 0.33]"`` (planar) or ``"#1 order 1-2-3-4"``."""
        if self.design.link_lengths is not None:
            lengths = ", ".join(f"{v:.3g}" for v in self.design.link_lengths)
            return f"#{self.index + 1} l = [{lengths}]"
        signs = "".join("+" if s > 0 else "-" for s in self.signs)
        return f"#{self.index + 1} order {'-'.join(str(o + 1) for o in self.order)} {signs}"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: joints numbered from 1 (``order``), ``dh``, ``link_lengths`` (planar),
        ``q`` (rad), ``weights``, ``combinations``, ``configurations``, ``source``."""
        design = self.design.to_dict()
        doc: dict[str, Any] = {
            "member": self.index + 1,
            "label": self.label,
            "signs": [int(s) for s in self.signs],
            "order": [int(o) + 1 for o in self.order],
            "dh": design["dh"],
        }
        if self.design.link_lengths is not None:
            doc["link_lengths"] = design["link_lengths"]
        doc.update({
            "q": design["q"],
            "jacobian": design["jacobian"],
            "weights": self.weights.tolist(),
            "combinations": self.combinations,
            "configurations": self.configurations,
            "source": self.source,
            "objective": self.objective,
        })
        return doc


@dataclass(frozen=True, eq=False)
class Family:
    """The distinct robots of one design, and how many combinations each stands for.

    Attributes
    ----------
    kind : {"planar", "positioning", "spatial"}
    source : str
        One of :data:`SOURCES`.
    jacobian : ndarray, shape (m, n), or None
        The design's Jacobian (``None`` for a level set).
    weights : ndarray, shape (n,)
        Failure weights of the original joints.
    members : tuple of Member
    counts : dict
        ``combinations`` (``2^n n!``; the designs of a level set), ``gram_classes``
        (distinct up to base rotation and mirror image), ``robots`` (``len(members)``).
    explanation : str
        Why there are that many members, with the numbers.
    """

    kind: str
    source: str
    jacobian: NDArray[np.float64] | None
    weights: NDArray[np.float64]
    members: tuple[Member, ...]
    counts: dict[str, int] = field(default_factory=dict)
    explanation: str = ""

    def __len__(self) -> int:
        return len(self.members)

    @property
    def n(self) -> int:
        return int(self.weights.size)

    def select(self, indices: Sequence[int], *, first: int = 0,
               name: str = "indices") -> Family:
        """The same family with only the members ``indices`` (in that order); the counts and
        the explanation still describe the whole family.

        Parameters
        ----------
        indices : sequence of int
            Distinct member numbers: each member is one robot, measured once.
        first : int
            The number of the first member: 0 (Python) or 1 (the command line).
        name : str
            What ``indices`` are called in error messages (e.g. ``"--members"``).

        Raises
        ------
        ValueError
            If ``indices`` is empty, holds a number out of range or a member twice.

        Examples
        --------
        >>> from ftdesign import isotropic_jacobian
        >>> fam = enumerate_family("planar", isotropic_jacobian(2, [1, 1, 1]))
        >>> [m.index for m in fam.select([2, 0]).members]
        [2, 0]
        """
        given = [int(i) for i in indices]
        idx = [i - int(first) for i in given]
        bad = [i for i in idx if not 0 <= i < len(self.members)]
        if bad or not idx:
            raise ValueError(f"{name}: member indices must be in {first}.."
                             f"{len(self.members) - 1 + first} and not empty, got {given}")
        twice = sorted({g for g in given if given.count(g) > 1})
        if twice:
            raise ValueError(f"{name}: member indices must be distinct (each member is one "
                             f"robot, measured once): {', '.join(map(str, twice))} given "
                             f"twice, got {given}")
        return Family(self.kind, self.source, self.jacobian, self.weights,
                      tuple(self.members[i] for i in idx), dict(self.counts),
                      self.explanation)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (the members' own records come from :meth:`Member.to_dict`)."""
        return {
            "robot": self.kind,
            "source": self.source,
            "joints": self.n,
            "jacobian": None if self.jacobian is None else self.jacobian.tolist(),
            "weights": self.weights.tolist(),
            "counts": dict(self.counts),
            "explanation": self.explanation,
        }


def _scale(G: NDArray[np.float64]) -> float:
    s = float(np.max(np.abs(G))) if G.size else 0.0
    return s if s > 0 else 1.0


def _rounded(a: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.round(a, DECIMALS_FAMILY_KEY) + 0.0


def _sign_patterns(n: int) -> NDArray[np.float64]:
    """The ``2^(n-1)`` sign patterns with the first sign +1, shape (2^(n-1), n)."""
    rest = np.array(list(itertools.product((1.0, -1.0), repeat=n - 1))).reshape(-1, n - 1)
    return np.hstack([np.ones((len(rest), 1)), rest])


def _spatial_blocks(J: NDArray[np.float64]) -> NDArray[np.float64]:
    V, W = J[:3], J[3:]
    return np.stack([V.T @ V, W.T @ W, V.T @ W])


def _spatial_keys(blocks: NDArray[np.float64], scale: float) -> NDArray[np.float64]:
    """Canonical spatial keys: the lexicographically smallest of the sign-conjugated and
    mirrored blocks. ``blocks`` has shape (k, 3, n, n); returns shape (k, 3 n n)."""
    k, _, n, _ = blocks.shape
    signs = _sign_patterns(n)
    outer = signs[:, :, None] * signs[:, None, :]  # (s, n, n)
    conj = blocks[:, None] * outer[None, :, None]  # (k, s, 3, n, n)
    mirror = conj.copy()
    mirror[:, :, 2] *= -1.0
    cand = _rounded(np.concatenate([conj, mirror], axis=1) / scale).reshape(k, -1, 3 * n * n)
    out = np.empty((k, 3 * n * n))
    for i in range(k):
        rows = cand[i]
        out[i] = rows[np.lexsort(rows.T[::-1])[0]]
    return out


def gram_key(kind: str, J: ArrayLike, weights: ArrayLike | None = None) -> tuple:
    """A hashable key that two members share exactly when they are the same robot in the
    same design configuration, up to base rotation and mirror image (module docstring).

    Parameters
    ----------
    kind : {"planar", "positioning", "spatial"}
    J : array_like, shape (m, n)
        The member's task Jacobian.
    weights : array_like, shape (n,), optional
        Its failure weights in joint order (part of the key).

    Returns
    -------
    tuple of float
        ``J^T J / max|J^T J|`` rounded to ``DECIMALS_FAMILY_KEY`` decimals (spatial: the
        canonical blocks), followed by the rounded weights. :func:`enumerate_family`
        compares keys to ``RTOL_FAMILY_KEY`` instead of requiring equality.

    Examples
    --------
    >>> J = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]])
    >>> R = np.array([[0.0, -1.0], [1.0, 0.0]])  # base rotation by 90 deg
    >>> M = np.diag([1.0, -1.0])  # mirror image
    >>> gram_key("planar", J) == gram_key("planar", R @ J) == gram_key("planar", M @ J)
    True
    >>> gram_key("planar", J) == gram_key("planar", J * [1, -1, 1])
    False
    """
    check_robot_kind(kind, "kind")
    J = check_jacobian(J, redundant=False, batched=False)
    if kind == "spatial":
        blocks = _spatial_blocks(J)
        key = _spatial_keys(blocks[None], _scale(blocks))[0]
    else:
        G = J.T @ J
        key = _rounded(G / _scale(G)).ravel()
    if weights is not None:
        key = np.concatenate([key, _rounded(check_weights(weights, J.shape[1]))])
    return tuple(key.tolist())


class _Representatives:
    """Keys of the classes found so far; :meth:`assign` maps new keys to classes."""

    def __init__(self) -> None:
        self._keys: NDArray[np.float64] | None = None
        self.count = 0

    def assign(self, keys: NDArray[np.float64], tol: float) -> list[int]:
        """Class index of each row of ``keys`` (max-norm distance ``<= tol`` to a class's
        first key); rows that match none open new classes, numbered in order."""
        out = []
        for key in keys:
            hit = None
            if self.count:
                gap = np.max(np.abs(self._keys[:self.count] - key), axis=1)
                found = np.flatnonzero(gap <= tol)
                hit = int(found[0]) if found.size else None
            if hit is None:
                if self._keys is None or self.count == len(self._keys):
                    grown = np.empty((max(16, 2 * self.count), key.size))
                    if self._keys is not None:
                        grown[:self.count] = self._keys[:self.count]
                    self._keys = grown
                self._keys[self.count] = key
                hit = self.count
                self.count += 1
            out.append(hit)
        return out


def _robot_key(design: RobotDesign, weights: NDArray[np.float64]) -> NDArray[np.float64]:
    """What makes two realized members the same robot: a planar arm's link lengths; a
    positioning robot's joint axis lines at its design configuration (the spatial key of
    its full Jacobian: lines, not their senses, up to base rotation and mirror image)."""
    if design.kind == "planar":
        L = design.link_lengths
        return np.concatenate([L / (float(np.max(L)) or 1.0), weights])
    blocks = _spatial_blocks(design.full_jacobian)
    return np.concatenate([_spatial_keys(blocks[None], _scale(blocks))[0], weights])


def _check_n(n: int) -> None:
    if n > MAX_JOINTS:
        raise ValueError(f"a family of {n} joints has {2**n * factorial(n):,} sign/order "
                         f"combinations; at most {MAX_JOINTS} joints are enumerated")


def _keys_of_order(kind: str, J: NDArray[np.float64], order: tuple[int, ...],
                   signs: NDArray[np.float64], scale: float) -> NDArray[np.float64]:
    """Keys (without weights) of every sign pattern for one joint order, shape (s, k)."""
    o = list(order)
    if kind == "spatial":
        blocks = _spatial_blocks(J)[:, o][:, :, o]
        return np.repeat(_spatial_keys(blocks[None], scale), len(signs), axis=0)
    G = (J.T @ J)[np.ix_(o, o)]
    s = signs[:, o]
    return _rounded(s[:, :, None] * s[:, None, :] * G[None] / scale).reshape(len(signs), -1)


def _explanation(kind: str, n: int, combos: int, grams: int, robots: int,
                 zero_columns: int) -> str:
    text = [f"{combos} sign/order combinations (2^{n} x {n}!)."]
    if kind == "spatial":
        text.append("A sign flip reverses a joint's positive sense on the same axis line, so "
                    "the sign patterns of one order are one robot.")
    else:
        text.append("Flipping every sign (J -> -J) leaves J^T J unchanged "
                    + ("(a base rotation by 180 deg)" if kind == "planar"
                       else "(a point reflection: a mirror image and a base rotation)")
                    + ", halving the count.")
    if zero_columns:
        text.append(f"{zero_columns} zero column(s): their signs change nothing.")
    text.append(
        "Members with equal Gram matrices (and equal weights in joint order) differ by an "
        "orthogonal map of the task space, a base rotation or a mirror image, so they are "
        f"the same robot: {grams} Gram class(es) remain.")
    if kind == "planar":
        text.append(
            "A planar arm is its link lengths (and joint weights); classes with equal ones "
            "are the same arm in another optimal configuration"
            + (f" and are merged: {robots} robot(s)." if robots < grams
               else f": none coincide, {robots} robot(s)."))
    elif kind == "positioning":
        text.append(
            "A positioning column fixes its axis only up to a circle of directions, and -v "
            "is realized by the same axis line reversed (omega x v unchanged); realized "
            "members with the same axis lines are the same robot"
            + (f" and are merged: {robots} robot(s)." if robots < grams
               else f": none coincide, {robots} robot(s)."))
    return " ".join(text)


def enumerate_family(
    kind: str,
    J: ArrayLike,
    weights: ArrayLike | None = None,
    *,
    merge_configurations: bool = True,
    progress: ProgressCallback = no_progress,
) -> Family:
    """The distinct robots of ``J`` under column sign flips and joint orders.

    Parameters
    ----------
    kind : {"planar", "positioning", "spatial"}
    J : array_like, shape (m, n)
        The design's task Jacobian (``m`` = 2, 3 or 6 for the three kinds).
    weights : array_like, shape (n,), optional
        Failure weights of the original joints (any scale; default equal). They travel
        with their joints and take part in the distinctness test.
    merge_configurations : bool
        Merge Gram classes that are realized as the same robot (default True): planar
        arms with equal link lengths and weights (the same arm in another optimal
        configuration), positioning robots with the same joint axis lines (a column's sign
        realized by reversing its axis).
    progress : callable
        ``progress(done, total)`` over joint orders.

    Returns
    -------
    Family
        Members in order of first appearance (joint orders in lexicographic order, sign
        patterns from all +1); each realized by :func:`ftdesign.realize.realize`.

    Examples
    --------
    >>> from ftdesign import isotropic_jacobian
    >>> fam = enumerate_family("planar", isotropic_jacobian(2, [1, 1, 1]))
    >>> fam.counts
    {'combinations': 48, 'gram_classes': 4, 'robots': 4}
    >>> [m.design.link_lengths.round(3).tolist() for m in fam.members][:2]
    [[1.414, 1.414, 0.816], [1.414, 0.816, 0.816]]
    """
    check_robot_kind(kind, "kind")
    J = check_jacobian(J, redundant=False, batched=False)
    m, n = J.shape
    if m != {"planar": 2, "positioning": 3, "spatial": 6}[kind]:
        raise ValueError(f"a {kind} design needs a Jacobian with "
                         f"{ {'planar': 2, 'positioning': 3, 'spatial': 6}[kind]} rows, "
                         f"got shape {J.shape}")
    _check_n(n)
    w = normalized_weights(np.ones(n) if weights is None else weights, n, name="weights")
    signs = _sign_patterns(n)
    scale = _scale(_spatial_blocks(J)) if kind == "spatial" else _scale(J.T @ J)
    orders = list(itertools.permutations(range(n)))
    tol = RTOL_FAMILY_KEY
    reps = _Representatives()
    classes: list[list] = []  # [signs, order, combinations]
    # spatial: every sign pattern of an order is the same robot (one key, 2^n combinations)
    patterns = signs[:1] if kind == "spatial" else signs
    per_key = 2**n if kind == "spatial" else 2  # with every sign flipped
    for done, order in enumerate(orders, start=1):
        keys = _keys_of_order(kind, J, order, patterns, scale)
        keys = np.hstack([keys, np.broadcast_to(w[list(order)], (len(keys), n))])
        for s, c in zip(patterns, reps.assign(keys, tol), strict=True):
            if c == len(classes):
                classes.append([tuple(int(v) for v in s), order, per_key])
            else:
                classes[c][2] += per_key
        progress(done, len(orders))
    zero_columns = int(np.sum(np.linalg.norm(J, axis=0) == 0.0))
    robot_reps = _Representatives()
    robots: list[list] = []  # [signs, order, combinations, configurations, design]
    for s, order, count in classes:
        design = realize(kind, J, signs=s, order=order)
        c = None
        if merge_configurations and kind in ("planar", "positioning"):
            rkey = _robot_key(design, w[list(order)])
            c = int(robot_reps.assign(rkey[None], tol)[0])
        if c is None or c == len(robots):
            robots.append([s, order, count, 1, design])
        else:
            robots[c][2] += count
            robots[c][3] += 1
    members = tuple(
        Member(i, s, tuple(int(o) for o in order), w[list(order)], design, count, confs)
        for i, (s, order, count, confs, design) in enumerate(robots))
    combos = 2**n * factorial(n)
    counts = {"combinations": combos, "gram_classes": len(classes), "robots": len(members)}
    return Family(kind, "signs and order", J, w, members, counts,
                  _explanation(kind, n, combos, len(classes), len(members), zero_columns))
