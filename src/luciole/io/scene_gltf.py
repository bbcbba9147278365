"""Scene-file nodes that bring in a glTF file (an extension)::

    [[node]]
    type = "gltf"
    name = "robot"                  # the group node holding the file's scene
    file = "models/robot.glb"       # .gltf or .glb, relative to this scene file's folder
    translation = [2, 0, 0]         # the group's transform, as on any node
    scale = 0.5
    scene = "Scene"                 # optional: which scene of the file (name or index)
    animation = "all"               # "all" (default), "none", a name or an index
    loop = true                     # each animation repeats at its own length (default)
    lights = true                   # the file's KHR_lights_punctual lights (false: disabled)

The file's node hierarchy, meshes, materials, cameras and animations come in under the
group (as :func:`luciole.load_gltf` reads them, without its default camera and light). When
the group has a name, the file's named nodes can be referred to as ``"GROUP/NODE"``:
``[camera] node = "robot/eye"`` renders through the file's camera, and ``[[animation]]
node = "robot/lamp"`` animates one of its nodes. Errors in the glTF file are reported at the
node's key path, naming the glTF file and its JSON path too.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import PlainValidator

from luciole.io import scene_schema as schema
from luciole.io.scene_build import BuildContext, build_node
from luciole.io.scene_values import Flag, Text, describe, fail
from luciole.scene import Node


def _name_or_index(value):
    """A name (a non-empty string) or an index (an integer >= 0)."""
    if isinstance(value, int) and not isinstance(value, bool) and value >= 0:
        return value
    if isinstance(value, str) and value:
        return value
    fail(f"expected a name or an index (an integer >= 0), got {describe(value)}")


NameOrIndex = Annotated[Any, PlainValidator(_name_or_index)]


class GltfNodeSpec(schema.NodeSpec):
    """``type = "gltf"``: a group holding a glTF file's scene."""

    type: Literal["gltf"]
    file: Text
    scene: NameOrIndex | None = None
    animation: NameOrIndex = "all"
    loop: Flag = True
    lights: Flag = True


@build_node.register
def _gltf(spec: GltfNodeSpec, ctx: BuildContext, loc: tuple) -> Node:
    from luciole.io.gltf import load_gltf
    from luciole.io.scene_build import _node_kwargs

    animation = None if spec.animation == "none" else spec.animation
    with ctx.api(loc):
        model = load_gltf(ctx.base_dir / spec.file, scene=spec.scene, camera="default",
                          animation=animation, loop=spec.loop, default_lights=False)  # fmt: skip
    with ctx.api(loc, spec.model_fields_set):
        group = Node(**_node_kwargs(spec))
    for child in model.scene.children:
        if child is model.camera:  # the default camera load_gltf made: not the file's
            continue
        group.add(child)
    if spec.name is not None:  # "robot/Head": for [camera] node = ... and [[animation]]
        for node in group.traverse():
            if node is not group and node.name:
                ctx.nodes.setdefault(f"{spec.name}/{node.name}", node)
    if not spec.lights:
        for light in model.lights:  # switched off, not removed: a light node may have children
            light.enabled = False
    return group


schema.register_node_kind("gltf", GltfNodeSpec)
