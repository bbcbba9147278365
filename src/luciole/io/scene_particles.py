"""Scene-file nodes for points, emitters, lines and dynamic systems (an extension)::

    [[node]]
    type = "points"
    positions = "stars.npy"             # an (N, 3) .npy file beside the scene file, or inline
    colors = [1.0, 0.9, 0.6]            # one colour, (N, 3) / (N, 4) inline or a .npy file
    sizes = 3                           # one number or (N,)
    size_space = "screen"               # "screen" (pixels) or "world"
    shape = "circle"                    # "square" or "circle"
    blending = "additive"               # "normal" or "additive"
    sprite = "spark.png"                # a texture, as for materials
    object_id = 7

    [[node]]
    type = "emitter"                    # lc.ParticleEmitter: every keyword of the API
    rate = 200
    lifetime = 1.5
    velocity = [0, 4, 0]
    spread = 20
    gravity = [0, -9.81, 0]

    [[node]]
    type = "lines"
    points = [[0, 0, 0], [1, 0, 0], [1, 1, 0]]
    width = 2
    segments = false

    [[node]]
    type = "dynamics"                   # lc.dynamics.DynamicSystem
    dt = 0.005
    material = "rubber"
    particles = { positions = "balls.npy", velocities = [[0, 0, 0]], masses = 1, radii = 0.1 }
    gravity = [0, -9.81, 0]
    damping = 0.1
    springs = { pairs = [[0, 1], [1, 2]], stiffness = 50, damping = 0.5 }
    planes = [{ point = [0, 0, 0], normal = [0, 1, 0], restitution = 0.8 }]
    particle_collisions = 0.9           # restitution between particles (absent: none)

Arrays are nested lists or a path to a ``.npy`` file, relative to the scene file.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import PlainValidator

from luciole.io import scene_schema as schema
from luciole.io.scene_build import BuildContext, _node_kwargs, build_node, given_keys
from luciole.io.scene_schema import Spec
from luciole.io.scene_stylized import TextureRef, build_texture
from luciole.io.scene_values import Colour, Flag, Number, Vec3, describe, fail, integer
from luciole.scene import Lines, ParticleEmitter, Points


def _array(value: Any):
    """A number, nested lists of numbers, or a ``.npy`` path (read when the node is built)."""
    if isinstance(value, str):
        if not value.endswith(".npy"):
            fail(f"expected numbers or a path to a .npy file, got {describe(value)}")
        return value
    if isinstance(value, bool):
        fail(f"expected numbers, got {describe(value)}")
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        fail(f"expected numbers or nested lists of numbers, got {describe(value)}")
    return array


Array = Annotated[Any, PlainValidator(_array)]
SizeSpace = Literal["screen", "world"]
Shape = Literal["square", "circle"]
Blending = Literal["normal", "additive"]
Sort = Literal["none", "back_to_front"]


class PointStyleSpec(schema.NodeSpec):
    size_space: SizeSpace | None = None
    shape: Shape | None = None
    blending: Blending | None = None
    sort: Sort | None = None
    opacity: Number | None = None
    soft: Number | None = None
    sprite: TextureRef | None = None
    object_id: integer(1) | None = None


class PointsNodeSpec(PointStyleSpec):
    """``type = "points"``: a :class:`luciole.Points`."""

    type: Literal["points"]
    positions: Array
    colors: Array | None = None
    sizes: Array | None = None


class EmitterNodeSpec(PointStyleSpec):
    """``type = "emitter"``: a :class:`luciole.ParticleEmitter`."""

    type: Literal["emitter"]
    rate: Number
    lifetime: Number
    velocity: Vec3 | None = None
    spread: Number | None = None
    speed_spread: Number | None = None
    gravity: Vec3 | None = None
    emit_radius: Number | None = None
    size: Number | None = None
    size_end: Number | None = None
    color: Colour | None = None
    color_end: Colour | None = None
    opacity_end: Number | None = None
    seed: integer(0) | None = None
    max_particles: integer(1) | None = None
    start: Number | None = None


class LinesNodeSpec(schema.NodeSpec):
    """``type = "lines"``: a :class:`luciole.Lines`."""

    type: Literal["lines"]
    points: Array
    colors: Array | None = None
    width: Number | None = None
    segments: Flag = False
    object_id: integer(1) | None = None


class ParticlesSpec(Spec):
    positions: Array
    velocities: Array | None = None
    masses: Array | None = None
    radii: Array | None = None
    fixed: Any = False


class SpringsSpec(Spec):
    pairs: Array
    stiffness: Array
    rest_length: Array | None = None
    damping: Array | None = None


class PlaneSpec(Spec):
    point: Vec3 = (0.0, 0.0, 0.0)
    normal: Vec3 = (0.0, 1.0, 0.0)
    restitution: Number = 1.0
    friction: Number = 0.0


class DynamicsNodeSpec(schema.NodeSpec):
    """``type = "dynamics"``: a :class:`luciole.dynamics.DynamicSystem`."""

    type: Literal["dynamics"]
    dt: Number | None = None
    material: schema.MaterialRef | None = None
    sphere_segments: integer(3) | None = None
    particles: ParticlesSpec
    gravity: Vec3 | None = None
    damping: Number | None = None
    springs: list[SpringsSpec] | SpringsSpec | None = None
    planes: list[PlaneSpec] = []
    particle_collisions: Number | None = None


def _values(ctx: BuildContext, value, loc: tuple):
    """An inline array as it is, or the array of a .npy file beside the scene file."""
    if not isinstance(value, str):
        return value
    path = Path(ctx.base_dir) / value
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise ctx.error(loc, f"cannot read the array file {str(path)!r}: {exc}") from None


def _style(spec, ctx, loc) -> dict:
    style = given_keys(spec, "size_space", "shape", "blending", "sort", "opacity", "soft",
                       "object_id")  # fmt: skip
    if spec.sprite is not None:
        style["sprite"] = build_texture(spec.sprite, ctx, (*loc, "sprite"))
    return style


@build_node.register
def _points(spec: PointsNodeSpec, ctx: BuildContext, loc: tuple):
    arrays = {k: _values(ctx, getattr(spec, k), (*loc, k)) for k in ("positions", "colors")}
    sizes = 4.0 if spec.sizes is None else _values(ctx, spec.sizes, (*loc, "sizes"))
    with ctx.api(loc, spec.model_fields_set):
        return Points(arrays["positions"], arrays["colors"], sizes, **_style(spec, ctx, loc),
                      **_node_kwargs(spec))  # fmt: skip


@build_node.register
def _emitter(spec: EmitterNodeSpec, ctx: BuildContext, loc: tuple):
    keys = given_keys(spec, "velocity", "spread", "speed_spread", "gravity", "emit_radius",
                      "size", "size_end", "color", "color_end", "opacity_end", "seed",
                      "max_particles", "start")  # fmt: skip
    with ctx.api(loc, spec.model_fields_set):
        return ParticleEmitter(spec.rate, spec.lifetime, **keys, **_style(spec, ctx, loc),
                               **_node_kwargs(spec))  # fmt: skip


@build_node.register
def _lines(spec: LinesNodeSpec, ctx: BuildContext, loc: tuple):
    points = _values(ctx, spec.points, (*loc, "points"))
    colors = _values(ctx, spec.colors, (*loc, "colors"))
    with ctx.api(loc, spec.model_fields_set):
        return Lines(points, colors, segments=spec.segments,
                     **given_keys(spec, "width", "object_id"), **_node_kwargs(spec))  # fmt: skip


@build_node.register
def _dynamics(spec: DynamicsNodeSpec, ctx: BuildContext, loc: tuple):
    from luciole import dynamics

    material = ctx.material(spec.material, (*loc, "material")) if spec.material else None
    with ctx.api(loc, spec.model_fields_set):
        system = dynamics.DynamicSystem(material=material, **given_keys(
            spec, "dt", "sphere_segments"), **_node_kwargs(spec))  # fmt: skip
    p = spec.particles
    ploc = (*loc, "particles")
    values = {k: _values(ctx, getattr(p, k), (*ploc, k))
              for k in ("positions", "velocities", "masses", "radii")}  # fmt: skip
    with ctx.api(ploc):
        system.add_particles(values["positions"], values["velocities"],
                             1.0 if values["masses"] is None else values["masses"],
                             0.1 if values["radii"] is None else values["radii"],
                             fixed=p.fixed)  # fmt: skip
    with ctx.api(loc):
        if spec.gravity is not None:
            system.add_force(dynamics.Gravity(spec.gravity))
        if spec.damping is not None:
            system.add_force(dynamics.Damping(spec.damping))
    springs = spec.springs
    springs = [] if springs is None else springs if isinstance(springs, list) else [springs]
    for index, s in enumerate(springs):
        sloc = (*loc, "springs", index) if isinstance(spec.springs, list) else (*loc, "springs")
        pairs = np.asarray(_values(ctx, s.pairs, (*sloc, "pairs")))
        if pairs.ndim != 2 or pairs.shape[1] != 2 or np.any(pairs != np.round(pairs)):
            raise ctx.error((*sloc, "pairs"), "expected pairs of particle indices [[i, j], ...]")
        with ctx.api(sloc):
            system.add_force(dynamics.Spring(
                pairs[:, 0].astype(int), pairs[:, 1].astype(int),
                _values(ctx, s.stiffness, (*sloc, "stiffness")),
                None if s.rest_length is None else _values(ctx, s.rest_length, sloc),
                0.0 if s.damping is None else _values(ctx, s.damping, sloc)))  # fmt: skip
    for index, plane in enumerate(spec.planes):
        with ctx.api((*loc, "planes", index)):
            system.add_collision(
                dynamics.PlaneCollision(
                    plane.point, plane.normal, plane.restitution, plane.friction
                )
            )
    if spec.particle_collisions is not None:
        with ctx.api((*loc, "particle_collisions")):
            system.add_collision(dynamics.ParticleCollision(spec.particle_collisions))
    with ctx.api(loc):
        system._prepare()  # checks the spring indices against the particles
    return system


for _kind, _model in (("points", PointsNodeSpec), ("emitter", EmitterNodeSpec),
                      ("lines", LinesNodeSpec), ("dynamics", DynamicsNodeSpec)):  # fmt: skip
    schema.register_node_kind(_kind, _model)
