"""The viewer's key handling and clock: pure functions of (state, key)."""

from dataclasses import replace

import pytest

from luciole.viewer.controllers import CONTROLLER_NAMES
from luciole.viewer.state import (
    KEY_BINDINGS,
    SPEED_LIMITS,
    Command,
    ViewerState,
    advance,
    handle_key,
    help_lines,
    movement_from_keys,
    screenshot_path,
    set_time,
)


def press(state, *keys, mods=()):
    for key in keys:
        state = handle_key(state, key, mods).state
    return state


@pytest.mark.parametrize("key", ["space", "f4"])
def test_space_and_f4_toggle_play(key):
    s = ViewerState()
    assert s.playing
    assert not press(s, key).playing
    assert press(s, key, key).playing


def test_f5_resets_time_and_keeps_playing_state():
    s = ViewerState(time=2.5, playing=False)
    s = press(s, "f5")
    assert s.time == 0.0 and not s.playing


def test_step_pauses_and_moves_one_frame():
    s = ViewerState(time=1.0, frame_step=0.1)
    s = press(s, "right")
    assert not s.playing and s.time == pytest.approx(1.1)
    s = press(s, "left", "left")
    assert s.time == pytest.approx(0.9)


def test_step_back_from_zero_wraps_when_looping_and_clamps_when_not():
    s = ViewerState(time=0.0, duration=4.0, frame_step=0.5)
    assert press(s, "left").time == pytest.approx(3.5)
    assert press(replace(s, loop=False), "left").time == 0.0
    assert press(ViewerState(time=0.0), "left").time == 0.0  # no duration: clamp at 0


def test_shift_arrows_scrub_without_pausing():
    s = ViewerState(time=1.0, duration=10.0)
    s = press(s, "right", mods=("shift",))
    assert s.playing and s.time == pytest.approx(2.0)
    s = press(s, "left", "left", "left", mods=("shift",))
    assert s.time == pytest.approx(9.0)  # wrapped around the 10 s loop


def test_speed_doubles_halves_and_clamps():
    s = ViewerState()
    assert press(s, "equal").speed == 2.0
    assert press(s, "kp_add", "kp_add").speed == 4.0
    assert press(s, "minus").speed == 0.5
    assert press(s, *["equal"] * 20).speed == SPEED_LIMITS[1]
    assert press(s, *["minus"] * 20).speed == SPEED_LIMITS[0]


def test_advance_scales_by_speed_and_loops():
    s = ViewerState(duration=4.0, speed=2.0)
    s = advance(s, 1.5)
    assert s.time == pytest.approx(3.0)
    s = advance(s, 1.0)
    assert s.time == pytest.approx(1.0) and s.playing


def test_advance_without_loop_stops_at_the_end():
    s = ViewerState(duration=4.0, loop=False)
    s = advance(s, 10.0)
    assert s.time == 4.0 and not s.playing
    s = press(s, "space")  # playing again from the end restarts
    assert s.playing and s.time == 0.0


def test_advance_does_nothing_when_paused_or_unbounded_time_grows():
    assert advance(ViewerState(time=1.0, playing=False), 5.0).time == 1.0
    assert advance(ViewerState(time=1.0), 5.0).time == pytest.approx(6.0)


def test_l_toggles_loop_home_end():
    s = ViewerState(time=1.0, duration=3.0)
    assert not press(s, "l").loop
    assert press(s, "home").time == 0.0
    end = press(s, "end")
    assert end.time == 3.0 and not end.playing
    assert press(ViewerState(time=1.0), "end").time == 1.0  # no duration: nothing to do


def test_set_time_wraps_or_clamps():
    s = ViewerState(duration=2.0)
    assert set_time(s, 5.0).time == pytest.approx(1.0)
    assert set_time(replace(s, loop=False), 5.0).time == 2.0
    assert set_time(replace(s, loop=False), -1.0).time == 0.0


def test_c_cycles_controllers_in_order():
    s = ViewerState()
    seen = [s.controller]
    for _ in CONTROLLER_NAMES:
        s = press(s, "c")
        seen.append(s.controller)
    assert seen == [*CONTROLLER_NAMES, CONTROLLER_NAMES[0]]
    assert seen[:3] == ["orbit", "first_person", "fly"]


@pytest.mark.parametrize(
    "key, field",
    [
        ("f1", "show_help"),
        ("g", "show_gizmos"),
        ("f6", "wireframe"),
        ("tab", "show_panel"),
    ],  # fmt: skip
)
def test_toggles(key, field):
    s = ViewerState()
    assert getattr(press(s, key), field) != getattr(s, field)
    assert getattr(press(s, key, key), field) == getattr(s, field)


@pytest.mark.parametrize(
    "key, command",
    [
        ("f2", Command.SCREENSHOT),
        ("f3", Command.RELOAD_SHADERS),
        ("backspace", Command.RESET_CAMERA),
        ("escape", Command.QUIT),
    ],  # fmt: skip
)
def test_commands_leave_state_unchanged(key, command):
    s = ViewerState(time=1.25)
    result = handle_key(s, key)
    assert result.commands == (command,)
    assert result.state == s


def test_unbound_and_movement_keys_change_nothing():
    s = ViewerState()
    for key in ["w", "z", "q", "a", "s", "d", "r", "f", "x", "unknown"]:
        result = handle_key(s, key)
        assert result.state == s and result.commands == ()


def test_keys_are_case_insensitive():
    assert not handle_key(ViewerState(), "SPACE").state.playing


def test_movement_from_keys_wasd_and_zqsd():
    assert movement_from_keys({"w"}).forward == 1
    assert movement_from_keys({"z"}).forward == 1  # AZERTY
    assert movement_from_keys({"q"}).right == -1  # AZERTY
    assert movement_from_keys({"a", "d"}).right == 0  # opposite keys cancel
    assert movement_from_keys({"w", "z"}).forward == 1  # same direction twice: no double
    m = movement_from_keys({"s", "r", "d"}, ("shift",))
    assert (m.forward, m.up, m.right, m.fast) == (-1, 1, 1, True)
    assert movement_from_keys({"f"}).up == -1
    assert movement_from_keys(set()).is_still


def test_no_key_is_both_a_movement_key_and_a_binding():
    from luciole.viewer.state import MOVEMENT_KEYS

    bound = {k for b in KEY_BINDINGS for k in b.keys}
    assert not bound & set(MOVEMENT_KEYS)


def test_every_binding_is_handled_and_in_the_help():
    lines = "\n".join(help_lines())
    for b in KEY_BINDINGS:
        handle_key(ViewerState(duration=1.0), b.keys[0], ("shift",) if b.shift else ())
        assert b.description in lines
    assert "Z" in lines and "Q" in lines  # AZERTY documented


def test_screenshot_path_never_overwrites(tmp_path):
    first = screenshot_path(tmp_path, "my scene")
    assert first == tmp_path / "my_scene-0001.png"
    first.write_bytes(b"")
    (tmp_path / "my_scene-0007.png").write_bytes(b"")
    (tmp_path / "other-0100.png").write_bytes(b"")
    assert screenshot_path(tmp_path, "my scene") == tmp_path / "my_scene-0008.png"
    assert screenshot_path(tmp_path, "x", existing=["x-0002.png", "x-12345.png", "y-9999.png"]) == (
        tmp_path / "x-12346.png"
    )


def test_docs_list_every_binding():
    from pathlib import Path

    docs = (Path(__file__).parents[1] / "docs" / "viewer.md").read_text()
    for b in KEY_BINDINGS:
        assert f"| {b.description} |" in docs, f"docs/viewer.md misses {b.keys}: {b.description}"
