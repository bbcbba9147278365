"""World matrices the GPU can hold: refused, naming the node, when float32 cannot.

The scene graph composes world matrices in float64; the GPU receives them as float32, whose
largest finite value is about 3.4e38. A hierarchy that multiplies large scales (1e20 under
1e20) gives a world matrix whose entries overflow to infinity there: the mesh vanishes or
its lighting is NaN, with no error. :func:`check_world_matrices` refuses such a frame and
names the first node whose matrix does not fit, with the scales of its chain.
"""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError

#: The largest finite float32 value: what a world matrix entry may reach.
FLOAT32_MAX = float(np.finfo(np.float32).max)


def check_world_matrices(nodes, matrices) -> None:
    """Refuse ``matrices`` (one 4x4 world matrix per node of ``nodes``) that float32 cannot hold.

    Raises
    ------
    ValidationError
        Naming the first node whose world matrix has an entry that is not finite or beyond
        :data:`FLOAT32_MAX`, the entry's size and the scales its chain multiplies.
    """
    if not len(nodes):
        return
    stacked = np.asarray(matrices, np.float64).reshape(len(nodes), 16)
    with np.errstate(invalid="ignore"):
        fits = np.isfinite(stacked) & (np.abs(stacked) <= FLOAT32_MAX)
    bad = np.flatnonzero(~fits.all(axis=1))
    if bad.size:
        k = int(bad[0])
        raise ValidationError(world_matrix_message(nodes[k], float(np.abs(stacked[k]).max())))


def world_matrix_message(node, largest: float) -> str:
    """The message for ``node``, whose world matrix reaches ``largest``."""
    chain, link = [], node
    while link is not None:
        scale = getattr(link, "scale", None)
        if scale is not None:
            name = getattr(link, "name", None) or type(link).__name__
            chain.append(f"{name} {float(np.max(np.abs(scale))):g}")
        link = getattr(link, "parent", None)
    label = getattr(node, "name", None) or type(node).__name__
    return (
        f"{type(node).__name__} {label!r}: its world matrix reaches {largest:.3g}, beyond what "
        f"the GPU's float32 holds ({FLOAT32_MAX:.3g}); its chain's scales multiply "
        f"({' x '.join(chain)}): use smaller scales (a scene unit closer to the objects' sizes)"
    )
