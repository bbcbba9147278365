"""glTF node animations as luciole tracks.

Each channel (a node's ``translation``, ``rotation`` or ``scale``, sampled LINEAR, STEP or
CUBICSPLINE) becomes a :class:`~luciole.animation.Track` of the luciole object that stands for
the node: ``"linear"`` (slerp on the shorter arc for rotations, as the specification's), ``"step"``
and ``"cubicspline"`` (Hermite with the file's tangents, quaternions normalized). As in
three.js, an animation is a clip that lasts until its last key and loops as a whole: with
``loop=True`` every track gets keys at 0 and at the clip's end holding its first and last
values (what glTF shows before and after a channel's keys) and loops with ``"repeat"``, so
clips of different lengths loop each at their own period.

A ``weights`` channel (morph targets) becomes a ``morph_weights`` track of each mesh of
the node that has morph targets, its keys reshaped to one weight per target.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from luciole.animation.track import Track
from luciole.errors import AnimationError
from luciole.io.gltf.accessors import read_accessor
from luciole.io.gltf.document import Document

_INTERPOLATIONS = {"LINEAR": "linear", "STEP": "step", "CUBICSPLINE": "cubicspline"}
_PATH_TYPES = {"translation": "VEC3", "rotation": "VEC4", "scale": "VEC3", "weights": "SCALAR"}
#: luciole's transforms refuse a zero scale (Blender animates scale to 0 to hide objects):
#: smaller factors become this, keeping their sign.
MIN_SCALE = 1e-6


@dataclass
class Animation:
    """One glTF animation: its name, its length in seconds and the tracks it created."""

    name: str
    duration: float
    tracks: list[Track] = field(default_factory=list)


def select_animations(doc: Document, which) -> list[int]:
    """The indices of the animations to apply: ``"all"``, ``None`` (none), an index or a name."""
    count = len(doc.gltf.animations or [])
    if which is None or which is False:
        return []
    if which == "all" or which is True:
        return list(range(count))
    if isinstance(which, int) and not isinstance(which, bool):
        if not 0 <= which < count:
            raise doc.error("animations", f"no animation {which}: the file has {count}")
        return [which]
    names = [a.name for a in doc.gltf.animations or []]
    if which in names:
        return [names.index(which)]
    known = ", ".join(repr(n) for n in names if n) or "none with a name"
    raise doc.error("animations", f"no animation named {which!r} (the file has: {known})")


def build_animation(doc: Document, index: int, objects: dict, taken: set, loop: bool,
                    morphed: dict | None = None):  # fmt: skip
    """Tracks for ``animations[index]`` on ``objects`` (node index -> luciole node);
    ``morphed`` maps node indices to their meshes with morph targets (``weights`` channels).

    ``taken`` holds the (node, path) pairs animated already: a second channel on one of them
    (in this animation or an earlier one) is skipped with a warning, the first one wins.
    """
    spec = doc.item("animations", index, "animations")
    here = f"animations[{index}]"
    name = spec.name or f"animation{index}"
    channels = []
    for number, channel in enumerate(spec.channels or []):
        where = f"{here}.channels[{number}]"
        target = channel.target
        if target is None or target.path is None:
            raise doc.error(where, "a channel needs a target with a path")
        if target.path not in _PATH_TYPES:
            raise doc.error(f"{where}.target.path", f"unknown path {target.path!r}")
        if target.node is None:
            continue  # animates something an extension names; nothing luciole knows
        doc.item("nodes", target.node, f"{where}.target.node")
        if target.node not in objects:
            continue  # a node of another scene
        if (target.node, target.path) in taken:
            doc.warn(where, f"nodes[{target.node}].{target.path} is animated already; skipped")
            continue
        if target.path == "weights" and not (morphed or {}).get(target.node):
            doc.warn(where, f"nodes[{target.node}] has no morph targets; weights skipped")
            continue
        sampler = _sampler(doc, spec, channel.sampler, f"{where}.sampler")
        width = 1 if target.path != "weights" else _target_count(doc, morphed[target.node], where)
        keys = _keys(doc, sampler, _PATH_TYPES[target.path],
                     f"{here}.samplers[{channel.sampler}]", width)  # fmt: skip
        taken.add((target.node, target.path))
        channels.append((where, target, keys))
    duration = max((float(keys[0][-1]) for _, _, keys in channels), default=0.0)
    animation = Animation(name, duration)
    for where, target, (times, values, tangents, mode) in channels:
        if target.path == "scale":
            values = _nonzero_scale(values)
        if loop and duration > 0:
            times, values, tangents = _pad(times, values, tangents, duration)
        node = objects[target.node]
        label = f"{name}: {node.name or f'nodes[{target.node}]'}.{target.path}"
        owners = [node] if target.path != "weights" else morphed[target.node]
        prop = target.path if target.path != "weights" else "morph_weights"
        for owner in owners:
            try:
                track = Track(owner, prop, times, values, mode, "repeat" if loop else "hold",
                              name=label, tangents=tangents)  # fmt: skip
            except AnimationError as exc:
                raise doc.error(where, str(exc)) from None
            owner.add_track(track)
            animation.tracks.append(track)
    return animation


def _target_count(doc, meshes, where) -> int:
    """The number of morph targets of a node's primitives (the same for all, glTF says)."""
    count = meshes[0].geometry.morph_target_count
    if any(m.geometry.morph_target_count != count for m in meshes):
        raise doc.error(where, "the node's primitives have different numbers of morph targets")
    return count


