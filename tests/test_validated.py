"""luciole.validated: the property factories behind the scene classes' validating setters."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.animation.properties import resolve_property
from luciole.errors import ValidationError
from luciole.validated import (
    bounded_scalar,
    colour_property,
    flag_property,
    member_property,
    scalar_property,
    validated_property,
)


class Gadget(lc.animation.Animatable):
    tint = colour_property("tint", "Tint (linear RGB).")
    offset = colour_property("offset", "Any RGB.", non_negative=False)
    gain = scalar_property("gain", "Gain, >= 0.", minimum=0)
    cutoff = scalar_property("cutoff", "In [0, 1] or None.", minimum=0, maximum=1, optional=True)
    angle = scalar_property(
        "angle", "In (0, 90].", minimum=0, maximum=90, exclusive_minimum=True,
        expected="a half-angle in (0, 90] degrees",
    )  # fmt: skip
    on = flag_property("on", "A switch.")
    low = member_property("low", "set_span", ("low", "high"), "Lower end.")
    high = member_property("high", "set_span", ("low", "high"), "Upper end.")
    word = validated_property("word", lambda v, where: str(v).upper(), "Upper-cased text.")

    def __init__(self):
        self.tint, self.offset, self.gain, self.cutoff, self.angle = 0.5, -1, 1.0, None, 45
        self.on, self.word = True, "a"
        self.set_span(0.0, 1.0)

    def set_span(self, low, high):
        if not low < high:
            raise ValidationError(f"Gadget: low ({low}) must be below high ({high})")
        self._low, self._high = float(low), float(high)


def test_factories_return_documented_properties_with_setters():
    for name in ("tint", "gain", "cutoff", "on", "low", "word"):
        attribute = vars(Gadget)[name]
        assert isinstance(attribute, property) and attribute.fset is not None
        assert attribute.__doc__
    assert resolve_property(Gadget(), "gain").kind == "scalar"
    assert resolve_property(Gadget(), "tint").size == 3


def test_colour_getter_returns_a_copy_and_grey_expands():
    gadget = Gadget()
    np.testing.assert_array_equal(gadget.tint, [0.5, 0.5, 0.5])
    gadget.tint[0] = 9.0
    assert gadget.tint[0] == 0.5
    with pytest.raises(ValidationError, match=r"^Gadget\.tint: expected non-negative RGB values"):
        gadget.tint = (1, -1, 0)
    np.testing.assert_array_equal(gadget.offset, [-1, -1, -1])


@pytest.mark.parametrize(
    ("name", "value", "message"),
    [
        ("gain", -1, r"^Gadget\.gain: expected >= 0, got -1\.0$"),
        ("gain", "x", r"^Gadget\.gain: expected a number, got 'x'$"),
        ("cutoff", 1.5, r"^Gadget\.cutoff: expected a number in \[0, 1\], got 1\.5$"),
        ("angle", 0, r"^Gadget\.angle: expected a half-angle in \(0, 90\] degrees, got 0\.0$"),
        ("on", 1, r"^Gadget\.on: expected True or False, got 1$"),
    ],
)
def test_bad_values_name_owner_and_property(name, value, message):
    with pytest.raises(ValidationError, match=message):
        setattr(Gadget(), name, value)


def test_bounds_inclusive_exclusive_and_optional():
    gadget = Gadget()
    gadget.angle = 90
    gadget.gain = 0
    gadget.cutoff = 1
    assert (gadget.angle, gadget.gain, gadget.cutoff) == (90.0, 0.0, 1.0)
    gadget.cutoff = None
    assert gadget.cutoff is None
    with pytest.raises(ValidationError, match="expected a number"):
        gadget.gain = None  # not optional
    with pytest.raises(ValidationError, match=r"x: expected < 2, got 2\.0"):
        bounded_scalar(2, "x", maximum=2, exclusive_maximum=True)
    with pytest.raises(ValidationError, match=r"x: expected a number in \(0, 1\), got 1\.0"):
        bounded_scalar(1, "x", minimum=0, maximum=1, exclusive_minimum=True, exclusive_maximum=True)


def test_member_property_goes_through_the_combined_setter():
    gadget = Gadget()
    gadget.high = 5
    gadget.low = 4
    assert (gadget.low, gadget.high) == (4.0, 5.0)
    with pytest.raises(ValidationError, match=r"low \(6\) must be below high \(5\.0\)"):
        gadget.low = 6
    assert gadget.low == 4.0


def test_custom_converter_and_label():
    class Labelled:
        name = validated_property(
            "name", lambda v, where: v, "Anything.", label=lambda obj: "my thing"
        )
        count = scalar_property("count", "> 0.", minimum=0, exclusive_minimum=True,
                                label=lambda obj: "my thing")  # fmt: skip

    gadget = Gadget()
    gadget.word = "abc"
    assert gadget.word == "ABC"
    with pytest.raises(ValidationError, match=r"^my thing\.count: expected > 0, got 0\.0$"):
        Labelled().count = 0


def test_member_property_rejects_a_name_outside_its_group():
    with pytest.raises(ValueError, match="not one of"):
        member_property("middle", "set_span", ("low", "high"), "no")


def test_require_finite_is_the_one_check_of_user_arrays():
    """Every array check says what was expected and what it found, with the bounds asked."""
    from luciole.math.vectors import require_finite

    good = np.array([0.0, 1.5])
    assert require_finite(good, "sizes", minimum=0) is good
    with pytest.raises(ValidationError, match=r"^x: expected finite numbers \(NaN or infinity"):
        require_finite(np.array([1.0, np.nan]), "x")
    with pytest.raises(ValidationError, match=r"^c: expected finite colours >= 0, got -1"):
        require_finite(np.array([0.5, -1.0]), "c", minimum=0, what="colours")
    with pytest.raises(ValidationError, match=r"^s: expected finite sizes > 0, got 0"):
        require_finite(np.array([0.0, 2.0]), "s", above=0, what="sizes")
    with pytest.raises(ValidationError, match=r"^p: .*beyond what the GPU can represent"):
        require_finite(np.array([1e39]), "p", float32=True)
    assert require_finite(np.array([1e39]), "p").shape == (1,)  # float64 data may be large
