"""The viewer's state machine: pure data and pure functions, no window.

:class:`ViewerState` holds everything a key can change (time, playback, display toggles,
the camera controller). :func:`handle_key` maps ``(state, key, modifiers)`` to a new state
plus the side effects the window must perform (:class:`Command`: screenshot, shader reload,
camera reset, quit), and :func:`advance` moves the clock. Keys are backend-independent
names: lower-case letters and digits, ``"space"``, ``"f1"``... ``"f12"``, ``"left"``,
``"right"``, ``"up"``, ``"down"``, ``"home"``, ``"end"``, ``"tab"``, ``"escape"``,
``"backspace"``, ``"equal"``, ``"minus"``, ``"kp_add"``, ``"kp_subtract"``.

:data:`KEY_BINDINGS` is the single table behind the key handler, the F1 help overlay and
``docs/viewer.md``.
"""

from __future__ import annotations

import enum
import math
import re
from collections.abc import Iterable
from dataclasses import dataclass, replace
from pathlib import Path

from luciole.viewer.controllers import CONTROLLER_NAMES, Movement

SPEED_LIMITS = (1.0 / 16.0, 16.0)
"""Smallest and largest playback speed factors (each press doubles or halves it)."""

SCRUB_SECONDS = 1.0
"""How far shift + left/right jumps in time, seconds."""


class Command(enum.Enum):
    """Side effects a key asks of the window (performed by the app, not by the state)."""

    SCREENSHOT = "screenshot"
    RELOAD_SHADERS = "reload_shaders"
    RESET_CAMERA = "reset_camera"
    QUIT = "quit"


@dataclass(frozen=True)
class ViewerState:
    """Everything the viewer's keys control.

    Attributes
    ----------
    time : float
        Scene time in seconds (>= 0), the value passed to the animation and the renderer.
    playing : bool
        Whether :func:`advance` moves the time on.
    speed : float
        Playback speed factor in ``SPEED_LIMITS`` (1 = real time).
    loop : bool
        With a ``duration``: wrap around at the end (True) or stop there (False).
    duration : float or None
        Length of the animation in seconds; None means unbounded time (nothing to loop).
    frame_step : float
        Seconds moved by one step (left/right arrows), default 1/30.
    controller : str
        Name of the active camera controller (see ``CONTROLLER_NAMES``).
    show_help, show_gizmos, show_panel, wireframe : bool
        Display toggles (F1, G, Tab, F6).
    """

    time: float = 0.0
    playing: bool = True
    speed: float = 1.0
    loop: bool = True
    duration: float | None = None
    frame_step: float = 1.0 / 30.0
    controller: str = CONTROLLER_NAMES[0]
    show_help: bool = False
    show_gizmos: bool = False
    show_panel: bool = True
    wireframe: bool = False


@dataclass(frozen=True)
class KeyResult:
    """What :func:`handle_key` returns: the new state and the commands to perform."""

    state: ViewerState
    commands: tuple[Command, ...] = ()


@dataclass(frozen=True)
class Binding:
    """One row of the key table: the keys (any of them), a modifier, what it does."""

    keys: tuple[str, ...]
    action: str
    description: str
    shift: bool = False


KEY_BINDINGS: tuple[Binding, ...] = (
    Binding(("f1",), "toggle_help", "show / hide this help"),
    Binding(("f2",), "screenshot", "save the scene picture to a new PNG file"),
    Binding(("f3",), "reload_shaders", "reload the shaders (a broken one keeps the old program)"),
    Binding(("space", "f4"), "toggle_play", "play / pause"),
    Binding(("f5",), "reset_time", "reset the time to 0"),
    Binding(("right",), "step_forward", "pause and step one frame forward"),
    Binding(("left",), "step_back", "pause and step one frame back"),
    Binding(("right",), "scrub_forward", f"jump {SCRUB_SECONDS:g} s forward", shift=True),
    Binding(("left",), "scrub_back", f"jump {SCRUB_SECONDS:g} s back", shift=True),
    Binding(("home",), "go_start", "go to the start"),
    Binding(("end",), "go_end", "go to the end (with a duration)"),
    Binding(("equal", "kp_add"), "speed_up", "play twice as fast (up to 16x)"),
    Binding(("minus", "kp_subtract"), "speed_down", "play half as fast (down to 1/16x)"),
    Binding(("l",), "toggle_loop", "loop at the end, or stop there"),
    Binding(("c",), "cycle_controller", "cycle camera: orbit, first person, fly"),
    Binding(("backspace",), "reset_camera", "back to the scene's camera"),
    Binding(("g",), "toggle_gizmos", "show / hide the light gizmos"),
    Binding(("f6",), "toggle_wireframe", "wireframe on / off"),
    Binding(("tab",), "toggle_panel", "show / hide the panel"),
    Binding(("escape",), "quit", "close the viewer"),
)

