"""The mixin every animatable object (node, light, camera, material, scene) inherits.

An object holds at most one :class:`~luciole.animation.track.Track` per property.
:meth:`Animatable.evaluate_animation` writes every track's value at a time into the object's
properties, through their setters (which validate), and depends on nothing but that time.

>>> import luciole as lc
>>> light = lc.PointLight(diffuse=2.0, constant=1.0, linear=0.5)
>>> for t, x in enumerate([5, -5, 5, -5]):
...     light.add_keyframe_matrix(float(t), lc.translation(x, 0, 2))
>>> light.evaluate_animation(1.25)
>>> float(light.position[0])
-2.5
"""

from __future__ import annotations

import numpy as np

from luciole.animation.properties import canonical_property, object_label, write_values
from luciole.animation.track import Track
from luciole.errors import AnimationError, ValidationError
from luciole.math.transforms import decompose_trs

_TRANSFORM_PROPERTIES = {
    False: ("translation", "rotation", "scale"),
    True: ("geometry_translation", "geometry_rotation", "geometry_scale"),
}


class Animatable:
    """An object whose numeric properties can be driven by keyframe tracks.

    Subclasses need no set-up: the tracks are created on first use.
    """

    # -- tracks ------------------------------------------------------------------------------
    def _track_table(self) -> dict[str, Track]:
        # Lazily created so subclasses need not call Animatable.__init__.
        return self.__dict__.setdefault("_animation_tracks", {})

    @property
    def tracks(self) -> tuple[Track, ...]:
        """This object's tracks, in the order they were created (read-only)."""
        return tuple(self._track_table().values())

    def track(self, property_name: str) -> Track | None:
        """The track of ``property_name`` (aliases resolved), or None."""
        return self._track_table().get(canonical_property(self, property_name))

    def add_track(self, track: Track) -> Track:
        """Attach a track built for this object, replacing any track of the same property."""
        if not isinstance(track, Track):
            raise AnimationError(
                f"{object_label(self)}: expected a Track, got {type(track).__name__}"
            )
        if track.target is not self:
            raise AnimationError(
                f"track '{track.name}' animates {object_label(track.target)}, "
                f"not {object_label(self)}"
            )
        self._track_table()[track.property] = track
        return track

    def animate(
        self,
        property_name: str,
        times,
        values,
        interpolation: str = "linear",
        loop: str = "hold",
        *,
        tangents=None,
    ) -> Track:
        """Animate any numeric property by keys; replaces an existing track of it.

        Parameters
        ----------
        property_name : str
            E.g. ``"diffuse"``, ``"linear"``, ``"outer_angle"``, ``"shininess"``, ``"fov"``,
            ``"background"``, ``"translation"``, ``"rotation"``, ``"scale"``, ``"position"``.
        times : sequence of float
            Key times in seconds, strictly increasing.
        values : sequence
            One value per key, shaped like the property (a number broadcasts to a vector).
        interpolation : {"linear", "step", "smooth", "cubic", "cubicspline"}, default "linear"
        loop : {"hold", "repeat", "pingpong"}, default "hold"
        tangents : (in_tangents, out_tangents), optional
            Per-key tangents, required by ``"cubicspline"`` (see :class:`Track`).

        Returns
        -------
        Track

        Raises
        ------
        AnimationError
            Naming the object and property, or the track and key (see :class:`Track`).

        Examples
        --------
        >>> import luciole as lc
        >>> light = lc.PointLight()
        >>> track = light.animate("diffuse", [0, 2], [(1, 0, 0), (0, 0, 1)])
        >>> light.evaluate_animation(1.0)
        >>> light.diffuse.tolist()
        [0.5, 0.0, 0.5]
        """
        track = Track(self, property_name, times, values, interpolation, loop, tangents=tangents)
        return self.add_track(track)

    def clear_animation(self) -> None:
        """Remove every track of this object (its properties keep their current values)."""
        self._track_table().clear()

    # -- transform keys ----------------------------------------------------------------------
    def add_keyframe(self, time: float, translation=None, rotation=None, scale=None) -> None:
        """Key the inherited transform at ``time`` seconds; each given component gets a key.

        Parameters
        ----------
        time : float
            Key time in seconds; keys may be added in any order.
        translation : 3 floats, optional
        rotation : quaternion (x, y, z, w), optional
            Interpolated by slerp on the shorter arc.
        scale : float or 3 floats, optional

        Raises
        ------
        AnimationError
            If no component is given, or a component already has a key at ``time`` (the
            original framework silently dropped such keys), or a value is invalid. Nothing is
            added when any component fails.
        """
        self._add_transform_keys(time, (translation, rotation, scale), geometry=False)

    def add_keyframe_matrix(self, time: float, matrix) -> None:
        """Key the inherited transform from a 4x4 ``T @ R @ S`` matrix at ``time`` seconds.

        The matrix is split by :func:`luciole.math.decompose_trs` into translation, rotation
        and scale keys. The report's argument order ``(matrix, time)`` is accepted too.
        """
        time, matrix = _time_and_matrix(time, matrix)
        self._add_transform_keys(time, self._decompose(time, matrix, False), geometry=False)

    def add_geometry_keyframe(
        self, time: float, translation=None, rotation=None, scale=None
    ) -> None:
        """Like :meth:`add_keyframe`, for the geometry-only transform (not inherited)."""
        self._add_transform_keys(time, (translation, rotation, scale), geometry=True)

    def add_geometry_keyframe_matrix(self, time: float, matrix) -> None:
        """Like :meth:`add_keyframe_matrix`, for the geometry-only transform."""
        time, matrix = _time_and_matrix(time, matrix)
        self._add_transform_keys(time, self._decompose(time, matrix, True), geometry=True)

    def _decompose(self, time, matrix, geometry: bool):
        try:
            return decompose_trs(matrix)
        except ValidationError as error:
            which = "geometry keyframe" if geometry else "keyframe"
            raise AnimationError(f"{object_label(self)}: {which} at t={time}: {error}") from None

    def _add_transform_keys(self, time, components, geometry: bool) -> None:
        names = _TRANSFORM_PROPERTIES[geometry]
        given = [(n, v) for n, v in zip(names, components, strict=True) if v is not None]
        if not given:
            raise AnimationError(
                f"{object_label(self)}: a keyframe needs a translation, rotation or scale"
            )
        table = self._track_table()
        pending = []
        for name, value in given:
            track = table.get(name)
            if track is None:
                track = Track(self, name)
            pending.append((track, *track.check_key(time, value)))
        # Everything checked: now add, so a failing component leaves no partial keyframe.
        for track, key_time, stored in pending:
            track.add_key(key_time, stored)
            table.setdefault(track.property, track)

    # -- evaluation --------------------------------------------------------------------------
    def evaluate_animation(self, time: float) -> None:
        """Write the value of every track of this object at ``time`` into its properties.

        All tracks are evaluated first, then written together (grouped properties such as a
        spot light's two cone angles through one combined setter), so no transient state
        between two assignments can be rejected.

        Raises
        ------
        AnimationError
            If ``time`` is not finite, or a setter rejects an interpolated value (a cubic
            overshooting below zero, say); the message names the tracks and the time.
        """
        time = _finite_time(time, object_label(self))
        tracks = self.tracks
        values = {}
        for track in tracks:
            value = track.value_at(time)
            if value is not None:
                values[track.property] = value
        if not values:
            return
        try:
            write_values(self, values)
        except ValidationError as error:
            names = ", ".join(f"'{t.name}'" for t in tracks if t.property in values)
            raise AnimationError(
                f"{object_label(self)}: animated values at t={float(time):g} were rejected "
                f"(tracks {names}): {error}"
            ) from None


def _finite_time(time, label: str) -> float:
    try:
        value = float(time)
    except (TypeError, ValueError):
        raise AnimationError(f"{label}: the time must be a number, got {time!r}") from None
    if not np.isfinite(value):
        raise AnimationError(f"{label}: the time must be finite, got {value}")
    return value


def _time_and_matrix(time, matrix):
    """Accept ``(time, matrix)`` and the report's ``(matrix, time)``."""
    if np.ndim(time) == 2 and np.ndim(matrix) == 0:
        return matrix, time
    return time, matrix
