"""A scene as the plain data the web page's runtime draws: nodes, meshes, lights, materials,
effects and animation tracks, binary arrays as compressed base64 blobs.

Values are the scene's own (the page evaluates the tracks at any time, like
:func:`luciole.animation.evaluate_frame`); what the desktop renderer derives from them
per frame (world matrices, light records, the camera's matrices, the fog in use) the page
derives the same way. Everything the page cannot draw yet is listed in ``warnings``.
"""

from __future__ import annotations

import base64
import copy
import re
import zlib

import numpy as np

from luciole.animation import interpolation as interp
from luciole.animation.evaluate import animatables
from luciole.dynamics import DynamicSystem
from luciole.effects import Fog, Outline, PostChain, UnderwaterFog
from luciole.errors import ValidationError
from luciole.math.transforms import decompose_trs
from luciole.reference.fog import FOG_MODE_CODES
from luciole.render.batching import is_transparent
from luciole.render.deformation_layout import morph_texels
from luciole.render.hull_mesh import weld_for_outline
from luciole.render.layouts import TEXTURE_UNITS, cube_faces_in_gl_order
from luciole.render.light_packing import INFINITE_RANGE, LIGHT_OFFSETS, LIGHT_TEXELS, LIGHTS_PER_ROW
from luciole.render.surface_variants import is_deformed, surface_defines, with_defines
from luciole.scene.camera import Camera, OrthographicCamera, PerspectiveCamera
from luciole.scene.emitter_lights import EmitterLights
from luciole.scene.instanced_mesh import InstancedMesh
from luciole.scene.lights import (
    AUTOMATIC_RANGE_THRESHOLD,
    DirectionalLight,
    Light,
    PointLight,
    SpotLight,
)
from luciole.scene.lines import Lines
from luciole.scene.mesh import Mesh
from luciole.textures import Texture
from luciole.web.dynamics_data import DEFAULT_SECONDS, dynamics_record
from luciole.web.environment_data import (
    brdf_lut_record,
    environment_light_record,
    frame_is_hdr,
    hdr_cube_faces,
    output_program,
)
from luciole.web.points_data import POINT_KINDS, lines_record, point_record
from luciole.web.programs import (
    LIGHT_BLOCK_CAPACITY,
    PASS_PROGRAMS,
    UNROLL_LIMIT,
    material_program_key,
    unrolled_fragment,
    web_program,
)
from luciole.web.shadow_data import SHADOW_PROPERTIES, add_shadows, light_shadow
from luciole.web.textures import texture_record
from luciole.web.uniforms import ANIMATED_UNIFORMS, page_material_uniforms

#: Node properties the page animates (the others of a node's tracks are reported).
NODE_PROPERTIES = {
    "translation", "rotation", "scale",
    "geometry_translation", "geometry_rotation", "geometry_scale",
}  # fmt: skip
LIGHT_PROPERTIES = {
    "ambient", "diffuse", "specular", "constant", "linear", "quadratic", "range",
    "direction", "inner_angle", "outer_angle",
}  # fmt: skip
#: the most instances of one InstancedMesh the page draws (one record each)
PAGE_INSTANCE_LIMIT = 5000
CAMERA_PROPERTIES = {"fov", "height", "near", "far", "aspect", "exposure"}
FOG_PROPERTIES = {"color", "near", "far", "density", "level", "absorption", "scatter_color"}
OUTLINE_PROPERTIES = {"color", "width"}
#: Attributes of newer features the page does not draw yet: (attribute, what to say).
#: Geometry arrays by the vertex attribute that reads them (any other is reported).
VERTEX_ARRAYS = {
    "a_position": "positions",
    "a_normal": "normals",
    "a_uv": "uvs",
    "a_tangent": "tangents",
    "a_color": "colors",
    "a_uv1": "uvs1",
    "a_joints": "joints",
    "a_weights": "weights",
}
#: Attribute locations in every program; instance attributes take 3-10 (i_model: 4 slots,
#: i_normal_matrix: 3, i_item), other vertex attributes the next free ones.
FIXED_LOCATIONS = {"a_position": 0, "a_normal": 1, "a_smooth_normal": 1, "a_uv": 2,
                   "i_model": 3, "i_normal_matrix": 7, "i_item": 10}  # fmt: skip


def blob(array: np.ndarray) -> str:
    """Little-endian bytes of ``array``, zlib-compressed, base64 (the page inflates them)."""
    data = np.ascontiguousarray(array)
    if data.dtype.byteorder == ">":
        data = data.byteswap().view(data.dtype.newbyteorder("<"))
    return base64.b64encode(zlib.compress(data.tobytes(), 6)).decode("ascii")


