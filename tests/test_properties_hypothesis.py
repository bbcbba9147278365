"""Property-based tests: random scene files and constructor arguments end in a result or a
luciole error, never another exception.

``make test`` runs 2,460 cases (derandomized, so every run tries the same ones, in about 8 s).
The long run multiplies every count; 45 gives 110,700 cases, random each time (about 6 min
on 2 cores)::

    LUCIOLE_HYPOTHESIS_SCALE=45 .venv/bin/python -m pytest -q -p no:cacheprovider \\
        tests/test_properties_hypothesis.py
"""

from __future__ import annotations

import json
import math
import os
import re
import warnings

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import luciole as lc
from luciole.errors import LucioleError, LucioleWarning
from luciole.io.scene_file import loads_scene

SCALE = float(os.environ.get("LUCIOLE_HYPOTHESIS_SCALE", "1"))


def cases(count: int):
    """Settings for ``count`` cases (times the scale); reproducible unless scaled up."""
    return settings(
        max_examples=max(1, int(count * SCALE)),
        deadline=None,
        database=None,
        derandomize=SCALE == 1,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )


def outcome(call):
    """Run ``call``; a luciole error is a valid outcome, anything else fails the test."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LucioleWarning)
        try:
            return call()
        except LucioleError as error:
            assert str(error), "a luciole error must say something"
            return error


# -- values ------------------------------------------------------------------------------------
FLOATS = st.one_of(
    st.floats(-10, 10),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-7, 1e-300, 3.5e38, -1e39, 1e300, 1e308, 180.0, 90.0, 1.0]),
)
INTS = st.one_of(st.integers(-3, 40), st.sampled_from([2**31, 2**63 - 1, -(2**63), 10**7]))
SCALARS = st.one_of(FLOATS, INTS, st.booleans(), st.text(max_size=8))
VECTORS = st.lists(st.one_of(FLOATS, INTS), min_size=0, max_size=5)
VALUES = st.one_of(
    SCALARS,
    VECTORS,
    st.lists(VECTORS, max_size=4),
    st.dictionaries(st.sampled_from(["angle", "axis", "euler", "order"]), SCALARS | VECTORS),
)

# -- scene-file documents: the schema's vocabulary, random values ------------------------------
NODE_KEYS = ["name", "parent", "visible", "translation", "rotation", "scale", "matrix",
             "geometry", "material", "direction", "position", "constant", "linear",
             "quadratic", "inner_angle", "outer_angle", "ambient", "diffuse", "specular",
             "enabled", "fov", "height", "near", "far", "target", "up", "outline", "range",
             "projection", "geometry_scale", "children", "colour"]  # fmt: skip
NODE_TYPES = ["group", "mesh", "directional", "point", "spot", "camera", "lamp"]
PRIMITIVES = ["plane", "box", "sphere", "cylinder", "cone", "torus", "monkey", "teapot"]
GEOMETRY_KEYS = ["width", "height", "depth", "radius", "segments", "rings", "caps", "cap",
                 "width_segments", "depth_segments", "major_radius", "minor_radius",
                 "major_segments", "minor_segments"]  # fmt: skip
MATERIAL_KEYS = ["type", "preset", "ambient", "diffuse", "specular", "shininess", "side",
                 "texture", "steps", "bands", "alpha_cutoff"]  # fmt: skip


def small_counts(key: str):
    """Segment counts small enough to build, or so large they are refused at once."""
    if "segments" in key or key == "rings":
        return st.one_of(st.integers(1, 24), st.integers(-2, 24), st.integers(10**7, 10**12),
                         SCALARS)  # fmt: skip
    return st.one_of(st.floats(0.1, 5), st.floats(0.1, 5), VALUES)


@st.composite
def geometries(draw, wild: bool = True):
    if wild and draw(st.integers(0, 9)) == 0:
        return {"file": draw(st.sampled_from(["missing.obj", "x.stl", ".", "a.gltf", ""]))}
    name = draw(st.sampled_from(PRIMITIVES))
    table = {"primitive": name}
    function = getattr(lc.geometry, name, None)
    own = [k for k in GEOMETRY_KEYS if function and k in function.__code__.co_varnames]
    if not wild and not own:
        return {"primitive": "box"}
    pool = own if own and (not wild or draw(st.integers(0, 4))) else GEOMETRY_KEYS
    for key in draw(st.lists(st.sampled_from(pool), max_size=3, unique=True)):
        table[key] = draw(small_counts(key) if wild else plausible_count(key))
    return table


def plausible_count(key: str):
    if "segments" in key or key == "rings":
        return st.integers(3, 16)
    if key in ("caps", "cap"):
        return st.booleans()
    return st.floats(0.1, 2) if key != "major_radius" else st.floats(2.5, 4)


@st.composite
def materials(draw, wild: bool = True):
    if not wild:
        keys = draw(st.lists(st.sampled_from(["ambient", "diffuse", "specular"]), unique=True))
        table = {k: draw(PLAUSIBLE[k]) for k in keys}
        if draw(st.booleans()):
            table["shininess"] = draw(st.floats(1, 128))
        return table
    table = {}
    for key in draw(st.lists(st.sampled_from(MATERIAL_KEYS), max_size=4, unique=True)):
        if key == "type":
            table[key] = draw(st.sampled_from(["phong", "toon", "cartoon_texture", "pbr"]))
        elif key == "preset":
            table[key] = draw(st.sampled_from(["gold", "pearl", "bronze", "nope"]))
        elif key == "texture":
            table[key] = draw(st.sampled_from([{"checker": 4}, {"checker": 0}, {"file": "no.png"},
                                               "x"]))  # fmt: skip
        else:
            table[key] = draw(VALUES)
    return table


COMMON = ["name", "parent", "visible", "translation", "rotation", "scale", "children"]
LIGHT = ["ambient", "diffuse", "specular", "enabled"]
TYPE_KEYS = {
    "group": COMMON,
    "mesh": [*COMMON, "geometry", "material", "geometry_scale", "outline"],
    "directional": [*COMMON, *LIGHT, "direction"],
    "point": [*COMMON, *LIGHT, "position", "constant", "linear", "quadratic", "range"],
    "spot": [*COMMON, *LIGHT, "position", "direction", "inner_angle", "outer_angle", "linear"],
    "camera": [*COMMON, "fov", "near", "far", "position", "target", "up", "projection"],
    "lamp": COMMON,
}
UNIT = st.floats(0, 1)
VEC3 = st.lists(st.floats(-20, 20), min_size=3, max_size=3)
PLAUSIBLE = {
    "translation": VEC3, "position": VEC3, "target": VEC3, "direction": VEC3,
    "up": st.just([0, 1, 0]), "scale": st.floats(0.1, 3) | VEC3, "geometry_scale": VEC3,
    "rotation": st.fixed_dictionaries({"angle": st.floats(-360, 360), "axis": VEC3}),
    "ambient": UNIT, "diffuse": UNIT | st.lists(UNIT, min_size=3, max_size=3), "specular": UNIT,
    "constant": st.floats(0, 2), "linear": st.floats(0, 2), "quadratic": st.floats(0, 1),
    "inner_angle": st.floats(1, 45), "outer_angle": st.floats(1, 90), "fov": st.floats(1, 170),
    "near": st.floats(0.01, 1), "far": st.floats(2, 500), "visible": st.booleans(),
    "enabled": st.booleans(), "range": st.floats(0, 100) | st.just("auto"),
    "outline": st.fixed_dictionaries({"width": st.floats(0, 4)}),
    "projection": st.sampled_from(["perspective", "orthographic"]),
}  # fmt: skip


def node_value(draw, key: str, depth: int, wild: bool):
    if key == "geometry":
        return draw(geometries(wild))
    if key == "material":
        names = ["gold", "m0", "nope"] if wild else ["gold", "pearl"]
        return draw(st.one_of(materials(wild), st.sampled_from(names)))
    if key == "children":
        count = draw(st.integers(0, 2 if depth < 3 else 0))
        return [draw(nodes(depth + 1, wild)) for _ in range(count)]
    if key in ("name", "parent"):
        return draw(st.sampled_from(["a", "b", "c", "", "a"] if wild else ["a", "b", "c"]))
    if key in PLAUSIBLE and (not wild or draw(st.integers(0, 3))):
        return draw(PLAUSIBLE[key])
    return draw(VALUES)


@st.composite
def nodes(draw, depth: int = 0, wild: bool = True):
    kinds = NODE_TYPES if wild else NODE_TYPES[:-1]
    kind = draw(st.sampled_from(kinds))
    table = {"type": kind}
    pool = TYPE_KEYS[kind] if not wild or draw(st.integers(0, 4)) else NODE_KEYS
    if not wild:
        pool = [k for k in pool if k not in ("parent", "name", "rotation")]
    for key in draw(st.lists(st.sampled_from(pool), max_size=5, unique=True)):
        table[key] = node_value(draw, key, depth, wild)
    if kind == "mesh" and "geometry" not in table and (not wild or draw(st.integers(0, 3))):
        table["geometry"] = draw(geometries(wild))
    return table


SECTION_KEYS = {
    "scene": ["background", "duration"],
    "render": ["size", "width", "height", "samples", "colorspace"],
    "camera": ["type", "fov", "height", "position", "target", "up", "near", "far", "node"],
    "fog": ["mode", "color", "near", "far", "density", "level", "absorption"],
}


SECTION_VALUES = {
    "background": UNIT, "duration": st.floats(0.5, 8), "samples": st.sampled_from([0, 2, 4]),
    "colorspace": st.sampled_from(["linear", "srgb"]), "width": st.integers(1, 64),
    "height": st.integers(1, 64), "type": st.sampled_from(["perspective", "orthographic"]),
    "fov": st.floats(5, 120), "position": VEC3, "target": VEC3, "up": st.just([0, 1, 0]),
    "near": st.floats(0.05, 1), "far": st.floats(5, 500), "node": st.just("a"),
    "mode": st.sampled_from(["linear", "exp", "exp2", "underwater"]), "color": UNIT,
    "density": st.floats(0, 1), "level": st.floats(-5, 5), "absorption": VEC3,
    "height_": st.floats(1, 20),
}  # fmt: skip


@st.composite
def documents(draw) -> dict:
    """A scene file: one in three "wild" (any value anywhere), else plausible values."""
    wild = draw(st.integers(0, 2)) == 0
    doc: dict = {}
    for section in draw(st.lists(st.sampled_from(list(SECTION_KEYS)), max_size=3, unique=True)):
        keys = draw(st.lists(st.sampled_from(SECTION_KEYS[section]), max_size=3, unique=True))
        if not wild:
            keys = [k for k in keys if k not in ("size", "node", "width", "height")]
            if section == "camera" and "type" in keys:
                keys = [k for k in keys if k not in ("fov", "height")]
            if section == "fog":
                keys = [k for k in keys if k not in ("level", "absorption", "mode")]
            doc[section] = {k: draw(SECTION_VALUES[k]) for k in keys}
            continue
        doc[section] = {
            k: draw(st.sampled_from(["8x6", "0x1", "16385x2", "abc", "4x4"]))
            if k == "size"
            else draw(st.integers(-1, 70) | VALUES)
            if k == "samples"
            else draw(VALUES)
            for k in keys
        }
    if draw(st.booleans()):
        doc["materials"] = {"m0": draw(materials(wild))}
    doc["node"] = draw(st.lists(nodes(0, wild), max_size=4))
    if draw(st.integers(0, 4)) == 0:
        doc["animation"] = [{
            "node": draw(st.sampled_from(["a", "b"])),
            "property": draw(st.sampled_from(["diffuse", "linear", "position", "inner_angle",
                                              "fov", "nope"])),
            "times": draw(st.lists(st.one_of(FLOATS, INTS), max_size=4)),
            "values": draw(st.lists(VALUES, max_size=4)),
        }]  # fmt: skip
    if wild and draw(st.integers(0, 6)) == 0:
        doc[draw(st.sampled_from(["nodes", "effects", "Scene"]))] = draw(VALUES)
    return doc


def toml(value) -> str:
    """``value`` as a TOML value (inline tables and arrays only)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value) if -(2**63) <= value < 2**63 else json.dumps(str(value))
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(value).replace("inf", "inf")
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml(v) for v in value) + "]"
    return "{" + ", ".join(f"{key(k)} = {toml(v)}" for k, v in value.items()) + "}"


