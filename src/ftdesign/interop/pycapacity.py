"""Velocity polytopes as pycapacity objects (the ``pycapacity`` extra).

pycapacity (Skuric et al.) computes task-space capacity polytopes of manipulators; its
:class:`pycapacity.objects.Polytope` holds a vertex representation ``vertices`` of shape
``(m, V)`` and a half-space representation ``H x <= d``. :func:`to_pycapacity` turns a
:class:`ftdesign.velocity.VelocityPolytope` into one, so that pycapacity's plotting and
polytope operations (Minkowski sums, intersections, faces) apply to ftdesign's post-failure
polytopes; :func:`post_failure_pycapacity` does it for every failure set of a Jacobian.

pycapacity is imported when a function is called; without it an ImportError names the
extra (``pip install ftdesign[pycapacity]``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..velocity import VelocityPolytope, post_failure_polytopes

__all__ = ["post_failure_pycapacity", "to_pycapacity"]


def _pycapacity_objects() -> Any:
    try:
        from pycapacity import objects
    except ImportError as exc:
        raise ImportError("pycapacity polytopes need pip install ftdesign[pycapacity] "
                          f"(pycapacity is not importable: {exc})") from exc
    return objects


def to_pycapacity(polytope: VelocityPolytope) -> Any:
    """The pycapacity ``Polytope`` of a velocity polytope.

    Parameters
    ----------
    polytope : VelocityPolytope
        From :func:`ftdesign.velocity.velocity_polytope` or
        :func:`ftdesign.velocity.post_failure_polytopes`.

    Returns
    -------
    pycapacity.objects.Polytope
        ``vertices`` of shape ``(m, V)``, ``H`` of shape ``(F, m)`` (unit rows) and ``d``
        of shape ``(F,)``, copies of the record's arrays.

    Raises
    ------
    TypeError
        If ``polytope`` is not a :class:`~ftdesign.velocity.VelocityPolytope`.
    ImportError
        If pycapacity is not installed.
    """
    if not isinstance(polytope, VelocityPolytope):
        raise TypeError(f"polytope must be a VelocityPolytope, got {type(polytope).__name__}")
    objects = _pycapacity_objects()
    return objects.Polytope(vertices=np.array(polytope.vertices.T),
                            H=np.array(polytope.normals), d=np.array(polytope.offsets))


def post_failure_pycapacity(J: ArrayLike, upper: ArrayLike, lower: ArrayLike | None = None,
                            *, failures: int = 1) -> tuple[Any, ...]:
    """pycapacity ``Polytope`` objects of the post-failure velocity polytopes of ``J``.

    Takes the arguments of :func:`ftdesign.velocity.post_failure_polytopes` and returns
    one ``Polytope`` per failure set, in the order of
    :func:`ftdesign.probabilities.failure_sets`.
    """
    _pycapacity_objects()
    return tuple(to_pycapacity(P)
                 for P in post_failure_polytopes(J, upper, lower, failures=failures))
