"""The spheres a :class:`~luciole.dynamics.DynamicSystem` is drawn with: one InstancedMesh."""

from __future__ import annotations

import numpy as np

from luciole.scene.instanced_mesh import InstancedMesh


class SystemSpheres(InstancedMesh):
    """Particle ``i`` of the system as instance ``i``: ``T(x_i) @ S(r_i)`` in the system's
    space (``x_i`` its position at the system's time, ``r_i`` its radius).

    Not a child of the system (its children stay the user's): the renderer's scene table
    draws it as a part of the system (:attr:`~luciole.scene.node.Node.drawn_parts`), so
    everything drawing meshes draws it: shadows cast and received, outlines, fog, the data
    outputs and ``pick`` (which name the system, its ``object_id`` and the particle index).
    Set ``cast_shadow``, ``receive_shadow`` or ``outline`` on it as on any mesh.
    """

    def __init__(self, system, geometry, material):
        super().__init__(geometry, material, positions=np.zeros((0, 3)))
        object.__setattr__(self, "drawn_for", system)
        self._parent = system  # placed by the system's world matrix; not in its children

    def _label(self) -> str:
        return "DynamicSystem.spheres"

    @property
    def object_id(self) -> int:
        """The system's ``object_id`` (what the ``id`` output writes)."""
        return self.drawn_for.object_id

    @object_id.setter
    def object_id(self, value: int) -> None:
        self.drawn_for.object_id = value

    @property
    def object_id_is_set(self) -> bool:
        return self.drawn_for.object_id_is_set

    def place(self, positions: np.ndarray, radii: np.ndarray) -> None:
        """Put the spheres at ``positions`` (N, 3) with ``radii`` (N,) (only the
        translations are written again while the count stays)."""
        if self._positions is not None and len(self._positions) == len(positions) and \
                np.array_equal(self._scales[:, 0], radii):  # fmt: skip
            if not np.array_equal(self._positions, positions):
                self.positions = positions
            return
        self._set_trs(positions, None, np.repeat(np.asarray(radii, np.float64)[:, None], 3, 1))