def key(name: str) -> str:
    return name if re.fullmatch(r"[A-Za-z0-9_-]+", name) else json.dumps(name)


def document_text(doc: dict) -> str:
    return "".join(f"{key(k)} = {toml(v)}\n" for k, v in doc.items())


@given(documents())
@cases(500)
def test_random_scene_files_load_or_raise_a_scene_file_error(doc):
    result = outcome(lambda: loads_scene(document_text(doc), path="random.toml"))
    if isinstance(result, LucioleError):
        assert isinstance(result, lc.SceneFileError) and str(result).startswith("random.toml")
    else:
        assert isinstance(result.scene, lc.Scene)


TOML_PIECES = st.sampled_from(["[[node]]\n", "[render]\n", "type = ", '"mesh"', "= ", "[",
                               "]", "{", "}", "\n", "1e400", "nan", '"\\u0000"', "\ufeff",
                               "[[node.children]]\n", "x.y = 1\n", "\x00", "'''", "#"])  # fmt: skip


@given(st.one_of(st.text(max_size=200), st.lists(TOML_PIECES, max_size=30).map("".join)))
@cases(300)
def test_random_text_loads_or_raises_a_scene_file_error(text):
    result = outcome(lambda: loads_scene(text, path="t.toml"))
    assert not isinstance(result, LucioleError) or isinstance(result, lc.SceneFileError)


