"""The spheres of a frame's dynamic systems as instanced draw batches (pure data, no GL).

Each :class:`~luciole.dynamics.DynamicSystem` is one :class:`~luciole.render.batching.DrawBatch`
of its sphere geometry and material: one instance per particle, with the model matrix
``W @ T(x_i) @ S(r_i)`` (``W`` the system's world matrix, ``x_i`` the particle's position at
the system's time, ``r_i`` its radius) and the normal matrix ``inverse(W_3 r_i)^T``. The
instance records are those of every other batch, so the lit programs draw them unchanged.
"""

from __future__ import annotations

import numpy as np

from luciole.dynamics import DynamicSystem
from luciole.render.batching import DrawBatch, instance_records, is_transparent


def dynamics_batches(nodes) -> list[DrawBatch]:
    """One batch per visible system with particles in ``nodes``."""
    batches = []
    for node in nodes:
        if not isinstance(node, DynamicSystem) or node.particle_count == 0:
            continue
        x = node.positions_at(node.time)
        r = node._radius
        world = node.world_matrix
        count = len(x)
        models = np.zeros((count, 4, 4))
        models[:, :3, :3] = world[:3, :3][None] * r[:, None, None]
        models[:, :3, 3] = x @ world[:3, :3].T + world[:3, 3]
        models[:, 3, 3] = 1.0
        inverse_t = np.linalg.inv(world[:3, :3]).T
        normals = inverse_t[None] / r[:, None, None]
        mirrored = bool(np.linalg.det(world[:3, :3]) < 0)
        batches.append(
            DrawBatch(
                geometry=node.sphere_geometry,
                material=node.material,
                cull="back",
                mirrored=mirrored,
                items=np.arange(count),
                instances=instance_records(models, normals),
                transparent=is_transparent(node.material),
            )
        )
    return batches
