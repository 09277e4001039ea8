"""Render a :class:`~eots.codegen.spec.ControllerSpec` into ``eots_<id>.h`` / ``.c`` text."""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass

import jinja2
import numpy as np

from eots.codegen.spec import PRECISIONS, CodegenError, ControllerSpec
from eots.codegen.templates_common import PARTS
from eots.config.rig import BackwardDifference, TrackingObserver
from eots.control.registry import resolve_id

MATH_FUNCTIONS = ("fabs", "pow", "exp", "tanh")


@dataclass(frozen=True)
class RateField:
    """One member of ``eots_<id>_rate_state`` (also the ctypes layout)."""

    name: str
    ctype: str  # "real" or "uint32_t"
    count: int
    doc: str


@dataclass(frozen=True)
class GeneratedCode:
    """The two files of one controller, ready to write."""

    spec: ControllerSpec
    precision: str
    header_name: str
    header: str
    source_name: str
    source: str
    rate_fields: tuple[RateField, ...]
    #: the members of ``eots_<id>_state``, in order (``ControllerKind.states``)
    states: tuple[str, ...]


def c_literal(value: float | int, precision: str) -> str:
    """A C literal of ``value``: shortest round-trip double, or float with an ``f`` suffix."""
    if isinstance(value, int | np.integer) and not isinstance(value, bool):
        return f"{int(value)}u"
    value = float(value)
    if not math.isfinite(value):
        raise CodegenError(f"cannot write {value} as a C constant; every constant must be finite")
    if precision == "float":
        single = np.float32(value) if abs(value) < 3.5e38 else np.float32(np.inf)
        if not np.isfinite(single) or (single == 0.0 and value != 0.0):
            raise CodegenError(f"constant {value:g} is outside the float range; use "
                               "--precision double")
        return _with_point(str(single)) + "f"
    return _with_point(repr(value))


def _with_point(text: str) -> str:
    """A literal C reads as floating point (``24`` would be an int)."""
    return text if any(ch in text for ch in ".e") else text + ".0"


def rate_fields(spec: ControllerSpec) -> tuple[RateField, ...]:
    """Members of the rate estimator's state struct (empty without an estimator)."""
    est = spec.rate_estimator
    if isinstance(est, BackwardDifference):
        return (RateField("ring", "real", est.window, "last N encoder angles, rad"),
                RateField("filtered", "real", 1, "rate estimate, rad/s"),
                RateField("index", "uint32_t", 1, "ring slot of the angle N samples ago"),
                RateField("span", "uint32_t", 1, "samples differenced (0 before the first)"))
    if isinstance(est, TrackingObserver):
        return (RateField("angle_hat", "real", 1, "angle estimate, rad"),
                RateField("rate_hat", "real", 1, "rate estimate, rad/s"),
                RateField("accel_hat", "real", 1, "lumped acceleration estimate, rad/s^2"),
                RateField("started", "uint32_t", 1, "0 before the first sample"))
    return ()


def _rate_constants(spec: ControllerSpec) -> list[tuple[str, float | int, str]]:
    est, m = spec.rate_estimator, spec.nominal.motor
    if isinstance(est, BackwardDifference):
        out: list[tuple[str, float | int, str]] = [("RATE_WINDOW", est.window, "samples")]
        if est.cutoff is not None:
            alpha = 1.0 - math.exp(-2 * math.pi * est.cutoff * spec.sample_period)
            out.append(("RATE_ALPHA", alpha,
                        f"low-pass 1 - exp(-2 pi fc Ts), fc = {est.cutoff:g} Hz"))
        return out
    if isinstance(est, TrackingObserver):
        return [("RATE_OMEGA_B", 2 * math.pi * est.bandwidth,
                 f"rad/s, 2 pi x {est.bandwidth:g} Hz"),
                ("RATE_DAMPING", est.damping, "-"),
                ("RATE_USE_MODEL", 1.0 if est.use_model else 0.0, "1: motor model used"),
                ("RATE_INPUT_GAIN", m.input_gain, "rad/s^2/V, Kt/(J R)"),
                ("RATE_BACK_EMF_GAIN",
                 m.torque_constant * m.back_emf_constant / (m.inertia * m.resistance),
                 "1/s, Kt Ke/(J R)")]
    return []