@given(documents())
@cases(60)
def test_random_scene_files_render_or_raise(doc):
    loaded = outcome(lambda: loads_scene(document_text(doc), path="random.toml"))
    if isinstance(loaded, LucioleError):
        return
    image = outcome(lambda: loaded.render(8, 6, time=0.25))
    assert isinstance(image, LucioleError) or image.shape == (6, 8, 3)


# -- public constructors -------------------------------------------------------------------------
# Wrong values must give luciole errors; wrong keyword names are Python's TypeError, as for
# any function, so each class is called with the names it accepts (its own and Node's).
NODE_KWARGS = ["name", "translation", "rotation", "scale", "matrix", "visible"]


def accepted(cls, names) -> list[str]:
    import inspect

    own = [n for c in cls.__mro__ if "__init__" in vars(c)
           for n in inspect.signature(c.__init__).parameters]  # fmt: skip
    takes_node = issubclass(cls, lc.Node)
    return [n for n in names if n in own or (takes_node and n in NODE_KWARGS)]


def keywords(names, cls=None):
    names = accepted(cls, names) if cls is not None else names
    return st.dictionaries(st.sampled_from(names), VALUES, max_size=len(names))


LIGHT_KEYS = ["ambient", "diffuse", "specular", "direction", "position", "constant",
              "linear", "quadratic", "inner_angle", "outer_angle", "name", "translation",
              "scale"]  # fmt: skip
