"""Parameter reading and validation, including property-based tests."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robocheck.analyses.core.errors import InputError, ParamError, UnknownNameError
from robocheck.analyses.core.params import (boolean, integer, load_config, parse_assignments, parse_number,
                             path_list, real, real_list, resolve)


@pytest.mark.parametrize("text, expected", [
    ("0.5", 0.5), ("-2", -2.0), ("pi/6", math.pi / 6), ("2*pi/3", 2 * math.pi / 3),
    ("1e-3", 1e-3), ("(1+2)**2", 9.0), (" 3 ", 3.0), ("-pi", -math.pi),
])
def test_parse_number_accepts_arithmetic(text, expected):
    assert parse_number(text) == pytest.approx(expected, rel=1e-15)


@pytest.mark.parametrize("text", [
    "", "abc", "__import__('os')", "os.system('x')", "[1]", "1 if 1 else 2", "lambda: 1",
    "9**9**9", "1/0", "nan", "inf", "1e400", "x", "pi()", "'1'", "True", "1;2", "a=1",
    "().__class__", "1" * 300,
])
def test_parse_number_rejects_everything_else(text):
    with pytest.raises(ValueError):
        parse_number(text)


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_parse_number_reads_back_any_float(x):
    assert parse_number(repr(x)) == x


@given(st.text(max_size=40))
@settings(max_examples=300)
def test_parse_number_never_raises_anything_but_valueerror(text):
    try:
        value = parse_number(text)
    except ValueError:
        return
    assert math.isfinite(value)


@given(st.floats(min_value=-1e6, max_value=1e6), st.floats(min_value=0, max_value=10))
def test_bounds_are_enforced_exactly(x, bound):
    spec = real("a", 1.0, "m", "a", gt=bound)
    if x > bound:
        assert spec.convert(repr(x)) == x
    else:
        with pytest.raises(ValueError, match="must be > "):
            spec.convert(repr(x))


def test_real_list_forms():
    spec = real_list("r", (1.0,), "", "ratios", gt=0)
    assert spec.convert("50,20,10") == (50.0, 20.0, 10.0)
    assert spec.convert([1, 2]) == (1.0, 2.0)
    lin = spec.convert("1:3:3")
    assert lin == (1.0, 2.0, 3.0)
    log = spec.convert("0.01:100:5:log")
    assert log == pytest.approx((0.01, 0.1, 1.0, 10.0, 100.0), rel=1e-12)
    for bad in ("", "1,,2", "1:2", "0:1:3:log", "1:2:x", "-1,2", "1:2:0", "1:2:3:cubic"):
        with pytest.raises(ValueError):
            spec.convert(bad)


@pytest.mark.parametrize("digits", ["\u0663", "\u00b3", "\uff13", "\u09e9"])  # Arabic-Indic, superscript, fullwidth, Bengali 3
def test_counts_and_integers_take_ascii_digits_only(digits):
    """Issue 26, item 4: str.isdigit (and int) take any script's digits; a count, an
    integer and a number are ASCII, as the README says."""
    for bad, spec in ((f"1:2:{digits}", real_list("r", (1.0,), "", "")),
                      (digits, integer("n", 1, "", "n")), (f"1{digits}", integer("n", 1, "", "n")),
                      (digits, real("x", 1.0, "", "x"))):
        with pytest.raises(ValueError):
            spec.convert(bad)


def test_a_distinct_list_refuses_a_value_given_twice():
    spec = real_list("ratios", (1.0,), "", "", distinct=True)
    assert spec.convert("1:3:3") == (1.0, 2.0, 3.0)
    for bad in ("1,1,1", "2,1,2.0", "1:1:3", [3, 3]):
        with pytest.raises(ValueError, match="given twice"):
            spec.convert(bad)
    assert real_list("x", (1.0,), "", "").convert("1,1") == (1.0, 1.0)  # where repeats are meant


def test_integer_boolean_and_paths(tmp_path):
    assert integer("n", 1, "", "n", ge=1).convert("12") == 12
    for bad in ("1.5", "x", "0", True):
        with pytest.raises(ValueError):
            integer("n", 1, "", "n", ge=1).convert(bad)
    assert boolean("b", False, "b").convert("yes") is True
    with pytest.raises(ValueError):
        boolean("b", False, "b").convert("perhaps")
    f = tmp_path / "e.yaml"
    f.write_text("a: 1\n")
    spec = path_list("episodes", (), "files")
    assert spec.convert(str(f)) == (str(f),)
    with pytest.raises(ValueError, match="no such file"):
        spec.convert(str(tmp_path / "missing.yaml"))
    with pytest.raises(ValueError, match="expected a .yaml"):
        spec.convert(str(tmp_path / "x.txt"))


def test_resolve_layers_and_derived_defaults():
    specs = (real("L2", 0.5, "m", "length", gt=0),
             real("d_c2", lambda p: p["L2"] / 2, "m", "distance", ge=0, default_text="L2/2"))
    p = resolve(specs, config={"L2": 2.0}, options={})
    assert p["d_c2"] == 1.0 and p.sources == {"L2": "config", "d_c2": "default"}
    p = resolve(specs, config={"L2": 2.0}, options={"L2": "4"})
    assert p["L2"] == 4.0 and p["d_c2"] == 2.0
    assert [r.name for r in p.records()] == ["L2", "d_c2"]
    with pytest.raises(UnknownNameError, match="did you mean 'd_c2'"):
        resolve(specs, options={"d_c": "1"})
    with pytest.raises(ParamError, match="c.yaml:3"):
        resolve(specs, config={"L2": "x"}, config_where={"L2": "c.yaml:3"})


def test_parse_assignments():
    assert parse_assignments(["a=1", "b = 2", "a=3"]) == {"a": "3", "b": " 2"}
    assert parse_assignments(["e=x=y"]) == {"e": "x=y"}
    with pytest.raises(InputError):
        parse_assignments(["novalue"])


def test_load_config_refuses_python_tags(tmp_path):
    f = tmp_path / "c.yaml"
    f.write_text("a: !!python/object/apply:os.system ['echo hacked']\n")
    with pytest.raises(InputError, match="malformed YAML"):
        load_config(f)