MOVEMENT_KEYS: dict[str, tuple[str, float]] = {
    # QWERTY and the report's AZERTY layout (ZQSD) both move; keys named by their label.
    "w": ("forward", 1.0),
    "z": ("forward", 1.0),
    "s": ("forward", -1.0),
    "a": ("right", -1.0),
    "q": ("right", -1.0),
    "d": ("right", 1.0),
    "r": ("up", 1.0),
    "page_up": ("up", 1.0),
    "f": ("up", -1.0),
    "page_down": ("up", -1.0),
}
"""Held keys that move the camera: W/Z forward, S back, A/Q left, D right, R/PageUp up,
F/PageDown down; shift moves four times faster."""


def _lookup(key: str, shift: bool) -> str | None:
    for binding in KEY_BINDINGS:
        if key in binding.keys and binding.shift == shift:
            return binding.action
    if shift:  # a shifted key without its own binding does what the plain key does
        return _lookup(key, False)
    return None


def _wrap(state: ViewerState, time: float) -> ViewerState:
    """Bring ``time`` into the playable range: wrap when looping, clamp (and stop) if not."""
    if state.duration is None:
        return replace(state, time=max(time, 0.0))
    d = state.duration
    if state.loop:
        return replace(state, time=math.fmod(time, d) % d)
    if time >= d:
        return replace(state, time=d, playing=False)
    return replace(state, time=max(time, 0.0))


def set_time(state: ViewerState, time: float) -> ViewerState:
    """Scrub to ``time`` seconds (wrapped or clamped like playback)."""
    if state.duration is not None and not state.loop:
        return replace(state, time=min(max(time, 0.0), state.duration))
    return _wrap(state, time)


def advance(state: ViewerState, dt: float) -> ViewerState:
    """Move the clock by ``dt`` wall-clock seconds times ``speed`` while playing."""
    if not state.playing or dt <= 0:
        return state
    return _wrap(state, state.time + dt * state.speed)


def _step(state: ViewerState, seconds: float) -> ViewerState:
    return set_time(state, state.time + seconds)