CAMERA_KEYS = ["position", "target", "up", "near", "far", "aspect", "fov", "height",
               "rotation", "scale"]  # fmt: skip


@given(
    st.sampled_from([lc.DirectionalLight, lc.PointLight, lc.SpotLight]).flatmap(
        lambda cls: st.tuples(st.just(cls), keywords(LIGHT_KEYS, cls))
    )
)
@cases(300)
def test_lights(case):
    cls, kwargs = case
    outcome(lambda: cls(**kwargs))


@given(
    st.sampled_from([lc.PerspectiveCamera, lc.OrthographicCamera]).flatmap(
        lambda cls: st.tuples(st.just(cls), keywords(CAMERA_KEYS, cls))
    )
)
@cases(300)
def test_cameras(case):
    cls, kwargs = case
    camera = outcome(lambda: cls(**kwargs))
    if not isinstance(camera, LucioleError):
        outcome(lambda: camera.projection_matrix(1.5))
        outcome(lambda: camera.view_matrix)


MATERIAL_KWARGS = ["ambient", "diffuse", "specular", "shininess", "side", "steps", "bands",
                   "alpha_cutoff", "rim", "name", "texture", "opacity"]  # fmt: skip
EFFECT_KWARGS = ["mode", "color", "near", "far", "density", "level", "absorption",
                 "scatter_color", "width", "method", "fog_background", "above"]  # fmt: skip


