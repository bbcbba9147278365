"""A keyframe track: the keys of one property of one object, and its value at any time."""

from __future__ import annotations

import numpy as np

from luciole.animation import interpolation as interp
from luciole.animation.properties import (
    PropertySpec,
    canonical_property,
    check_accepted,
    object_label,
    resolve_property,
)
from luciole.errors import AnimationError
from luciole.math.vectors import FLOAT32_MAX

_INTERPOLATION_ALIASES = {"cubic": "smooth"}
#: the inherited and geometry-only transform of a node (see Track._transform_keys)
NODE_TRANSFORM_PROPERTIES = frozenset(
    f"{prefix}{part}"
    for prefix in ("", "geometry_")
    for part in ("translation", "rotation", "scale")
)


class Track:
    """The keys of one numeric property of one object.

    Parameters
    ----------
    target : object
        The object whose property is animated (a node, light, camera, material, scene...).
    property : str
        The property's name, e.g. ``"translation"``, ``"diffuse"``, ``"fov"``. A point
        light's or camera's ``"position"`` is an alias of ``"translation"``.
    times : sequence of float
        Key times in seconds, strictly increasing (a repeated time is an error).
    values : sequence
        One value per key, shaped like the property's current value: a number for a scalar
        property, ``d`` numbers for a vector (a single number is broadcast, as the colour
        setters do), a quaternion ``(x, y, z, w)`` for a rotation (normalized here).
    interpolation : {"linear", "step", "smooth", "cubic", "cubicspline"}, default "linear"
        See :mod:`luciole.animation.interpolation`; ``"cubic"`` is ``"smooth"``. For rotations
        ``"linear"`` is slerp on the shorter arc and ``"smooth"`` is squad. ``"cubicspline"``
        (glTF's CUBICSPLINE) is a Hermite spline through the keys with the ``tangents``
        given.
    loop : {"hold", "repeat", "pingpong"}, default "hold"
        What happens after the last key; before the first key the first value applies.
    name : str, optional
        Used in error messages; default ``"<object name or class>.<property>"``.
    tangents : (in_tangents, out_tangents), optional
        Each shaped like ``values`` (one per key, per second): the derivative arriving at and
        leaving each key, for ``interpolation="cubicspline"`` (and kept, unused, by the other
        interpolations). A track with tangents takes no more keys through :meth:`add_key`.

    Raises
    ------
    AnimationError
        Naming the track and the key: an unknown property, NaN or infinite times or values,
        key times not strictly increasing, a value of the wrong shape, a value the property
        rejects, or an unknown interpolation or loop mode.
    """

    def __init__(
        self,
        target,
        property: str,
        times=(),
        values=(),
        interpolation: str = "linear",
        loop: str = "hold",
        *,
        name: str | None = None,
        tangents=None,
    ):
        self._target = target
        self._spec: PropertySpec = resolve_property(target, canonical_property(target, property))
        self._name = name
        self._tangents_given = None
        self.loop = loop
        keys = self._check_keys(times, values)
        self._set_keys(*keys)
        if tangents is not None:
            self._tangents_given = self._check_tangents(tangents)
        self.interpolation = interpolation

    def __repr__(self) -> str:
        return f"<Track {self.name!r}: {len(self)} keys, {self._interpolation}, loop={self._loop}>"

    def __len__(self) -> int:
        return len(self._times)

    # -- description -------------------------------------------------------------------------
    @property
    def name(self) -> str:
        """The track's name in messages, e.g. ``"head.translation"``."""
        return self._name or f"{object_label(self._target)}.{self._spec.name}"

    @property
    def target(self):
        """The animated object."""
        return self._target

    @property
    def property_name(self) -> str:
        """The animated property's name (aliases resolved: ``position`` -> ``translation``)."""
        return self._spec.name

    @property
    def kind(self) -> str:
        """``"scalar"``, ``"vector"`` or ``"rotation"``."""
        return self._spec.kind

    @property
    def times(self) -> np.ndarray:
        """Key times in seconds, strictly increasing (a copy)."""
        return self._times.copy()

    @property
    def values(self) -> np.ndarray:
        """Key values, shape (n,) for a scalar property, else (n, d) (a copy)."""
        return self._values[:, 0].copy() if self.kind == "scalar" else self._values.copy()

    @property
    def start(self) -> float | None:
        """The first key time, or None without keys."""
        return float(self._times[0]) if len(self) else None

    @property
    def end(self) -> float | None:
        """The last key time, or None without keys."""
        return float(self._times[-1]) if len(self) else None

    @property
    def interpolation(self) -> str:
        return self._interpolation

    @interpolation.setter
    def interpolation(self, value: str) -> None:
        known = interp.INTERPOLATIONS + interp.TANGENT_INTERPOLATIONS
        if value not in known:
            raise AnimationError(
                f"track '{self.name}': unknown interpolation {value!r}; "
                f"expected one of {', '.join(known)}"
            )
        if value in interp.TANGENT_INTERPOLATIONS and self._tangents_given is None:
            raise AnimationError(
                f"track '{self.name}': interpolation {value!r} needs the keys' tangents "
                "(Track(..., tangents=(in_tangents, out_tangents)))"
            )
        self._interpolation = _INTERPOLATION_ALIASES.get(value, value)

    @property
    def tangents(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The keys' ``(in_tangents, out_tangents)`` (copies), or None when not given."""
        if self._tangents_given is None:
            return None
        return tuple(t[:, 0].copy() if self.kind == "scalar" else t.copy()
                     for t in self._tangents_given)  # fmt: skip

    @property
    def loop(self) -> str:
        return self._loop

    @loop.setter
    def loop(self, value: str) -> None:
        if value not in interp.LOOPS:
            raise AnimationError(
                f"track '{self.name}': unknown loop mode {value!r}; "
                f"expected one of {', '.join(interp.LOOPS)}"
            )
        self._loop = value

    # -- evaluation --------------------------------------------------------------------------
    def value_at(self, time: float):
        """The property's value at ``time`` seconds: a float, a vector, or None without keys.

        Pure: the result depends only on the keys and ``time``.
        """
        time = self._check_time(time, "evaluation time")
        if len(self) == 0:
            return None
        if not self._derived:
            self._derive()
        local = interp.loop_time(self._times, time, self._loop)
        if self._interpolation in interp.TANGENT_INTERPOLATIONS:
            in_tangents, out_tangents = self._tangents_given
            value = interp.sample_spline(self._times, self._values, in_tangents, out_tangents,
                                         local, unit=self.kind == "rotation")  # fmt: skip
            return float(value[0]) if self.kind == "scalar" else value
        if self.kind == "rotation":
            return interp.sample_rotations(
                self._times, self._aligned, local, self._interpolation, self._controls
            )
        value = interp.sample_vectors(
            self._times, self._values, local, self._interpolation, self._tangents
        )
        return float(value[0]) if self.kind == "scalar" else value

    # -- editing -----------------------------------------------------------------------------
    def check_key(self, time: float, value) -> tuple[float, np.ndarray]:
        """Validate a new key without adding it; returns the time and the value as stored.

        Raises
        ------
        AnimationError
            If the time is not finite, a key exists at that time, or the value is invalid.
        """
        time = self._check_time(time, "key time")
        index = int(np.searchsorted(self._times, time))
        if index < len(self) and self._times[index] == time:
            raise AnimationError(
                f"track '{self.name}': a key already exists at t={time:g} (key {index}); "
                "each key needs its own time"
            )
        return time, self._check_value(index, time, value)

    def add_key(self, time: float, value) -> None:
        """Insert a key at its place in time order (keys may be added in any order).

        Keys added in time order are appended into spare capacity (amortized O(1), so adding
        n keys one by one is O(n), not O(n^2)); the derived tangents are computed once, when
        the track is next evaluated.
        """
        if self._tangents_given is not None:
            raise AnimationError(
                f"track '{self.name}': its keys carry tangents; build a new Track with all "
                "the keys and tangents instead of adding one"
            )
        time, stored = self.check_key(time, value)
        count = len(self._times)
        if count and time < self._times[-1]:
            index = int(np.searchsorted(self._times, time))
            self._set_keys(
                np.insert(self._times, index, time), np.insert(self._values, index, stored, axis=0)
            )
            return
        spare = self._spare  # (times buffer, values buffer, the view of them in use)
        if spare is None or spare[2] is not self._times or spare[0].shape[0] == count:
            capacity = max(8, 2 * count)
            spare = (np.empty(capacity), np.empty((capacity, self._values.shape[1])))
            spare[0][:count], spare[1][:count] = self._times, self._values
        spare[0][count], spare[1][count] = time, stored
        times, values = spare[0][: count + 1], spare[1][: count + 1]
        self._set_keys(times, values)
        self._spare = (spare[0], spare[1], times)

    # -- validation --------------------------------------------------------------------------
    def _check_time(self, time, what: str) -> float:
        try:
            value = float(time)
        except (TypeError, ValueError):
            raise AnimationError(
                f"track '{self.name}': {what} must be a number, got {time!r}"
            ) from None
        if not np.isfinite(value):
            raise AnimationError(f"track '{self.name}': {what} must be finite, got {value}")
        return value

    def _check_keys(self, times, values) -> tuple[np.ndarray, np.ndarray]:
        try:
            times = np.asarray(times, dtype=np.float64)
        except (TypeError, ValueError):
            raise AnimationError(
                f"track '{self.name}': key times must be numbers, got {times!r}"
            ) from None
        if times.ndim != 1:
            raise AnimationError(
                f"track '{self.name}': expected a sequence of key times, got {times!r}"
            )
        try:
            if isinstance(values, (str, bytes)):
                raise TypeError
            values = list(values)
        except TypeError:
            raise AnimationError(
                f"track '{self.name}': expected one value per key time, got {values!r}"
            ) from None
        if len(values) != len(times):
            raise AnimationError(
                f"track '{self.name}': {len(times)} key times but {len(values)} values"
            )
        bad = np.flatnonzero(~np.isfinite(times) | np.r_[False, np.diff(times) <= 0])
        if len(bad):  # the first offending key, as the message names it
            i = int(bad[0])
            t = times[i]
            if not np.isfinite(t):
                raise AnimationError(f"track '{self.name}': key {i}: time is {t} (not finite)")
            problem = "repeats the time of" if t == times[i - 1] else "comes before"
            raise AnimationError(
                f"track '{self.name}': key {i} (t={t:g}) {problem} key {i - 1} "
                f"(t={times[i - 1]:g}); key times must be strictly increasing"
            )
        fast = self._transform_keys(values)
        if fast is not None:
            return times, fast
        stored = [
            self._check_value(i, float(t), v)
            for i, (t, v) in enumerate(zip(times, values, strict=True))
        ]
        array = np.array(stored, dtype=np.float64).reshape(len(times), self._spec.size)
        return times, array

    def _transform_keys(self, values) -> np.ndarray | None:
        """All the keys of a node transform property checked at once, or None to check them
        one by one (which names the first bad key).

        Long tracks (a glTF file's thousands of keys) would otherwise try every value on the
        property's setter. This holds only for ``translation``, ``rotation`` and ``scale`` (and
        the geometry ones) as :class:`luciole.scene.Node` defines them, whose setters accept
        exactly: finite numbers within float32, a non-zero quaternion (normalized), scale
        factors of magnitude >= 1e-12.
        """
        name = self._spec.name
        if name not in NODE_TRANSFORM_PROPERTIES or len(values) < 2:
            return None
        owner = next((c for c in type(self._target).__mro__ if name in vars(c)), None)
        if owner is None or (owner.__module__, owner.__name__) != ("luciole.scene.node", "Node"):
            return None
        try:
            array = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError):
            return None
        size = self._spec.size
        if array.shape != (len(values), size) or not np.all(np.isfinite(array)):
            return None
        if np.abs(array).max() > FLOAT32_MAX:
            return None
        if self._spec.kind == "rotation":
            norms = np.linalg.norm(array, axis=1, keepdims=True)
            if norms.min() < 1e-12:
                return None
            return array / norms
        if name.endswith("scale") and np.abs(array).min() < 1e-12:
            return None
        return array.copy()

    def _check_tangents(self, tangents) -> tuple[np.ndarray, np.ndarray]:
        try:
            in_tangents, out_tangents = tangents
        except (TypeError, ValueError):
            raise AnimationError(
                f"track '{self.name}': tangents: expected (in_tangents, out_tangents)"
            ) from None
        checked = []
        for label, given in (("in_tangents", in_tangents), ("out_tangents", out_tangents)):
            try:
                array = np.asarray(given, dtype=np.float64)
            except (TypeError, ValueError):
                raise AnimationError(
                    f"track '{self.name}': {label} must be numbers, got {given!r}"
                ) from None
            if array.ndim == 1 and self.kind == "scalar":
                array = array.reshape(-1, 1)
            if array.shape != self._values.shape:
                raise AnimationError(
                    f"track '{self.name}': {label} has shape {np.shape(given)}; expected one "
                    f"per key shaped like the values ({len(self)} keys of {self._spec.size})"
                )
            if not np.all(np.isfinite(array)):
                raise AnimationError(f"track '{self.name}': {label} holds NaN or infinity")
            checked.append(array)
        return checked[0], checked[1]

    def _check_value(self, index: int, time: float, value) -> np.ndarray:
        spec = self._spec
        where = f"track '{self.name}': key {index} (t={time:g})"
        expected = "a number" if spec.kind == "scalar" else f"{spec.size} numbers"
        try:
            array = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise AnimationError(f"{where}: expected {expected}, got {value!r}") from None
        if spec.kind == "vector" and array.ndim == 0:
            array = np.full(spec.size, float(array))
        wanted = () if spec.kind == "scalar" else (spec.size,)
        if array.shape != wanted:
            raise AnimationError(
                f"{where}: expected {expected} like {object_label(self._target)}.{spec.name}, "
                f"got shape {array.shape} ({value!r})"
            )
        if not np.all(np.isfinite(array)):
            raise AnimationError(f"{where}: the value {value!r} holds NaN or infinity")
        if spec.kind == "rotation":
            norm = float(np.linalg.norm(array))
            if norm < 1e-12:
                raise AnimationError(f"{where}: a zero quaternion is not a rotation")
            array = array / norm
        check_accepted(
            self._target, spec.name, float(array) if spec.kind == "scalar" else array, where
        )
        return array.reshape(spec.size)

    def _set_keys(self, times: np.ndarray, values: np.ndarray) -> None:
        self._times, self._values = times, values
        self._spare = None  # add_key's buffers, when these arrays are views of them
        self._derived = False  # tangents and controls: computed by the next evaluation

    def _derive(self) -> None:
        """Tangents (vectors) or aligned quaternions and controls (rotations), once per change."""
        times, values = self._times, self._values
        self._derived = True
        self._tangents = self._aligned = self._controls = None
        if len(times) < 2:
            if self.kind == "rotation":
                self._aligned = values.copy()
            return
        if self.kind == "rotation":
            self._aligned = interp.align_quaternions(values)
            self._controls = interp.squad_controls(self._aligned)
        else:
            self._tangents = interp.catmull_rom_tangents(times, values)

    # Last in the class body, so the name does not shadow the builtin for the decorators above.
    property = property_name