def _sampler(doc, spec, index, where):
    samplers = spec.samplers or []
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(samplers):
        raise doc.error(
            where, f"index {index!r} is out of range: the animation has {len(samplers)} samplers"
        )
    return samplers[index]


def _keys(doc, sampler, value_type, where, width=1):
    """Key times, values, tangents (CUBICSPLINE) and luciole's interpolation name;
    ``width`` elements of the output make one value (a weight per morph target)."""
    mode = _INTERPOLATIONS.get(sampler.interpolation or "LINEAR")
    if mode is None:
        raise doc.error(
            f"{where}.interpolation",
            f"expected LINEAR, STEP or CUBICSPLINE, got {sampler.interpolation!r}",
        )
    times = read_accessor(doc, sampler.input, f"{where}.input", types=("SCALAR",))[:, 0]
    times = times.astype(np.float64)
    output = read_accessor(doc, sampler.output, f"{where}.output", types=(value_type,))
    output = output.astype(np.float64)
    per_key = 3 if mode == "cubicspline" else 1
    if len(output) != per_key * len(times) * width:
        expected = (
            f"3 x {len(times)} (in-tangent, value, out-tangent)" if per_key == 3 else len(times)
        )
        if width > 1:
            expected = f"{expected} x {width} (a weight per morph target)"
        raise doc.error(
            f"{where}.output",
            f"{len(output)} values for {len(times)} key times; expected {expected}",
        )
    if len(times) == 0:
        raise doc.error(f"{where}.input", "an animation sampler needs at least one key")
    if width > 1 or value_type == "SCALAR":
        output = output.reshape(-1, width * output.shape[1])
    if per_key == 1:
        return times, output, None, mode
    triples = output.reshape(len(times), 3, -1)
    return times, triples[:, 1], (triples[:, 0], triples[:, 2]), mode


def _nonzero_scale(values: np.ndarray) -> np.ndarray:
    sign = np.where(values < 0, -1.0, 1.0)
    return np.where(np.abs(values) < MIN_SCALE, sign * MIN_SCALE, values)


def _pad(times, values, tangents, duration):
    """Keys at 0 and ``duration`` holding the first and last values (zero tangents)."""
    before, after = times[0] > 0.0, times[-1] < duration
    if not (before or after):
        return times, values, tangents
    parts_t, parts_v = [times], [values]
    zero = np.zeros((1, values.shape[1]))
    if before:
        parts_t.insert(0, [0.0])
        parts_v.insert(0, values[:1])
    if after:
        parts_t.append([duration])
        parts_v.append(values[-1:])
    if tangents is not None:
        # the held spans are flat: the first key's in-tangent and the last key's
        # out-tangent (which glTF never uses) become 0 with the padding keys'
        in_tangents, out_tangents = (t.copy() for t in tangents)
        if before:
            in_tangents[0] = 0.0
        if after:
            out_tangents[-1] = 0.0
        tangents = tuple(
            np.concatenate(([zero] if before else []) + [t] + ([zero] if after else []))
            for t in (in_tangents, out_tangents)
        )
    return np.concatenate(parts_t), np.concatenate(parts_v), tangents
