"""The practical-5 particle system: a node whose particles move under forces and collisions."""

from __future__ import annotations

import math

import numpy as np

from luciole.changes import CHANGES
from luciole.dynamics.bake import DynamicsBake, StepCache
from luciole.dynamics.collisions import Collision
from luciole.dynamics.forces import ControlledForce, Force, Spring, SpringSet
from luciole.dynamics.solver import euler_step
from luciole.dynamics.spheres import SystemSpheres
from luciole.errors import ValidationError
from luciole.materials import Material, PhongMaterial
from luciole.math.vectors import as_finite_scalar, require_finite
from luciole.scene import live_drawables
from luciole.scene.node import Node
from luciole.scene.object_ids import ObjectIdentified

_EPSILON = 1e-9  # of a step: t = n dt computed in floating point still lands on step n


class DynamicSystem(ObjectIdentified, Node):
    """Particles with mass under forces and collisions, drawn as spheres of their radius.

    The state advances by the framework's semi-implicit Euler step with a fixed ``dt``
    (:mod:`luciole.dynamics.solver`): ``v += dt F / m``, then ``x += dt v``, then the
    collisions. Positions are in the node's local space (the node's world matrix places the
    whole system). The positions at time ``t`` are those after ``n = floor(t / dt)`` steps
    from the initial state, blended linearly towards step ``n + 1`` by ``t / dt - n``; every
    step simulated is kept (:mod:`luciole.dynamics.bake`), so frames can be asked in any
    order and a frame is the same whether it comes first or after any other.

    Parameters
    ----------
    dt : float > 0, default 1/120
        Seconds per step.
    material : Material, optional
        The spheres' material (a white :class:`~luciole.PhongMaterial` by default).
    sphere_segments : int >= 3, default 16
        Segments around each drawn sphere (half as many rings).
    object_id : int, optional
        What the spheres write into the ``id`` output (``instance``: the particle index).

    Notes
    -----
    A render at time ``t`` (``render(..., time=t)``, videos, the viewer) draws the particles
    at ``positions_at(t)``; without a time, at the last time evaluated (0 at first). They
    are drawn as :attr:`spheres`, an :class:`~luciole.InstancedMesh` (one draw): they cast
    and receive shadows, take outlines and fog, and are in the data outputs like any mesh.

    Examples
    --------
    >>> import luciole as lc
    >>> from luciole.dynamics import DynamicSystem, Gravity, PlaneCollision
    >>> system = DynamicSystem(dt=0.01)
    >>> system.add_particle((0, 1, 0), radius=0.1)
    0
    >>> system.add_force(Gravity((0, -10, 0)))
    >>> system.add_collision(PlaneCollision((0, 0, 0), (0, 1, 0), restitution=0.5))
    >>> round(float(system.positions_at(0.1)[0, 1]), 6)  # 1 - 10 dt^2 n (n + 1) / 2, n = 10
    0.945
    """

    animation_excluded = {
        "dt": "the step of a simulation is fixed",
        "object_id": "an object id is a label, not a quantity",
    }

    def __init__(self, dt: float = 1.0 / 120.0, material: Material | None = None, *,
                 sphere_segments: int = 16, object_id: int | None = None,
                 **node_kwargs):  # fmt: skip
        super().__init__(**node_kwargs)
        self._init_object_id(object_id)
        if not isinstance(sphere_segments, int) or sphere_segments < 3:
            raise ValidationError(
                f"DynamicSystem.sphere_segments: expected an integer >= 3, got {sphere_segments!r}"
            )
        self._sphere_segments = sphere_segments
        self._sphere = None
        self._time = 0.0
        dt = as_finite_scalar(dt, "DynamicSystem.dt")
        if dt <= 0:
            raise ValidationError(f"DynamicSystem.dt: expected > 0 seconds, got {dt}")
        self._dt = dt
        self._spheres_placed = False
        self._spheres = SystemSpheres(
            self, self.sphere_geometry, material if material is not None else PhongMaterial()
        )
        self.material = self._spheres.material
        self._x0 = np.zeros((0, 3))
        self._v0 = np.zeros((0, 3))
        self._mass = np.zeros(0)
        self._radius = np.zeros(0)
        self._fixed = np.zeros(0, dtype=bool)
        self._forces: list[Force] = []
        self._collisions: list[Collision] = []
        self._prepared: tuple | None = None
        self._cache: StepCache | None = None
        self._seen_revisions: dict[int, int] = {}
        live_drawables.register(self)

    # -- properties ----------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """The scene time of the last evaluated frame (0 before any): what is drawn."""
        return self._time

    def evaluate_animation(self, time: float) -> None:
        super().evaluate_animation(time)
        self._time = float(time)
        self._place_spheres()

    @property
    def spheres(self) -> SystemSpheres:
        """The :class:`~luciole.InstancedMesh` drawing the particles at :attr:`time` (set its
        ``cast_shadow``, ``receive_shadow`` or ``outline`` as on any mesh)."""
        return self._spheres

    @property
    def drawn_parts(self) -> tuple:
        if not self.particle_count:
            return ()
        if not self._spheres_placed:
            self._place_spheres()
        return (self._spheres,)

    def _place_spheres(self) -> None:
        if self.particle_count:
            self._spheres.place(self.positions_at(self._time), self._radius)
            self._spheres_placed = True

    @property
    def sphere_geometry(self):
        """The unit sphere each particle is drawn with (scaled by its radius)."""
        if self._sphere is None:
            from luciole.geometry import sphere

            n = self._sphere_segments
            self._sphere = sphere(1.0, segments=n, rings=max(2, n // 2))
        return self._sphere

    @property
    def dt(self) -> float:
        """Seconds per solver step (read-only)."""
        return self._dt

    @property
    def material(self) -> Material:
        return self._material

    @material.setter
    def material(self, value: Material) -> None:
        if not isinstance(value, Material):
            raise ValidationError(
                f"DynamicSystem.material: expected a Material, got {type(value).__name__}"
            )
        self._material = value
        self._spheres.material = value

    @property
    def particle_count(self) -> int:
        return len(self._x0)

    @property
    def radii(self) -> np.ndarray:
        """(N,) sphere radii in local units (a copy)."""
        return self._radius.copy()

    @property
    def masses(self) -> np.ndarray:
        """(N,) masses in kg (a copy)."""
        return self._mass.copy()

    @property
    def fixed(self) -> np.ndarray:
        """(N,) whether each particle is pinned in place (a copy)."""
        return self._fixed.copy()

    @property
    def initial_positions(self) -> np.ndarray:
        return self._x0.copy()

    @property
    def forces(self) -> tuple[Force, ...]:
        return tuple(self._forces)

    @property
    def collisions(self) -> tuple[Collision, ...]:
        return tuple(self._collisions)

    # -- building ------------------------------------------------------------------------------
    def add_particle(self, position, velocity=(0.0, 0.0, 0.0), mass: float = 1.0,
                     radius: float = 0.1, *, fixed: bool = False) -> int:  # fmt: skip
        """Add one particle; returns its index (0, 1, 2, ...).

        Parameters
        ----------
        position, velocity : 3 numbers
            Initial position (local units) and velocity (units/s).
        mass : float > 0, kg
        radius : float > 0
            Its sphere's radius (drawing and collisions).
        fixed : bool
            Pinned: forces and collisions never move it (the anchors of a spring net).
        """
        return int(self.add_particles([position], [velocity], mass, radius, fixed=fixed)[0])

    def add_particles(self, positions, velocities=None, masses=1.0, radii=0.1, *,
                      fixed=False) -> np.ndarray:  # fmt: skip
        """Add N particles at once from arrays; returns their indices.

        ``positions`` (N, 3); ``velocities`` (N, 3) or None (at rest); ``masses``, ``radii``
        and ``fixed`` one value or (N,).
        """
        x = _rows(positions, "DynamicSystem.add_particles positions")
        count = len(x)
        v = np.zeros_like(x) if velocities is None else _rows(
            velocities, "DynamicSystem.add_particles velocities", count)  # fmt: skip
        m = _per_particle(masses, count, "mass", positive=True)
        r = _per_particle(radii, count, "radius", positive=True)
        pinned = np.broadcast_to(np.asarray(fixed, dtype=bool), (count,)).copy()
        v[pinned] = 0.0
        first = self.particle_count
        self._x0 = np.vstack([self._x0, x])
        self._v0 = np.vstack([self._v0, v])
        self._mass = np.concatenate([self._mass, m])
        self._radius = np.concatenate([self._radius, r])
        self._fixed = np.concatenate([self._fixed, pinned])
        self._changed()
        return np.arange(first, first + count)

    def add_force(self, force: Force) -> None:
        """Add a :class:`~luciole.dynamics.Gravity`, :class:`~luciole.dynamics.Damping`,
        :class:`~luciole.dynamics.Spring`, :class:`~luciole.dynamics.ControlledForce` or
        any :class:`~luciole.dynamics.Force`."""
        if not isinstance(force, Force):
            raise ValidationError(
                f"DynamicSystem.add_force: expected a Force, got {type(force).__name__}"
            )
        self._forces.append(force)
        self._changed()

    def add_collision(self, collision: Collision) -> None:
        """Add a :class:`~luciole.dynamics.PlaneCollision` or
        :class:`~luciole.dynamics.ParticleCollision` (applied in the order added)."""
        if not isinstance(collision, Collision):
            raise ValidationError(
                f"DynamicSystem.add_collision: expected a Collision, got {type(collision).__name__}"
            )
        self._collisions.append(collision)
        self._changed()

    def _changed(self) -> None:
        self._prepared = None
        self._cache = None
        self._spheres_placed = False  # placed when next drawn (drawn_parts)
        CHANGES.changed_node(self)  # the spheres may appear: its scene's table walks again

    # -- simulation ----------------------------------------------------------------------------
    def _prepare(self):
        if self._prepared is None:
            springs = [f for f in self._forces if isinstance(f, Spring)]
            forces = [f for f in self._forces if not isinstance(f, Spring)]
            if springs:
                forces.append(SpringSet(springs, self._x0))
            inverse = np.where(self._fixed, 0.0, 1.0 / np.maximum(self._mass, 1e-300))
            self._prepared = (forces, inverse)
        return self._prepared

    def _step(self, x, v, n: int) -> None:
        forces, inverse = self._prepare()
        euler_step(x, v, self._mass, inverse, self._radius, forces, self._collisions,
                   n * self._dt, self._dt)  # fmt: skip

    def _current_cache(self) -> StepCache:
        if self._cache is None:
            self._prepare()
            self._cache = StepCache(self._x0, self._v0)
            self._seen_revisions = {id(f): f._revision()[0] for f in self._controlled()}
        for force in self._controlled():
            seen = self._seen_revisions.get(id(force), 0)
            revision = force._revision()[0]
            if revision != seen:
                change = force._earliest_change_after(seen)
                # step n -> n + 1 reads the force at n dt: steps from ceil(change / dt) differ
                keep = max(0, math.ceil(change / self._dt - _EPSILON))
                if not self._cache.rewind(keep):
                    self._cache = StepCache(self._x0, self._v0)
                self._seen_revisions[id(force)] = revision
        return self._cache

    def _controlled(self):
        return [f for f in self._forces if isinstance(f, ControlledForce)]

    def step_of(self, time: float) -> tuple[int, float]:
        """``(n, f)``: time ``t`` is ``(n + f) dt`` with ``n = floor(t / dt)``, ``0 <= f < 1``
        (negative times hold the initial state)."""
        s = max(0.0, as_finite_scalar(time, "DynamicSystem time")) / self._dt
        n = math.floor(s + _EPSILON)
        f = s - n
        return n, (0.0 if f < _EPSILON else f)

    def positions_at(self, time: float) -> np.ndarray:
        """(N, 3) float64 local-space positions at ``time`` seconds (see the class notes)."""
        n, f = self.step_of(time)
        if self.particle_count == 0:
            return np.zeros((0, 3))
        cache = self._current_cache()
        cache.advance(n + (1 if f else 0), self._step)
        here = cache.positions(n).astype(np.float64)
        if not f:
            return here
        return here + f * (cache.positions(n + 1) - here)

    def bake(self, duration: float) -> DynamicsBake:
        """Simulate from 0 to ``duration`` seconds (if not done yet) and return the cache."""
        n, f = self.step_of(duration)
        cache = self._current_cache()
        cache.advance(n + (1 if f else 0), self._step)
        return cache.bake(self._dt)

    def use_bake(self, bake: DynamicsBake) -> None:
        """Take ``bake`` (from :meth:`bake`, on this system or an equal one elsewhere) as the
        cache: a render farm's worker draws the shipped steps without simulating them."""
        if not isinstance(bake, DynamicsBake):
            raise ValidationError(f"use_bake: expected a DynamicsBake, got {type(bake).__name__}")
        if bake.dt != self._dt or bake.positions.shape[1:] != (self.particle_count, 3):
            raise ValidationError(
                f"use_bake: the bake holds {bake.positions.shape[1]} particles at dt={bake.dt}, "
                f"this system {self.particle_count} at dt={self._dt}"
            )
        self._prepare()
        self._cache = StepCache.from_bake(bake)
        self._seen_revisions = {id(f): f._revision()[0] for f in self._controlled()}
        self._place_spheres()


def _rows(value, name: str, count: int | None = None) -> np.ndarray:
    try:
        array = np.array(value, dtype=np.float64, ndmin=2)
    except (TypeError, ValueError):
        raise ValidationError(f"{name}: expected (N, 3) numbers, got {value!r}") from None
    if array.ndim != 2 or array.shape[1] != 3 or (count is not None and len(array) != count):
        expected = "(N, 3)" if count is None else f"({count}, 3)"
        raise ValidationError(f"{name}: expected {expected} numbers, got shape {array.shape}")
    return require_finite(array, name)


def _per_particle(value, count: int, what: str, *, positive: bool) -> np.ndarray:
    name = f"DynamicSystem.add_particles {what}"
    try:
        array = np.broadcast_to(np.asarray(value, dtype=np.float64), (count,)).copy()
    except (TypeError, ValueError):
        raise ValidationError(f"{name}: expected one number or {count}, got {value!r}") from None
    return require_finite(array, name, above=0 if positive else None)