def handle_key(state: ViewerState, key: str, modifiers: Iterable[str] = ()) -> KeyResult:
    """The state after pressing ``key`` with ``modifiers`` (``"shift"``, ``"ctrl"``, ...).

    Unbound keys (including the movement keys, which act while held, see
    :func:`movement_from_keys`) leave the state unchanged.
    """
    action = _lookup(key.lower(), "shift" in set(modifiers))
    s = state
    if action is None:
        return KeyResult(s)
    if action == "screenshot":
        return KeyResult(s, (Command.SCREENSHOT,))
    if action == "reload_shaders":
        return KeyResult(s, (Command.RELOAD_SHADERS,))
    if action == "reset_camera":
        return KeyResult(s, (Command.RESET_CAMERA,))
    if action == "quit":
        return KeyResult(s, (Command.QUIT,))
    if action == "toggle_help":
        return KeyResult(replace(s, show_help=not s.show_help))
    if action == "toggle_gizmos":
        return KeyResult(replace(s, show_gizmos=not s.show_gizmos))
    if action == "toggle_wireframe":
        return KeyResult(replace(s, wireframe=not s.wireframe))
    if action == "toggle_panel":
        return KeyResult(replace(s, show_panel=not s.show_panel))
    if action == "toggle_play":
        at_end = s.duration is not None and not s.loop and s.time >= s.duration
        return KeyResult(replace(s, playing=not s.playing, time=0.0 if at_end else s.time))
    if action == "toggle_loop":
        return KeyResult(replace(s, loop=not s.loop))
    if action == "reset_time":
        return KeyResult(replace(s, time=0.0))
    if action == "go_start":
        return KeyResult(replace(s, time=0.0))
    if action == "go_end":
        return KeyResult(s if s.duration is None else replace(s, time=s.duration, playing=False))
    if action == "step_forward":
        return KeyResult(_step(replace(s, playing=False), s.frame_step))
    if action == "step_back":
        return KeyResult(_step(replace(s, playing=False), -s.frame_step))
    if action == "scrub_forward":
        return KeyResult(_step(s, SCRUB_SECONDS))
    if action == "scrub_back":
        return KeyResult(_step(s, -SCRUB_SECONDS))
    if action == "speed_up":
        return KeyResult(replace(s, speed=min(s.speed * 2.0, SPEED_LIMITS[1])))
    if action == "speed_down":
        return KeyResult(replace(s, speed=max(s.speed / 2.0, SPEED_LIMITS[0])))
    if action == "cycle_controller":
        i = CONTROLLER_NAMES.index(s.controller) if s.controller in CONTROLLER_NAMES else -1
        return KeyResult(replace(s, controller=CONTROLLER_NAMES[(i + 1) % len(CONTROLLER_NAMES)]))
    raise AssertionError(f"unhandled viewer action {action!r}")  # the table and code disagree


def movement_from_keys(held: Iterable[str], modifiers: Iterable[str] = ()) -> Movement:
    """The :class:`Movement` asked for by the held keys (see :data:`MOVEMENT_KEYS`).

    Opposite keys cancel; two keys for the same direction (W and Z) do not add up.
    """
    axes = {"right": set(), "up": set(), "forward": set()}
    for key in held:
        if key in MOVEMENT_KEYS:
            axis, sign = MOVEMENT_KEYS[key]
            axes[axis].add(sign)
    total = {axis: float(sum(signs)) for axis, signs in axes.items()}
    return Movement(**total, fast="shift" in set(modifiers))


def help_lines() -> list[str]:
    """The F1 help text, one line per binding (from :data:`KEY_BINDINGS`)."""
    lines = []
    for b in KEY_BINDINGS:
        keys = " / ".join(("shift+" if b.shift else "") + _label(k) for k in b.keys)
        lines.append(f"{keys:<18} {b.description}")
    lines += [
        f"{'W/Z S A/Q D':<18} move (first person, fly; orbit slides the target)",
        f"{'R F, PgUp PgDn':<18} move up / down; hold shift to go 4x faster",
        f"{'drag':<18} orbit: rotate; first person: look; fly: yaw + pitch",
        f"{'shift/middle-drag':<18} orbit: pan;  fly right-drag: roll",
        f"{'wheel':<18} orbit: zoom; first person, fly: movement speed",
    ]
    return lines


def _label(key: str) -> str:
    names = {"equal": "+", "minus": "-", "kp_add": "keypad +", "kp_subtract": "keypad -"}
    if key in names:
        return names[key]
    if len(key) == 1 or (key[0] == "f" and key[1:].isdigit()):
        return key.upper()
    return key.capitalize()


_SHOT_RE = re.compile(r"^(?P<stem>.+)-(?P<n>\d{4,})\.png$")


def screenshot_path(directory, stem: str, existing: Iterable[str] | None = None) -> Path:
    """The next free screenshot file ``<directory>/<stem>-NNNN.png``, never overwriting one.

    ``NNNN`` is one more than the highest number already used with this stem in
    ``existing`` (file names; the directory's listing when None), starting at 0001.
    """
    directory = Path(directory)
    stem = re.sub(r"[^A-Za-z0-9._-]+", "_", stem) or "luciole"
    if existing is None:
        existing = (p.name for p in directory.glob(f"{stem}-*.png")) if directory.is_dir() else ()
    used = [int(m["n"]) for name in existing if (m := _SHOT_RE.match(name)) and m["stem"] == stem]
    return directory / f"{stem}-{max(used, default=0) + 1:04d}.png"