def vertex_array(values) -> dict:
    """One vertex attribute: float32 data and its components per vertex."""
    array = np.asarray(values, np.float32)
    return {"data": blob(array), "size": int(array.shape[1]) if array.ndim == 2 else 1}


def _floats(value) -> list[float]:
    return [float(v) for v in np.asarray(value, dtype=float).ravel()]


class SceneExporter:
    """Collects the page's data for one scene and camera (see :func:`export_scene`)."""

    def __init__(self, scene, camera: Camera, colorspace: str = "linear",
                 tone_mapping: str | None = None):  # fmt: skip
        self.scene, self.camera = scene, camera
        self.colorspace = colorspace  # the page's output: how "auto" images are read
        self.tone_mapping = tone_mapping
        #: drawn unclamped into a float target and tone mapped (web/environment_data.py)
        self.hdr = frame_is_hdr(tone_mapping, camera)
        #: Past the uniform block's capacity the page reads its lights from a data texture.
        self.lights_in_texture = sum(1 for _ in scene.lights()) > LIGHT_BLOCK_CAPACITY
        self.nodes: list[dict] = []
        self.node_index: dict[int, int] = {}
        self.geometries: list[dict] = []
        self.geometry_index: dict[int, int] = {}
        self.geometry_objects: list = []
        self.geometry_needs: list[set[str]] = []
        self.programs: dict[str, dict] = {
            name: web_program(*spec) for name, spec in PASS_PROGRAMS.items()
        }
        if self.hdr:
            self.programs["fog"] = web_program("fullscreen.vert", "fog.frag", {"HDR_OUTPUT": 1})
            self.programs["output_tone_mapped"] = output_program(tone_mapping, colorspace)
        self.material_sources: dict[str, tuple[str, dict]] = {}  # program -> (file, defines)
        self.environment_lights: list[dict] = []  # image-based lights (environment_data)
        self.environment_light_index: dict[int, int] = {}
        self.brdf_lut = None  # the split-sum table the environment lights came with
        self.hulls: dict[int, int] = {}
        self.materials: list[dict] = []
        self.material_index: dict[int, int] = {}
        self.material_specs: list[tuple] = []  # (vertex, fragment, defines) by material
        self._skins: list[tuple[dict, object]] = []  # (mesh record, Skin) to resolve
        self.morphs: list[dict] = []
        self.morph_index: dict[int, int] = {}
        self.textures: list[dict] = []
        self.texture_index: dict[int, int] = {}
        self.cubes: list[dict] = []
        self.cube_index: dict[int, int] = {}
        self._cube_sources: list = []
        self.outlines: list[dict] = []
        self.outline_index: dict[int, int] = {}
        self.fogs: list[dict] = []
        self.fog_index: dict[int, int] = {}
        self.shadow_index: dict[int, int] = {}  # id(light.shadow) -> the light's node
        self.warnings: list[str] = []
        self.skybox: int | None = None
        self.emitter_lights: list[tuple[dict, object]] = []  # resolved by finish_points
        self.dynamics: list[tuple[dict, object]] = []
        self.lines: list[dict] = []

    def warn(self, message: str) -> None:
        if message not in self.warnings:
            self.warnings.append(message)

    # -- nodes -------------------------------------------------------------------------------
    def node_record(self, node, parent: int, visible: bool) -> dict:
        """Register ``node`` at the next index and return its name, parent and transform."""
        self.node_index[id(node)] = len(self.nodes)
        transform = node.transform
        return {
            "name": node.name or type(node).__name__,
            "parent": parent,
            "translation": _floats(transform.translation),
            "rotation": _floats(transform.rotation),
            "scale": _floats(transform.scale),
            "visible": visible,
        }

    def add_node(self, node, parent: int) -> None:
        index = len(self.nodes)
        record = self.node_record(node, parent, bool(node.visible))
        shape = getattr(node, "geometry_transform", None)
        if shape is not None:
            record["geometry_translation"] = _floats(shape.translation)
            record["geometry_rotation"] = _floats(shape.rotation)
            record["geometry_scale"] = _floats(shape.scale)
        self.nodes.append(record)
        if node is self.scene:
            record["background"] = self.background(node)
            record["environment_intensity"] = float(getattr(node, "environment_intensity", 1.0))
        if isinstance(node, InstancedMesh):
            self.add_instances(node, index)
        elif isinstance(node, Mesh):
            record["mesh"] = self.mesh_record(node)
            if node.geometry.morph_target_count:  # animatable like a node property
                record["morph_weights"] = _floats(node.morph_weights)
        elif isinstance(node, Light):
            record["light"] = self.light_record(node)
            self.shadow_index[id(node.shadow)] = index  # its shadow's tracks target the light
        elif isinstance(node, Camera):
            record["camera"] = camera_record(node)
        elif isinstance(node, POINT_KINDS):
            record["points"] = point_record(self, node, blob)
        elif isinstance(node, Lines):
            record["lines"] = lines_record(self, node, blob)
            self.lines.append(record)
        elif isinstance(node, EmitterLights):
            record["emitter_lights"] = {"emitter": None, "lights": [],
                                        "terms": [_floats(t) for t in node._terms]}  # fmt: skip
            self.emitter_lights.append((record, node))
        elif isinstance(node, DynamicSystem):
            self.dynamics.append((record, node))  # baked by finish_dynamics
        for child in node.children:
            self.add_node(child, index)

    def add_instances(self, mesh: InstancedMesh, parent: int) -> None:
        """An InstancedMesh as the page draws it: one child record per drawn instance (its
        matrix as translation, rotation, scale; its colour as a material of its own), up to
        :data:`PAGE_INSTANCE_LIMIT` instances."""
        label = mesh.name or "InstancedMesh"
        if mesh.count > PAGE_INSTANCE_LIMIT:
            self.warn(f"{label}: {mesh.count} instances, more than the page draws "
                      f"({PAGE_INSTANCE_LIMIT}); not drawn in the page")  # fmt: skip
            return
        shape = mesh.geometry_transform
        # the desktop plans shadows with one sphere holding every instance (its table's row)
        centre, radius = mesh.bounding_sphere()
        self.nodes[parent]["instanced_sphere"] = [*_floats(centre), float(radius)]
        self.nodes[parent]["instanced_receive"] = bool(mesh.receive_shadow)
        self.nodes[parent]["instanced_cast"] = bool(mesh.cast_shadow)
        materials: dict[bytes, dict] = {}
        for i in range(mesh.count):
            try:
                t, r, s = decompose_trs(mesh.matrices[i])
            except ValidationError:
                self.warn(f"{label}: an instance matrix with shear is not drawn in the page")
                continue
            material = mesh.material
            if mesh.colors is not None:
                c = mesh.colors[i]
                key = c.tobytes()
                if key not in materials:
                    tinted = material.copy(ambient=material.ambient * c,
                                           diffuse=material.diffuse * c)  # fmt: skip
                    materials[key] = self.mesh_record(_Placed(mesh, tinted))
                record_mesh = materials[key]
            else:
                if b"" not in materials:
                    materials[b""] = self.mesh_record(mesh)
                record_mesh = materials[b""]
            self.nodes.append({
                "name": f"{label}[{i}]", "parent": parent, "translation": _floats(t),
                "rotation": _floats(r), "scale": _floats(s), "visible": True,
                "geometry_translation": _floats(shape.translation),
                "geometry_rotation": _floats(shape.rotation),
                "geometry_scale": _floats(shape.scale), "mesh": record_mesh,
            })  # fmt: skip

    def finish_dynamics(self, end: float) -> None:
        """Bake each dynamic system over the page's time range ``[0, end]``."""
        for record, system in self.dynamics:
            if system.particle_count:
                record["dynamics"] = dynamics_record(self, system, blob, end)

    def finish_points(self) -> None:
        """Point each EmitterLights record at its emitter's and its lights' node indices, and
        each SpringLines record at its system's."""
        for record in self.lines:
            system = record["lines"]["follows"]
            if system is not None:
                record["lines"]["follows"] = self.node_index.get(id(system))
        for record, node in self.emitter_lights:
            emitter = self.node_index.get(id(node.emitter))
            if emitter is None:
                self.warn(f"{record['name']}: its emitter is not in the scene")
                continue
            record["emitter_lights"]["emitter"] = emitter
            record["emitter_lights"]["lights"] = [self.node_index[id(light)]
                                                  for light in node.lights]  # fmt: skip

    def mesh_record(self, mesh: Mesh) -> dict:
        geometry = mesh.geometry
        material = self.material(mesh.material)
        program = self.programs[self.materials[material]["program"]]
        record = {"material": material}
        for flag in ("cast_shadow", "receive_shadow"):  # both True by default
            if getattr(mesh, flag, True) is False:
                record[flag] = False
        extra = surface_defines(geometry, mesh if is_deformed(mesh) else None)
        if extra:
            # the material's program compiled to read the vertex colours, the second uv set,
            # the skin or the morph targets (as the desktop's)
            vertex, fragment, defines = self.material_specs[material]
            name = self.material_program(vertex, fragment, with_defines(defines, extra))
            program, record["program"] = self.programs[name], name
        record["geometry"] = self.geometry(geometry, program["attributes"])
        skin = getattr(mesh, "skin", None)  # an InstancedMesh's placed copies have none
        if skin is not None:
            # joint node indices are resolved once every node has one (export_scene)
            self._skins.append((record, skin))
        if geometry.morph_target_count:
            record["morph"] = self.morph(geometry)
        outline = getattr(mesh, "outline", None)
        if isinstance(outline, Outline):
            record["outline"] = self.outline(outline)
            if outline.method == "hull":
                record["hull"] = self.hull(geometry)
        return record

    def light_record(self, light: Light) -> dict:
        kind = 2 if isinstance(light, SpotLight) else 1 if isinstance(light, PointLight) else 0
        if not isinstance(light, (DirectionalLight, PointLight)):
            self.warn(f"{light.name or type(light).__name__}: this light kind is not in the page")
        record = {
            "kind": kind,
            "enabled": bool(light.enabled),
            "ambient": _floats(light.ambient),
            "diffuse": _floats(light.diffuse),
            "specular": _floats(light.specular),
        }
        if kind == 0 or kind == 2:
            record["direction"] = _floats(light.direction)
        if kind >= 1:
            record.update(
                constant=float(light.constant),
                linear=float(light.linear),
                quadratic=float(light.quadratic),
                range=_range(light.range),
            )
        if kind == 2:
            record.update(
                inner_angle=float(light.inner_angle), outer_angle=float(light.outer_angle)
            )
        shadow = light_shadow(light)
        if shadow is not None:
            record["shadow"] = shadow
        return record

    # -- resources ---------------------------------------------------------------------------
    def geometry(self, geometry, attributes=("a_position", "a_normal", "a_uv")) -> int:
        key = id(geometry)
        if key not in self.geometry_index:
            self.geometry_index[key] = len(self.geometries)
            centre, radius = geometry.bounding_sphere
            self.geometries.append(
                {
                    "count": int(np.asarray(geometry.indices).size),
                    "indices": blob(np.asarray(geometry.indices, np.uint32)),
                    "attributes": {},
                    "sphere": [*_floats(centre), float(radius)],
                    "closed": None,  # asked for only where it decides the culled faces
                }
            )
            self.geometry_objects.append(geometry)
            self.geometry_needs.append(set())
        index = self.geometry_index[key]
        self.geometry_needs[index] |= set(attributes)
        return index

    def morph(self, geometry) -> int:
        """The morph-target texture of ``geometry`` (gl/deformation.morph_texels' layout)."""
        key = id(geometry)
        if key not in self.morph_index:
            texels, rows = morph_texels(geometry)
            self.morph_index[key] = len(self.morphs)
            self.morphs.append({"width": int(texels.shape[1]), "height": int(texels.shape[0]),
                                "rows": int(rows), "count": int(geometry.morph_target_count),
                                "data": blob(texels)})  # fmt: skip
        return self.morph_index[key]

    def finish_skins(self) -> None:
        """Each skinned mesh's joints as node indices, with the inverse bind matrices."""
        for record, skin in self._skins:
            joints = []
            for joint in skin.joints:
                if id(joint) not in self.node_index:
                    self.warn(f"a skin joint {joint.name!r} is outside the exported scene: "
                              "the mesh is drawn in its bind pose")  # fmt: skip
                    joints = None
                    break
                joints.append(self.node_index[id(joint)])
            if joints is not None:
                binds = np.asarray(skin.inverse_bind_matrices, np.float64)
                record["skin"] = {"joints": joints, "inverse_bind": binds.reshape(-1).tolist()}

    def finish_geometries(self) -> None:
        """Each geometry's arrays, for every attribute a program drawing it reads."""
        for record, geometry, needs in zip(
            self.geometries, self.geometry_objects, self.geometry_needs, strict=True
        ):
            if geometry is None:
                continue
            record["closed"] = bool(geometry.closed)  # the automatic side culls closed meshes
            for attribute in sorted(needs):
                source = VERTEX_ARRAYS.get(attribute)
                if source is None:
                    self.warn(f"vertex attribute {attribute} is not sent to the page yet")
                    continue
                record["attributes"][attribute] = vertex_array(getattr(geometry, source))

    def background(self, scene) -> list[float]:
        """The clear colour: the scene's, or black behind a skybox (as on the desktop)."""
        value = scene.background
        if isinstance(value, np.ndarray):
            return _floats(value)
        self.skybox = self.cube(value)
        return [0.0, 0.0, 0.0]

    def cube(self, cube) -> int:
        key = id(cube)
        if key not in self.cube_index:
            self.cube_index[key] = len(self.cubes)
            self._cube_sources.append(cube)
            record = {"size": int(cube.size), "filter": cube.filter, "half": bool(cube.is_hdr)}
            if cube.is_hdr:  # linear radiance: half floats (RGBA16F), never 8-bit bytes
                faces, clamped = hdr_cube_faces(cube)
                record.update(faces=blob(faces), srgb=False)
                if clamped:
                    self.warn(f"{cube._label()}: radiance above {65504:g} is clamped in the "
                              "page (half floats)")  # fmt: skip
            else:
                texels = np.frombuffer(cube_faces_in_gl_order(cube), np.uint8)
                srgb = cube.effective_colorspace(self.colorspace) == "srgb"
                record.update(faces=blob(texels), srgb=srgb)
            self.cubes.append(record)
        return self.cube_index[key]

    def hull(self, geometry) -> int:
        key = id(geometry)
        if key not in self.hulls:
            welded = weld_for_outline(geometry.positions, geometry.normals, geometry.indices)
            self.hulls[key] = len(self.geometries)
            self.geometries.append(
                {
                    "count": int(welded.indices.size),
                    "indices": blob(np.asarray(welded.indices, np.uint32)),
                    "attributes": {
                        "a_position": vertex_array(welded.positions),
                        "a_smooth_normal": vertex_array(welded.smooth_normals),
                    },
                }
            )
            self.geometry_objects.append(None)
            self.geometry_needs.append(set())
        return self.hulls[key]

    def texture(self, texture: Texture, data: bool = False) -> int:
        key = (id(texture), data)
        if key not in self.texture_index:
            self.texture_index[key] = len(self.textures)
            self.textures.append(texture_record(texture, blob, self.colorspace, data))
        return self.texture_index[key]

    def material(self, material) -> int:
        key = id(material)
        if key in self.material_index:
            return self.material_index[key]
        label = getattr(material, "name", None) or type(material).__name__
        bound: set[int] = set()

        def register(texture: Texture, data: bool = False) -> int:
            bound.add(id(texture))
            return self.texture(texture, data)

        environment = getattr(self.scene, "environment", None)
        try:
            spec, uniforms, samplers, cubes, light = page_material_uniforms(
                material, register, self.cube, environment, self.environment_light
            )
        except Exception as exc:  # noqa: BLE001 - reported, and drawn as its plain Phong
            self.warn(f"material {label}: drawn as a plain Phong material in the page ({exc})")
            spec, uniforms, samplers, cubes, light = page_material_uniforms(
                _plain_phong(material), register
            )
        name = self.material_program(spec.vertex, spec.fragment, spec.defines)
        # Cube samplers hold a unit; the page binds the cube found there.
        cube_samplers = {}
        for sampler in _CUBE_SAMPLER.findall(self.programs[name]["fragment"]):
            unit = uniforms.pop(sampler, None)
            if unit in cubes:
                cube_samplers[sampler] = cubes[unit]
        bound_cubes = {id(c) for c in self._cube_objects(cubes)}
        if light is not None:
            bound_cubes.add(id(getattr(material, "_environment", None) or environment))
        for attribute, value in sorted(vars(material).items()):
            image = isinstance(value, Texture) and id(value) not in bound
            cube = type(value).__name__ == "CubeTexture" and id(value) not in bound_cubes
            if image or cube:
                self.warn(f"material {label}.{attribute.lstrip('_')}: not drawn in the page yet")
        self.material_index[key] = len(self.materials)
        self.material_specs.append((spec.vertex, spec.fragment, tuple(spec.defines)))
        record = {
            "name": label,
            "program": name,
            "uniforms": uniforms,
            "samplers": samplers,
            "cubes": cube_samplers,
            "side": getattr(material, "side", None),
            "transparent": is_transparent(material),
            "animated": ANIMATED_UNIFORMS[_uniform_family(uniforms)],
        }
        if light is not None:
            record["environment_light"] = light
        if _animates(material, "opacity"):
            record["variants"] = self.opacity_variants(material, name, record["transparent"])
        self.materials.append(record)
        return self.material_index[key]

    def opacity_variants(self, material, name: str, transparent: bool) -> dict[str, str]:
        """An opacity animated across 1 switches programs as on the desktop (BLENDED below
        1, drawn in the transparent pass): the program of each side, ``blended`` and
        ``opaque``."""
        other = copy.copy(material)
        other.opacity = 1.0 if transparent else 0.5
        spec, *_ = page_material_uniforms(
            other,
            self.texture,
            self.cube,
            getattr(self.scene, "environment", None),
            self.environment_light,
        )
        other_name = self.material_program(spec.vertex, spec.fragment, spec.defines)
        blended, opaque = (name, other_name) if transparent else (other_name, name)
        return {"blended": blended, "opaque": opaque}

    def material_program(self, vertex: str, fragment: str, defines) -> str:
        """The page's name of a material program, exported once: the light storage added
        and, in an HDR page, the unclamped output (``HDR_OUTPUT``), as the desktop's
        ``SurfacePass.lit_program`` compiles it."""
        if self.hdr:
            defines = with_defines(tuple(defines), (("HDR_OUTPUT", 1),))
        name, merged = material_program_key(vertex, fragment, tuple(defines),
                                            self.lights_in_texture)  # fmt: skip
        if name not in self.programs:
            self.programs[name] = web_program(vertex, fragment, merged)
            self.material_sources[name] = (fragment, merged)
        return name

    def environment_light(self, cube) -> tuple[int, dict]:
        """The page's index and record of the image-based light of ``cube``."""
        key = id(cube)
        if key not in self.environment_light_index:
            self.environment_light_index[key] = len(self.environment_lights)
            record, self.brdf_lut = environment_light_record(cube, self.colorspace, blob)
            self.environment_lights.append(record)
        index = self.environment_light_index[key]
        return index, self.environment_lights[index]

    def light_counts(self) -> list[int]:
        """Directional, point and spot lights the page draws (enabled, in a shown chain)."""
        counts = [0, 0, 0]
        shown: list[bool] = []
        for node in self.nodes:
            parent = node["parent"]
            shown.append(node["visible"] and (parent < 0 or shown[parent]))
            light = node.get("light")
            if light is not None and light["enabled"] and shown[-1]:
                counts[light["kind"]] += 1
        return counts

    def unroll_light_loops(self) -> list[int] | None:
        """Each material program also with its light loops written out for the scene's
        counts (see :mod:`luciole.web.unroll`), up to UNROLL_LIMIT lights; the counts."""
        counts = self.light_counts()
        if sum(counts) > UNROLL_LIMIT:
            return None
        names = {material["program"] for material in self.materials}
        names |= {n["mesh"]["program"] for n in self.nodes if "program" in n.get("mesh", {})}
        for material in self.materials:
            names |= set(material.get("variants", {}).values())
        for name in names:
            fragment, defines = self.material_sources[name]
            self.programs[name]["unrolled"] = unrolled_fragment(fragment, defines, counts)
        return counts

    def _cube_objects(self, cubes: dict[int, int]):
        wanted = set(cubes.values())
        return [obj for obj in self._cube_sources if self.cube_index[id(obj)] in wanted]

    def outline(self, outline: Outline) -> int:
        key = id(outline)
        if key not in self.outline_index:
            self.outline_index[key] = len(self.outlines)
            self.outlines.append(
                {
                    "color": _floats(outline.color),
                    "width": float(outline.width),
                    "enabled": bool(outline.enabled),
                    "method": outline.method,
                }
            )
        return self.outline_index[key]

    def fog(self, fog) -> int | None:
        if fog is None:
            return None
        key = id(fog)
        if key in self.fog_index:
            return self.fog_index[key]
        index = len(self.fogs)
        self.fog_index[key] = index
        if isinstance(fog, UnderwaterFog):
            record = {
                "underwater": True,
                "level": float(fog.level),
                "absorption": _floats(fog.absorption),
                "scatter_color": _floats(fog.scatter_color),
                "density": float(fog.density),
            }
            self.fogs.append(record)
            record["above"] = self.fog(fog.above)
        elif isinstance(fog, Fog):
            self.fogs.append(
                {
                    "underwater": False,
                    "mode": FOG_MODE_CODES[fog.mode],
                    "color": _floats(fog.color),
                    "near": float(fog.near),
                    "far": float(fog.far),
                    "density": float(fog.density),
                    "fog_background": bool(fog.fog_background),
                }
            )
        else:
            self.warn(f"scene.fog: {type(fog).__name__} is not drawn in the page")
            self.fogs.append(None)
        return index

    # -- animation ---------------------------------------------------------------------------
    def target_of(self, obj) -> tuple[str, int, set[str] | None] | None:
        """(kind, index, properties the page animates or None for a material) of ``obj``."""
        key = id(obj)
        if key in self.node_index:
            from luciole.web.points_data import point_properties  # points, sprites, emitters

            allowed = set(NODE_PROPERTIES) | point_properties(obj)
            if isinstance(obj, Light):
                allowed |= LIGHT_PROPERTIES
            if isinstance(obj, Camera):
                allowed |= CAMERA_PROPERTIES
            if obj is self.scene:
                allowed |= {"background", "environment_intensity"}
            if isinstance(obj, Mesh) and obj.geometry.morph_target_count:
                allowed |= {"morph_weights"}
            return "node", self.node_index[key], allowed
        if key in self.material_index:
            index = self.material_index[key]
            return "material", index, set(self.materials[index]["animated"])
        if key in self.fog_index:
            return "fog", self.fog_index[key], FOG_PROPERTIES
        if key in self.shadow_index:
            return "shadow", self.shadow_index[key], SHADOW_PROPERTIES
        if key in self.outline_index:
            return "outline", self.outline_index[key], OUTLINE_PROPERTIES
        if isinstance(obj, PostChain):
            return "chain", 0, {"depth_threshold", "crease_angle"}
        return None

    def tracks(self) -> list[dict]:
        objects = list(animatables(self.scene))
        if not any(obj is self.camera for obj in objects):
            objects.append(self.camera)
        out = []
        for obj in objects:
            for track in obj.tracks:
                if not len(track):
                    continue
                target = self.target_of(obj)
                if target is None or track.property_name not in target[2]:
                    self.warn(
                        f"animation track '{track.name}' is not played in the page (the value "
                        "at time 0 of the export is shown)"
                    )
                    continue
                out.append(track_record(track, target[0], target[1]))
        return out