@given(
    st.sampled_from([lc.PhongMaterial, lc.ToonMaterial, lc.CartoonTextureMaterial]).flatmap(
        lambda cls: st.tuples(st.just(cls), keywords(MATERIAL_KWARGS, cls))
    )
)
@cases(300)
def test_materials(case):
    cls, kwargs = case
    outcome(lambda: cls(**kwargs))


@given(
    st.sampled_from([lc.Fog, lc.UnderwaterFog, lc.Outline]).flatmap(
        lambda cls: st.tuples(st.just(cls), keywords(EFFECT_KWARGS, cls))
    )
)
@cases(200)
def test_effects(case):
    cls, kwargs = case
    outcome(lambda: cls(**kwargs))


@given(st.sampled_from(PRIMITIVES[:-1]), st.data())
@cases(200)
def test_primitives(name, data):
    function = getattr(lc.geometry, name)
    names = [k for k in GEOMETRY_KEYS if k in function.__code__.co_varnames]
    kwargs = {k: data.draw(small_counts(k), label=k)
              for k in data.draw(st.lists(st.sampled_from(names or ["width"]), unique=True))
              if names}  # fmt: skip
    geometry = outcome(lambda: function(**kwargs))
    if not isinstance(geometry, LucioleError):
        assert np.isfinite(geometry.positions).all() and geometry.triangle_count > 0


@given(
    st.one_of(
        st.tuples(st.integers(0, 5), st.integers(0, 5), st.sampled_from([1, 2, 3, 4, 5])).map(
            lambda s: np.zeros(s, np.uint8)
        ),
        st.sampled_from([np.zeros((2, 2, 3), np.float32), np.full((1, 1, 4), 300), "no.png", 3]),
    ),
    keywords(["wrap", "filter", "colorspace", "border_color", "uv_scale", "uv_offset"]),
)
@cases(100)
@example(np.zeros((1, 1, 3), np.uint8), {"uv_scale": []})  # found by the long run
@example(np.zeros((1, 1, 3), np.uint8), {"uv_offset": ""})
def test_textures(source, kwargs):
    outcome(lambda: lc.Texture(source, **kwargs))


@given(
    st.one_of(VECTORS, st.lists(st.lists(FLOATS, min_size=3, max_size=3), max_size=6)),
    st.one_of(
        st.none(), st.lists(st.lists(st.integers(-1, 7), min_size=3, max_size=3), max_size=3)
    ),  # fmt: skip
    keywords(NODE_KWARGS),
)
@cases(200)
def test_geometry_and_nodes(positions, indices, kwargs):
    outcome(lambda: lc.geometry.Geometry(positions, indices=indices))
    node = outcome(lambda: lc.Node(**kwargs))
    if not isinstance(node, LucioleError):
        assert np.isfinite(node.world_matrix).all()
