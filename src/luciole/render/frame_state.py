"""Flatten a scene once per frame into pure data the GL passes consume."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from luciole.errors import ValidationError
from luciole.render import visibility
from luciole.render.batching import (
    CULL_FACES,
    DrawBatch,
    ItemCodes,
    build_batches,
    instance_records,
)
from luciole.render.instanced_items import (
    back_to_front,
    instance_mirroring,
    instance_streams,
    sorted_streams,
    visible_runs,
)
from luciole.render.light_packing import PackedLights, field_slice, pack_lights
from luciole.render.programs import material_program
from luciole.render.scene_table import SceneTable, scene_table
from luciole.render.shadow_planning import SceneMeshes
from luciole.render.surface_variants import deformed_bounding_sphere
from luciole.scene.camera import Camera
from luciole.scene.mesh import Mesh
from luciole.scene.scene import Scene
from luciole.scene.world_limits import check_world_matrices, world_matrix_message


@dataclass(slots=True)
class DrawItem:
    """One visible mesh: its world matrix (geometry transform included), normal matrix, the
    view depth of its bounding sphere's centre, the GL face to cull (``"back"``, ``"front"``
    or ``None``) and whether its matrix mirrors (turns the winding over)."""

    mesh: Mesh
    model: np.ndarray
    normal_matrix: np.ndarray
    depth: float = 0.0
    cull: str | None = None
    mirrored: bool = False
    #: an InstancedMesh's instance streams (its ``model`` is then the node's world matrix)
    instances: object = None
    #: the ``(start, count)`` runs of its instances whose blocks may be seen (None: all)
    runs: list | None = None


@dataclass
class FrameState:
    """Everything a frame needs, in world space, computed once (no GL)."""

    scene: Scene
    camera: Camera
    view: np.ndarray
    projection: np.ndarray
    camera_position: np.ndarray
    background: np.ndarray
    draw_items: list[DrawItem]
    lights: PackedLights
    light_objects: list = field(default_factory=list)
    batches: list[DrawBatch] = field(default_factory=list)
    culled_count: int = 0  # meshes outside the view frustum, not drawn
    #: every drawable mesh, culled or not (shadow casters), when a light casts shadows
    scene_meshes: SceneMeshes | None = None
    #: ``scene.environment``: the cube reflected by materials that have none of their own
    environment: object = None
    #: indices into ``draw_items`` of the meshes with an outline
    outlined: list[int] | None = None
    #: the visible nodes that are neither meshes, lights, cameras nor groups, in scene order
    #: (points, emitters, sprites, lines, dynamic systems), kept with the scene's table
    other_nodes: list | None = None

    @property
    def view_projection(self) -> np.ndarray:
        return self.projection @ self.view

    @property
    def triangle_count(self) -> int:
        return sum(batch.drawn * batch.geometry.triangle_count for batch in self.batches)


def build_frame_state(
    scene: Scene,
    camera: Camera | None,
    aspect: float,
    *,
    frustum_culling: bool = True,
    instancing: bool = True,
    sort_objects: bool = True,
) -> FrameState:
    """World matrices, visible draw items, their batches and packed lights of ``scene``.

    ``frustum_culling=False`` keeps meshes outside the view; ``instancing=False`` gives
    every mesh a batch of its own (both for comparisons: the pictures are the same);
    ``sort_objects=False`` draws in the scene's order (see :func:`build_batches`).
    """
    if not isinstance(scene, Scene):
        raise ValidationError(f"render: expected a luciole Scene, got {type(scene).__name__}")
    camera = camera if camera is not None else scene.camera
    if camera is None:
        raise ValidationError("render: no camera given and the scene has no scene.camera")
    if not isinstance(camera, Camera):
        raise ValidationError(f"render: expected a Camera, got {type(camera).__name__}")
    table = scene_table(scene)
    lights = table.lights
    view = camera.view_matrix
    projection = camera.projection_matrix(aspect)
    eye = camera.world_position
    # What depends on the rows and the camera only is kept while neither changed.
    key = (table.version, view.tobytes(), projection.tobytes(), eye.tobytes(),
           frustum_culling, instancing, sort_objects)  # fmt: skip
    if table.frame_cache is not None and table.frame_cache[0] == key:
        items, batches, culled, everything, outlined = table.frame_cache[1]
    else:
        check_world_matrices(table.meshes, table.models)  # the GPU's float32 must hold them
        items, records, culled, everything, outlined, codes = _visible_items(
            table, view, projection @ view, eye, frustum_culling
        )
        if table.uses_tangents:
            _check_texture_coordinates(items)
        batches = build_batches(items, records, material_program, instancing=instancing,
                                sort=sort_objects, codes=codes)  # fmt: skip
        if sort_objects:
            _sort_transparent_instances(batches, items, view)
        table.frame_cache = (key, (items, batches, culled, everything, outlined))
    shadowed = any(light.cast_shadow for light in lights)
    return FrameState(
        scene=scene,
        camera=camera,
        view=view,
        projection=projection,
        camera_position=eye,
        background=scene.background,
        draw_items=items,
        lights=_packed(lights),
        light_objects=lights,
        batches=batches,
        culled_count=culled,
        scene_meshes=everything if shadowed else None,
        environment=scene.environment,
        outlined=outlined,
        other_nodes=table.others,
    )


def _sort_transparent_instances(batches: list[DrawBatch], items: list[DrawItem],
                                view: np.ndarray) -> None:  # fmt: skip
    """Transparent InstancedMeshes blend back to front, instance by instance (as separate
    meshes do): their batches get their streams in that order."""
    for batch in batches:
        if batch.transparent and batch.node is not None:
            item = items[int(batch.items[0])]
            order = back_to_front(batch.node, item.model, view, batch.runs)
            batch.sorted_instances = sorted_streams(batch.instances, order)


def _packed(lights: list) -> PackedLights:
    """:func:`pack_lights`, refusing a light whose world position float32 cannot hold."""
    with np.errstate(over="ignore"):  # an overflow in the float32 cast is refused below
        packed = pack_lights(lights)
    positions = packed.records[:, field_slice("position")]
    bad = np.flatnonzero(~np.isfinite(positions).all(axis=1))
    if bad.size:
        light = packed.lights[int(bad[0])]
        largest = float(np.abs(light.world_matrix).max())
        raise ValidationError(world_matrix_message(light, largest))
    return packed


def _check_texture_coordinates(items: list[DrawItem]) -> None:
    """A normal map is read at the mesh's uvs, in the frame of its tangents: refuse meshes
    without texture coordinates rather than draw a map smeared from one texel."""
    checked: set[tuple[int, int]] = set()
    for item in items:
        mesh = item.mesh
        if not getattr(mesh.material, "uses_tangents", False):
            continue
        key = (id(mesh.material), id(mesh.geometry))
        if key in checked:
            continue
        checked.add(key)
        if not mesh.geometry.has_uvs:
            label = f"mesh {mesh.name!r}" if mesh.name else "a mesh"
            raise ValidationError(
                f"{label}: its material has a normal_map but its geometry "
                f"{mesh.geometry!r} has no texture coordinates (uvs), so the map has nowhere "
                "to be read; give the geometry uvs or remove the normal map"
            )


def _visible_items(table: SceneTable, view: np.ndarray, view_projection: np.ndarray,
                   eye: np.ndarray, frustum_culling: bool):  # fmt: skip
    """The draw items of the meshes the camera may see, their instance records, how many
    meshes were culled, and every mesh with its matrix and bounding sphere."""
    meshes = table.meshes
    if not meshes:
        empty = SceneMeshes([], np.empty((0, 4, 4)), np.empty((0, 3)), np.empty(0))
        no_records = instance_records(np.empty((0, 4, 4)), np.empty((0, 3, 3)))
        return [], no_records, 0, empty, [], None
    models, normals, centres, radii = table.models, table.normals, table.centres, table.radii
    if len(table.deformed_rows):  # where skins and morph targets can move the vertices now
        centres, radii = centres.copy(), radii.copy()
        for row in table.deformed_rows.tolist():
            centre, radius = deformed_bounding_sphere(meshes[row])
            moved = visibility.world_spheres(models[row : row + 1], centre[None],
                                             np.array([radius]))  # fmt: skip
            centres[row], radii[row] = moved[0][0], moved[1][0]
    keep = np.ones(len(meshes), bool)
    if frustum_culling:
        keep = visibility.in_frustum(visibility.frustum_planes(view_projection), centres, radii)
        # Hull outlines reach a few pixels past the mesh: outlined meshes are never culled.
        keep[table.outlined] = True
    kept = np.flatnonzero(keep)
    outside = visibility.camera_outside(
        eye, visibility.near_reach(view_projection, eye), centres[kept], radii[kept]
    )
    depths = -(centres[kept] @ view[2, :3] + view[2, 3])
    cull = table.cull_codes(kept, outside)
    mirrored = table.mirrored[kept]
    # Copies: the table's rows change in place when nodes move, a frame's items must not.
    kept_models, kept_normals = models[kept], normals[kept]
    items = [DrawItem(meshes[index], model, normal, depth, CULL_FACES[face], flip)
             for index, model, normal, depth, face, flip in zip(
                 kept.tolist(), kept_models, kept_normals, depths.tolist(), cull.tolist(),
                 mirrored.tolist(), strict=True)]  # fmt: skip
    planes = visibility.frustum_planes(view_projection) if frustum_culling else None
    outlined_rows = set(table.outlined.tolist())
    for position in np.flatnonzero(table.own[kept]).tolist():  # InstancedMesh items
        item = items[position]
        item.instances = instance_streams(item.mesh, item.model)
        if planes is not None and int(kept[position]) not in outlined_rows:
            item.runs = visible_runs(item.mesh, item.model, planes)  # blocks culled
        flips = instance_mirroring(item.mesh)
        # Instances mirrored and not in one draw: neither winding is front for all.
        item.mirrored = mirrored[position] = bool(flips)
        if flips is None:
            item.cull, cull[position] = None, 0
    codes = ItemCodes(depths, table.geometry_code[kept], table.material_code[kept],
                      table.group_code[kept], table.program_code[kept], cull, mirrored,
                      table.no_shadow[kept], table.transparent[kept], table.own[kept],
                      table.deformed[kept])  # fmt: skip
    records = instance_records(kept_models, kept_normals, table.material_rows[kept])
    everything = SceneMeshes(meshes, models.copy(), centres.copy(), radii.copy(),
                             keep & ~table.no_shadow)  # fmt: skip
    # Outlined meshes are always kept: their item is their row's place among the kept rows.
    outlined = np.searchsorted(kept, table.outlined).tolist()
    return items, records, int(len(meshes) - len(kept)), everything, outlined, codes