_CUBE_SAMPLER = re.compile(r"^\s*uniform\s+samplerCube\s+(\w+)\s*;", re.M)


class _Placed:
    """A mesh's geometry and outline with another material (an instance's colour)."""

    def __init__(self, mesh, material):
        self.geometry, self.material = mesh.geometry, material
        self.outline = getattr(mesh, "outline", None)
        self.cast_shadow, self.receive_shadow = mesh.cast_shadow, mesh.receive_shadow


def _animates(obj, property_name: str) -> bool:
    return any(len(t) and t.property_name == property_name for t in getattr(obj, "tracks", ()))


def _uniform_family(uniforms: dict) -> str:
    """The :data:`ANIMATED_UNIFORMS` family of a material's recorded uniforms."""
    if "u_toon.color" in uniforms:
        return "toon"
    return "standard" if "u_material.base_color" in uniforms else "phong"


def _plain_phong(material):
    """A PhongMaterial with the coefficients ``material`` has (the defaults for the others)."""
    from luciole.materials import PhongMaterial

    keys = ("ambient", "diffuse", "specular", "shininess")
    return PhongMaterial(**{k: getattr(material, k) for k in keys if hasattr(material, k)})


def attribute_locations(programs: dict) -> dict[str, int]:
    """Where each vertex attribute of the page's programs is bound (one table for all)."""
    locations = dict(FIXED_LOCATIONS)
    free = 1 + max(locations.values())
    for program in programs.values():
        for attribute in program["attributes"]:
            if attribute not in locations:
                locations[attribute] = free
                free += 1
    return locations


