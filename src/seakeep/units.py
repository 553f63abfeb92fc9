"""Units and value lists at the edges: the command line and ``--vary`` specifications.

Inside seakeep everything is SI; case files and the command line use knots for speed and
degrees for angles. This module reads what a user types there:

* a value list (:func:`parse_numbers`): ``a:b:step`` (inclusive of ``b`` when it falls on the
  grid), ``a:b`` (step 1), ``a,b,c`` or one value;
* a unit suffix (:func:`split_unit`, :func:`convert`): ``0:20:2kn``, ``5.1m/s``, ``3.14rad``;
* a speed (:func:`parse_speed`) and angles (:func:`parse_values` with ``deg``): a bare number
  is in knots (speeds) or degrees (angles), as in the case file.
"""

from __future__ import annotations

import math
import re

from .constants import KNOT
from .schema import CaseError

__all__ = ["parse_numbers", "split_unit", "convert", "parse_values", "parse_speed",
           "parse_quantity", "to_knots", "CONVERSIONS", "KNOWN_UNITS", "looks_numeric", "SPEED_HELP"]

#: (given unit, wanted unit) -> factor
CONVERSIONS = {("m/s", "kn"): 1.0 / KNOT, ("kn", "m/s"): KNOT,
               ("rad", "deg"): 180.0 / math.pi, ("deg", "rad"): math.pi / 180.0,
               ("rad/s", "deg/s"): 180.0 / math.pi, ("deg/s", "rad/s"): math.pi / 180.0,
               ("km", "m"): 1000.0, ("min", "s"): 60.0, ("t", "kg"): 1000.0}
KNOWN_UNITS = {u for pair in CONVERSIONS for u in pair} | {"m", "s", "kg", "kg/m^3", "m/s^2",
                                                           "kn", "deg"}
#: what every speed option says about its values
SPEED_HELP = "10kn, 5.1m/s, or a bare number in knots"

_INT_RE = re.compile(r"^[+-]?\d+$")
_UNIT_RE = re.compile(r"^(?P<body>.*?[0-9.])\s*(?P<unit>[A-Za-z][A-Za-z0-9/^]*)$")
_MAX_VALUES = 100_000


def _number(tok: str) -> int | float:
    tok = tok.strip()
    if _INT_RE.match(tok):
        return int(tok)
    v = float(tok)  # ValueError for words
    if not math.isfinite(v):
        raise ValueError(tok)
    return v


def parse_numbers(body: str) -> list:
    """``a:b:step``, ``a:b`` or ``a,b,c`` as numbers (ints stay ints); ValueError otherwise.

    A range includes ``b`` when it falls on the grid; float values are rounded to 12 decimals
    so that ``0:1:0.1`` gives 0.3, not 0.30000000000000004.
    """
    if ":" in body:
        parts = body.split(":")
        if len(parts) not in (2, 3):
            raise ValueError("a range is start:stop or start:stop:step")
        nums = [_number(p) for p in parts]
        a, b = nums[0], nums[1]
        step = nums[2] if len(nums) == 3 else 1
        if step <= 0 or b < a:
            raise ValueError("a range needs stop >= start and step > 0")
        # the 1e-9 keeps 0:1:0.1 inclusive of 1 despite rounding of the division
        n = int(math.floor((b - a) / step + 1e-9)) + 1
        if n > _MAX_VALUES:
            raise ValueError(f"{n} values in one range")
        if all(isinstance(x, int) for x in nums):
            return [a + step * i for i in range(n)]
        return [float(round(a + step * i, 12)) for i in range(n)]
    return [_number(t) for t in body.split(",")]


def looks_numeric(s: str) -> bool:
    """Whether ``s`` is made of digits and range/list punctuation only."""
    return bool(re.match(r"^[\s\d.,:+-eE]*\d[\s\d.,:+-eE]*$", s))


def split_unit(text: str) -> tuple[str, str | None]:
    """``("0:20:2", "kn")`` from ``"0:20:2kn"``; ``(text, None)`` without a known unit.

    Raises
    ------
    ValueError
        for a numeric body followed by a word that is not a known unit.
    """
    text = text.strip()
    m = _UNIT_RE.match(text)
    if m is None:
        return text, None
    if m.group("unit") in KNOWN_UNITS:
        return m.group("body").strip(), m.group("unit")
    if looks_numeric(m.group("body")):
        raise ValueError(f"unknown unit {m.group('unit')!r} (known: "
                         f"{', '.join(sorted(KNOWN_UNITS))})")
    return text, None


def convert(values: list, given: str, wanted: str, digits: int | None = None) -> list:
    """``values`` in unit ``given`` expressed in ``wanted``, rounded to ``digits`` decimals
    when given (a sweep rounds to 12, as :func:`parse_numbers`, so that its coordinates and
    cell ids are the decimals typed); unchanged when the units are equal. ValueError when no
    conversion is known."""
    if given == wanted:
        return list(values)
    if (given, wanted) not in CONVERSIONS:
        raise ValueError(f"unit {given!r} cannot be converted to {wanted!r}")
    f = CONVERSIONS[(given, wanted)]
    return [float(v * f) if digits is None else float(round(v * f, digits)) for v in values]


def parse_values(text: str, unit: str, what: str, default_unit: str | None = None,
                 positive: bool = False) -> list[float]:
    """A value list with an optional unit, in ``unit``.

    Parameters
    ----------
    text : str
        ``a:b:step``, ``a:b``, ``a,b,c`` or one value, optionally followed by a unit.
    unit : str
        the unit of the result.
    what : str
        the option, for the error message (``--heading``).
    default_unit : str, optional
        the unit of bare numbers (default ``unit``).
    positive : bool
        require every value > 0.

    Raises
    ------
    CaseError
        one line naming ``what``, the text and what was expected.
    """
    try:
        body, given = split_unit(text)
        values = parse_numbers(body)
        given = given or default_unit or unit
        values = [float(v) for v in values] if given == unit else convert(values, given, unit)
    except ValueError as exc:
        raise CaseError(f"{what} {text!r}: expected start:stop:step (stop >= start, step > 0), "
                        f"a,b,c or a number, optionally with a unit such as {unit} ({exc})"
                        ) from None
    if positive and any(v <= 0 for v in values):
        raise CaseError(f"{what} {text!r}: values must be positive")
    return values


def to_knots(u):
    """Speed(s) in m/s as knots (for coordinates labelled ``kn``)."""
    return u / KNOT


def parse_quantity(text, unit: str, what: str, default_unit: str | None = None) -> float:
    """One value with an optional unit, in ``unit`` (see :func:`parse_values`)."""
    values = parse_values(str(text), unit, what, default_unit)
    if len(values) != 1:
        raise CaseError(f"{what} {text!r}: expected one value")
    return values[0]


def parse_speed(text, what: str = "--speed", unit: str = "m/s") -> float:
    """A speed: ``10kn``, ``10 kn``, ``5.1m/s`` or a bare number in knots, in ``unit``
    (``m/s`` or ``kn``). A value already in ``unit`` is returned as given (no round trip)."""
    try:
        return parse_quantity(str(text).replace(" ", ""), unit, what, default_unit="kn")
    except CaseError:
        raise CaseError(f"{what} {text!r}: expected one speed, {SPEED_HELP}") from None