def _groups(spec: ControllerSpec, precision: str, law_groups) -> list[dict]:
    """The header's constant groups, each titled with the source line it comes from:
    sample period and drive limit, the kind's ``law_groups``, the rate estimator."""
    prefix = f"EOTS_{spec.symbol.upper()}_"
    raw = [
        ("sample period and drive limit (source: sample, drive)",
         [("SAMPLE_PERIOD", spec.sample_period, "s"), ("DRIVE_LIMIT", spec.drive_limit, "V")]),
        *law_groups,
        ("rate estimator (source: rate estimator)", _rate_constants(spec)),
    ]
    return [{"title": title,
             "constants": [{"macro": prefix + name, "literal": _named_literal(
                 prefix + name, value, precision), "unit": unit} for name, value, unit in consts]}
            for title, consts in raw if consts]


def _state_members(names: tuple[str, ...], docs: dict[str, str],
                   units: dict[str, str]) -> list[dict]:
    """The state struct's members, their comments aligned (default comment: the unit)."""
    width = max(len(name) for name in names) + 1
    return [{"name": name, "decl": f"{name};".ljust(width),
             "doc": docs.get(name, units.get(name, ""))} for name in names]


def _named_literal(macro: str, value: float, precision: str) -> str:
    """:func:`c_literal`, its error naming the constant (``EOTS_PID_KP: ...``)."""
    try:
        return c_literal(value, precision)
    except CodegenError as exc:
        raise CodegenError(f"{macro}: {exc}") from None


def render(spec: ControllerSpec, precision: str = "double", *,
           notes: tuple[str, ...] = ()) -> GeneratedCode:
    """The header and source of ``spec`` in ``precision``; ``notes`` go into the header
    comment (e.g. the float precision study's result)."""
    if precision not in PRECISIONS:
        raise CodegenError(f"unknown precision {precision!r}; valid: {', '.join(PRECISIONS)}")
    real = precision
    prov = {key: spec.provenance.get(key, "not recorded") for key in
            ("gains", "axis", "rig", "rate_estimator", "eots", "commit", "command")}
    prefix = f"eots_{spec.symbol}"
    env = jinja2.Environment(loader=jinja2.DictLoader(PARTS), trim_blocks=True,
                             lstrip_blocks=True, keep_trailing_newline=True,
                             undefined=jinja2.StrictUndefined, autoescape=False)
    fields = rate_fields(spec)
    est = spec.rate_estimator
    rate_kind = est.kind if est is not None else ""
    kind = resolve_id(spec.controller_id)[0]
    template = kind.c_template
    module = template.load()
    header_text, source_text = module.HEADER, module.SOURCE
    sources = [("gains:", prov["gains"]), ("axis model:", prov["axis"]),
               ("sample, drive:", prov["rig"])]
    if est is not None:
        sources.append(("rate estimator:", prov["rate_estimator"]))
    states = tuple(kind.states)
    context = {
        "source_lines": [line for label, text in sources
                         for line in textwrap.wrap(f"{label:16}{text}", 84,
                                                   subsequent_indent=" " * 16)],
        "notes": [line for note in notes for line in textwrap.wrap(note, 86)],
        "prefix": prefix, "P": prefix.upper(), "title": template.titles[spec.controller_id],
        "real": real, "R": real, "guard": f"{prefix.upper()}_H", "prov": prov,
        "groups": _groups(spec, precision, module.constant_groups(spec)),
        "rate": {"title": f"rate estimator: {rate_kind}",
                 "fields": [{"name": f.name, "count": f.count, "doc": f.doc,
                             "ctype": real if f.ctype == "real" else f.ctype}
                            for f in fields]} if fields else None,
        "kind": spec.kind,
        "states": _state_members(states, module.STATE_DOCS, kind.state_units),
        "states_comment": module.STATES_COMMENT,
        "initial": list(zip(states, map(float, kind.initial(spec.gains)), strict=True)),
        "rate_filtered": isinstance(est, BackwardDifference) and est.cutoff is not None,
        "L": lambda x: c_literal(float(x), precision),
        "M": lambda name: name if precision == "double" else name + "f",
        **module.context(spec),
    }
    header = env.from_string(header_text).render(context)
    context["rate"] = rate_kind if fields else ""
    source = env.from_string(source_text).render(context)
    return GeneratedCode(spec, precision, f"{prefix}.h", header, f"{prefix}.c", source, fields,
                         states)