def _range(value) -> float | None:
    if value is None:
        return None
    return float(min(float(value), INFINITE_RANGE))


def camera_record(camera: Camera) -> dict:
    record = {
        "near": float(camera.near),
        "far": float(camera.far),
        "aspect": None if camera.aspect is None else float(camera.aspect),
        "exposure": float(getattr(camera, "exposure", 0.0)),
    }
    if isinstance(camera, PerspectiveCamera):
        record.update(type="perspective", fov=float(camera.fov))
    elif isinstance(camera, OrthographicCamera):
        record.update(type="orthographic", height=float(camera.height))
    return record


def track_record(track, kind: str, index: int) -> dict:
    """Keys and the quantities the interpolation derives from them once (tangents, aligned
    quaternions and squad controls), so the page only evaluates; ``"cubicspline"`` tracks
    carry the keys' own in and out tangents."""
    times = np.asarray(track.times, dtype=float)
    values = np.asarray(track.values, dtype=float).reshape(len(times), -1)
    record = {
        "target": kind,
        "index": index,
        "property": track.property_name,
        "kind": track.kind,
        "interpolation": track.interpolation,
        "loop": track.loop,
        "times": times.tolist(),
    }
    if track.interpolation in interp.TANGENT_INTERPOLATIONS:  # the keys' own tangents
        in_tangents, out_tangents = track.tangents
        record["values"] = values.tolist()
        record["in_tangents"] = np.asarray(in_tangents, float).reshape(values.shape).tolist()
        record["out_tangents"] = np.asarray(out_tangents, float).reshape(values.shape).tolist()
    elif track.kind == "rotation":
        aligned = interp.align_quaternions(values)
        record["values"] = aligned.tolist()
        record["controls"] = interp.squad_controls(aligned).tolist()
    else:
        record["values"] = values.tolist()
        record["tangents"] = interp.catmull_rom_tangents(times, values).tolist()
    return record


def export_scene(scene, camera: Camera, size: tuple[int, int], samples: int = 0,
                 colorspace: str = "linear", tone_mapping: str | None = None) -> dict:  # fmt: skip
    """The page's data for ``scene`` seen by ``camera`` (see the module docstring)."""
    exporter = SceneExporter(scene, camera, colorspace, tone_mapping)
    exporter.add_node(scene, -1)
    if id(camera) not in exporter.node_index:  # a camera outside the scene: its own chain
        chain = []
        node = camera
        while node is not None and id(node) not in exporter.node_index:
            chain.append(node)
            node = node.parent
        parent = -1 if node is None else exporter.node_index[id(node)]
        for link in reversed(chain):
            _add_alone(exporter, link, parent)
            parent = exporter.node_index[id(link)]
    chain = getattr(scene, "effects", None)
    if not isinstance(chain, PostChain):
        chain = PostChain()  # the renderer's default settings
    effects = {
        "outlines": bool(chain.outlines),
        "fog": bool(chain.fog),
        "depth_threshold": float(chain.depth_threshold),
        "crease_angle": float(chain.crease_angle),
    }
    fog = exporter.fog(getattr(scene, "fog", None))
    tracks = exporter.tracks()
    duration = scene.duration
    ends = [max(t["times"]) for t in tracks]
    end = float(duration) if duration else max(ends, default=0.0)
    if exporter.dynamics and end <= 0.0:
        end = DEFAULT_SECONDS  # a simulation plays for a while even with nothing keyed
    exporter.finish_dynamics(end)
    exporter.finish_geometries()
    exporter.finish_skins()
    exporter.finish_points()
    unrolled_counts = exporter.unroll_light_loops()
    shadows = add_shadows(exporter, unrolled_counts)  # after the programs and their loops
    return {
        "size": [int(size[0]), int(size[1])],
        "samples": int(samples),
        "colorspace": colorspace,
        "tone_mapping": tone_mapping,
        "hdr": exporter.hdr,
        "environment_lights": exporter.environment_lights,
        "brdf_lut": None if exporter.brdf_lut is None else brdf_lut_record(exporter.brdf_lut, blob),
        "background": exporter.nodes[0]["background"],
        "duration": None if duration is None else float(duration),
        "animation_end": end,
        "camera": exporter.node_index[id(camera)],
        "nodes": exporter.nodes,
        "geometries": exporter.geometries,
        "morphs": exporter.morphs,
        "texture_units": {k: TEXTURE_UNITS[k] for k in ("joint_matrices", "morph_deltas")},
        "materials": exporter.materials,
        "textures": exporter.textures,
        "cubes": exporter.cubes,
        "skybox": exporter.skybox,
        "outlines": exporter.outlines,
        "fogs": exporter.fogs,
        "fog": fog,
        "effects": effects,
        "tracks": tracks,
        "programs": exporter.programs,
        "attribute_locations": attribute_locations(exporter.programs),
        "light_layout": {"texels": LIGHT_TEXELS, "offsets": dict(LIGHT_OFFSETS)},
        "lights_per_row": LIGHTS_PER_ROW,
        "lights_in_texture": exporter.lights_in_texture,
        "light_block_capacity": LIGHT_BLOCK_CAPACITY,
        "unrolled_light_counts": unrolled_counts,
        "shadows": shadows,
        "infinite_range": INFINITE_RANGE,
        "range_threshold": AUTOMATIC_RANGE_THRESHOLD,
        "warnings": exporter.warnings,
    }


def _add_alone(exporter: SceneExporter, node, parent: int) -> None:
    """Add ``node`` without its children: a link of a camera's chain outside the scene."""
    record = exporter.node_record(node, parent, True)
    if isinstance(node, Camera):
        record["camera"] = camera_record(node)
    exporter.nodes.append(record)
