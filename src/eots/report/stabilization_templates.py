"""Templates and findings text of the stabilisation page (``eots.report.stabilization``).

The findings are sentences built from the measured numbers (rankings, ratios, ranges),
so they follow the runs; nothing in them is written in advance.
"""
# ruff: noqa: E501  (template text: one template line per output line)

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import jinja2

LEAD_EXPOSURE = "10 ms"
"""The exposure whose jitter ranks the controllers (a key of ``jitter_urad["exposure"]``)."""

INTRO = (
    "Each scenario runs once per controller, the same law on both gimbal axes with its own "
    "gains per axis, on the rig (sampled loop, encoder, drive limit, one-sample delay) with "
    "rate gyros on the elevation gimbal (docs/gimbal.md). The LOS error is the line of sight "
    "minus the target direction (docs/gimbal.md §4, G14): elevation (el) and "
    "cross-elevation (xel), in µrad; total is √(el² + xel²). The exposure jitter is what "
    "blurs an image: the RMS of the LOS error within windows of one exposure (10 ms, "
    "33 ms), each window's own mean removed. Jitter and drift split the LOS error's power at "
    "{corner:g} Hz (above and below; jitter² + drift² = RMS²). Isolation is the base rate "
    "the locked gimbal would put on the LOS over the LOS inertial rate, in dB "
    "(docs/gimbal.md §7): for sines, the power ratio over the base frequencies that move "
    "that LOS axis (a frequency whose base rate about the axis is under {excited:g} % of its "
    "largest is not excited and not counted), for random motion the band value; higher is "
    "better, negative means the LOS moves more than the locked gimbal would. The axis "
    "errors are each gimbal axis's inertial angle minus its reference; RMS U is the RMS "
    "drive voltage per gimbal axis. The metrics leave out the first {transient:g} s "
    "(start-up of the estimators and rate filters), shaded in the figures.")


BUDGET_INTRO = (
    "Each run is repeated with one error source switched off at a time (docs/gimbal.md "
    "§7a): {sources}. A source's contribution c to a metric m is √(m_all² − m_without²), "
    "what switching it off removes in quadrature; a negative c, −√(m_without² − m_all²), "
    "means the metric grows when that source is off (it was cancelling another). The floor "
    "is m with every source off. The sources add in quadrature when √(Σ c² + floor²) "
    "equals the measured m; where they interact (friction is excited by the base motion, "
    "for one) that sum exceeds it.")


MARGINS_INTRO = (
    "Each gimbal axis's loop broken at the drive input, every loop of the law closed, for "
    "the linear part at the zero state (gimbal angles 0, base still, frictionless; "
    "docs/frequency.md §10): the highest gain crossover, the smallest phase margin, the "
    "gain increase that destabilises the loop and, for a conditionally stable loop, the "
    "gain reduction that does. The rig model adds the gyro's lag and the zero-order hold "
    "and computation delay; the ideal one is the continuous law alone. A law with no "
    "derivative at the zero state (a fractional power, LuGre's |ω|) has no linear part "
    "and no margins.")


#: LOS RMS over the axes' own RMS error above which the findings say the LOS error lies
#: mostly outside the loops (the axis error is then under half the LOS error)
OUTSIDE_LOOPS_RATIO = 2.0


def label(controller: str) -> str:
    """The controller's short label (the registry's), or its id in capitals."""
    from eots.control.registry import resolve_id

    try:
        return resolve_id(controller)[0].short
    except ValueError:
        return controller.upper()


def sig(x: float, digits: int = 3) -> str:
    """``x`` to ``digits`` significant digits, without an exponent for ordinary sizes."""
    return f"{float(f'{x:.{digits}g}'):g}"


def _urad(x: float) -> str:
    return f"{sig(x)} µrad"


def _range(values: Sequence[float], unit: str) -> str:
    lo, hi = sig(min(values)), sig(max(values))
    unit = unit if unit == "×" else f" {unit}"
    return f"{lo}{unit}" if lo == hi else f"{lo} to {hi}{unit}"


def _ratio(x: float) -> str:
    return f"{x:.2f}×" if x < 10 else f"{sig(x)}×"


def findings(metrics: Mapping[str, dict[str, Any]], failed: Mapping[str, str],
             drive_limit: float | None) -> list[str]:
    """Sentences on one scenario from its runs' :func:`summary` (controller -> metrics)
    and the runs that diverged (controller -> message)."""
    out = []
    if metrics:
        out += _jitter(metrics)
        out.append("Total LOS RMS error, lowest first: "
                   + _ranked(metrics, lambda m: m["los_rms_urad"]["total"]) + ".")
        ranked = sorted(metrics, key=lambda c: metrics[c]["los_rms_urad"]["total"])
        peaks = sorted(metrics, key=lambda c: metrics[c]["los_peak_urad"]["total"])
        if len(peaks) > 1:
            out.append(f"Peak total error: lowest {label(peaks[0])} "
                       f"({_urad(metrics[peaks[0]]['los_peak_urad']['total'])}), highest "
                       f"{label(peaks[-1])} ({_urad(metrics[peaks[-1]]['los_peak_urad']['total'])}).")
        by_axis = {"elevation": [], "cross-elevation": []}
        for c in ranked:
            rms = metrics[c]["los_rms_urad"]
            by_axis["elevation" if rms["el"] >= rms["xel"] else "cross-elevation"].append(label(c))
        out.append("The larger RMS share is " + " and ".join(
            f"in {axis} for {', '.join(names)}" for axis, names in by_axis.items() if names) + ".")
        out += _loops(metrics)
        out += _isolation(metrics)
        volts = ", ".join(
            f"{axis} {_range([metrics[c][f'rms_control_V_{key}'] for c in metrics], 'V')}"
            for axis, key in (("azimuth", "az"), ("elevation", "el")))
        limit = f" against a ±{drive_limit:g} V drive limit" if drive_limit else ""
        out.append(f"RMS drive voltage: {volts}{limit}.")
    for c, message in failed.items():
        out.append(f"{label(c)} diverged: {message}")
    return out


def _ranked(metrics: Mapping[str, dict[str, Any]], value: Callable[[dict], float]) -> str:
    """"A 1 µrad, B 2 µrad (2.00× A's), …", lowest first."""
    ranked = sorted(metrics, key=lambda c: value(metrics[c]))
    best = value(metrics[ranked[0]])
    parts = [f"{label(ranked[0])} {_urad(best)}"]
    for c in ranked[1:]:
        v = value(metrics[c])
        parts.append(f"{label(c)} {_urad(v)} ({_ratio(v / best)} {label(ranked[0])}'s)"
                     if best > 0 else f"{label(c)} {_urad(v)}")
    return ", ".join(parts)


def _jitter(metrics: Mapping[str, dict[str, Any]]) -> list[str]:
    """The exposure jitter first, then the jitter/drift split of the LOS error."""
    first = next(iter(metrics.values()))
    exposures = list(first["jitter_urad"]["exposure"])
    corner = first["jitter_corner_hz"]
    out = [f"{LEAD_EXPOSURE} exposure jitter (total), lowest first: " + _ranked(
        metrics, lambda m: m["jitter_urad"]["exposure"][LEAD_EXPOSURE]["total"]) + "."]
    out += [f"{x} exposure jitter (total): " + ", ".join(
        f"{label(c)} {_urad(m['jitter_urad']['exposure'][x]['total'])}"
        for c, m in metrics.items()) + "." for x in exposures if x != LEAD_EXPOSURE]
    out.append(f"Jitter above {corner:g} Hz / drift below it (total): " + ", ".join(
        f"{label(c)} {sig(m['jitter_urad']['total'])} / {_urad(m['drift_urad']['total'])}"
        for c, m in metrics.items()) + ".")
    return out


def _loops(metrics: Mapping[str, dict[str, Any]]) -> list[str]:
    """The LOS error against the gimbal axes' own error (inertial angle − reference)."""
    ratios = []
    for m in metrics.values():
        axes = math.hypot(m["rms_error_urad_az"], m["rms_error_urad_el"])
        if axes > 0:
            ratios.append(m["los_rms_urad"]["total"] / axes)
    if not ratios:
        return []
    out = [f"Total LOS RMS over the axes' own RMS error (inertial angle − reference, "
           f"√(az² + el²)): {_range(ratios, '×')}."]
    if max(ratios) > OUTSIDE_LOOPS_RATIO:
        out.append("The axes follow their references (inertial angles about the gimbal axes) "
                   "more closely than the LOS follows the target: most of that LOS error lies "
                   "between the references and the target direction, not in the loops.")
    return out


def _isolation(metrics: Mapping[str, dict[str, Any]]) -> list[str]:
    """Each axis's headline isolation per controller, the excited frequencies' own values
    beside it, which frequencies are not excited, and in words any controller whose LOS
    moves more than the locked gimbal would."""
    out, notes = [], set()
    for axis, name in (("el", "elevation"), ("xel", "cross-elevation")):
        values = {c: m["isolation_db"][axis] for c, m in metrics.items()
                  if m["isolation_db"][axis] is not None}
        notes |= {m.get("isolation_note", {}).get(axis) for m in metrics.values()
                  if m["isolation_db"][axis] is None} - {None}
        if not values:
            continue
        rows = {c: metrics[c].get("isolation_by_frequency", {}).get(axis, []) for c in values}
        quiet = {c: {r["frequency_hz"] for r in rs if not r["excited"]} for c, rs in rows.items()}
        everywhere = sorted(set.intersection(*quiet.values()))
        fraction = next(iter(metrics.values())).get("isolation_excited_fraction", 0)
        where = (f" (not excited, under {fraction * 100:g} % of the largest base rate about "
                 f"that axis, so not counted: {_hz(everywhere)})" if everywhere else "")
        parts, louder = [], []
        for c, v in values.items():
            excited = [r for r in rows[c] if r["excited"] and r["db"] is not None]
            each = ([f"{r['frequency_hz']:g} Hz {sig(r['db'])}" for r in excited]
                    if len(excited) > 1 else [])
            if extra := sorted(quiet[c] - set(everywhere)):
                each.append(f"{_hz(extra)} not excited")
            parts.append(f"{label(c)} {sig(v)} dB" + (f" ({', '.join(each)})" if each else ""))
            if v < 0:
                over = ("at the excited base frequencies" if rows[c]
                        else "over the base-motion band")
                louder.append(f"{label(c)} amplifies the base motion in {name}: its LOS moves "
                              f"{sig(-v)} dB more than the locked gimbal would {over}.")
            elif negative := [r for r in excited if r["db"] < 0]:
                louder.append(f"{label(c)}'s LOS moves more than the locked gimbal would in "
                              f"{name} at {_hz([r['frequency_hz'] for r in negative])} "
                              f"({', '.join(sig(-r['db']) for r in negative)} dB more), though "
                              "less over the excited frequencies together.")
        top = max(values, key=values.get)
        out.append(f"Isolation in {name}{where}: {', '.join(parts)}; highest for "
                   f"{label(top)}.")
        out += louder
    if notes:
        out.append("Isolation not computed where marked —: " + "; ".join(sorted(notes)) + ".")
    return out


def _hz(frequencies: Sequence[float]) -> str:
    return ", ".join(f"{f:g}" for f in frequencies) + " Hz"


def overall(best: Mapping[str, str | None]) -> str:
    """Which controller has the lowest total exposure jitter at :data:`LEAD_EXPOSURE` per
    scenario (scenario -> id)."""
    wins: dict[str, list[str]] = {}
    for scenario, c in best.items():
        wins.setdefault(label(c) if c else "no controller (all diverged)", []).append(scenario)
    return f"Lowest {LEAD_EXPOSURE} exposure jitter: " + "; ".join(
        f"{who} on {', '.join(s)} ({len(s)} of {len(best)})" for who, s in wins.items()) + "."


MARKDOWN = """# {{ title }}

Generated by `{{ command }}` on {{ date }} in {{ "%.0f" | format(elapsed) }} s (eots {{ version }}).

{{ intro }}

{{ overall }}
{% for s in scenarios %}
## {{ s.id }}: {{ s.purpose }}

{{ s.findings | join(" ") }}

| {{ header | join(" | ") }} |
|{% for _ in header %}---|{% endfor %}
{% for row in s.rows %}| {{ row | map("cell") | join(" | ") }} |
{% endfor %}
{% for f in s.figures %}
![{{ f.caption }}]({{ f.path }})

*{{ f.caption }}*
{% endfor %}{% if s.budget %}
### Jitter budget of {{ s.id }}

{{ budget_intro }} {{ s.budget_findings | join(" ") }}
{% for b in s.budget %}
{{ b.title }}, contribution c of each source:

| {{ b.header | join(" | ") }} |
|{% for _ in b.header %}---|{% endfor %}
{% for row in b.rows %}| {{ row | map("cell") | join(" | ") }} |
{% endfor %}{% endfor %}{% endif %}{% if s.margins %}
### Loop margins of {{ s.id }}

{{ margins_intro }}

| {{ margin_header | join(" | ") }} |
|{% for _ in margin_header %}---|{% endfor %}
{% for row in s.margins %}| {{ row | map("cell") | join(" | ") }} |
{% endfor %}{% endif %}
### Assumptions of {{ s.id }}

| | |
|---|---|
{% for k, v in s.assumptions %}| {{ k | cell }} | {{ v | cell }} |
{% endfor %}{% if s.warnings %}
Warnings raised while loading or running: {{ s.warnings | join("; ") }}.
{% endif %}{% endfor %}"""

HTML = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{{ title }}</title>
<style>body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; } th, td { border: 1px solid #bbb; padding: 0.25em 0.5em; }
th { background: #eee; } td.num { text-align: right; } img { max-width: 100%; } figcaption { font-size: 0.85em; color: #444; }</style></head><body>
<h1>{{ title }}</h1>
<p>Generated by <code>{{ command }}</code> on {{ date }} in {{ "%.0f" | format(elapsed) }} s (eots {{ version }}).</p>
<p>{{ intro }}</p>
<p>{{ overall }}</p>
{% for s in scenarios %}<h2>{{ s.id }}: {{ s.purpose }}</h2>
<p>{{ s.findings | join(" ") }}</p>
<table><tr>{% for h in header %}<th>{{ h }}</th>{% endfor %}</tr>
{% for row in s.rows %}<tr>{% for c in row %}<td{% if not loop.first %} class="num"{% endif %}>{{ c }}</td>{% endfor %}</tr>
{% endfor %}</table>
{% for f in s.figures %}<figure><img alt="{{ f.caption }}" src="data:image/png;base64,{{ f.base64 }}"><figcaption>{{ f.caption }}</figcaption></figure>
{% endfor %}{% if s.budget %}<h3>Jitter budget of {{ s.id }}</h3>
<p>{{ budget_intro }} {{ s.budget_findings | join(" ") }}</p>
{% for b in s.budget %}<p>{{ b.title }}, contribution c of each source:</p>
<table><tr>{% for h in b.header %}<th>{{ h }}</th>{% endfor %}</tr>
{% for row in b.rows %}<tr>{% for c in row %}<td{% if not loop.first %} class="num"{% endif %}>{{ c }}</td>{% endfor %}</tr>
{% endfor %}</table>
{% endfor %}{% endif %}{% if s.margins %}<h3>Loop margins of {{ s.id }}</h3>
<p>{{ margins_intro }}</p>
<table><tr>{% for h in margin_header %}<th>{{ h }}</th>{% endfor %}</tr>
{% for row in s.margins %}<tr>{% for c in row %}<td{% if loop.index > 2 and not loop.last %} class="num"{% endif %}>{{ c }}</td>{% endfor %}</tr>
{% endfor %}</table>
{% endif %}<h3>Assumptions of {{ s.id }}</h3>
<table>{% for k, v in s.assumptions %}<tr><th>{{ k }}</th><td>{{ v }}</td></tr>{% endfor %}</table>
{% if s.warnings %}<p>Warnings raised while loading or running: {{ s.warnings | join("; ") }}.</p>{% endif %}
{% endfor %}</body></html>
"""


def render(template: str, context: dict, *, html: bool) -> str:
    env = jinja2.Environment(autoescape=html, undefined=jinja2.StrictUndefined,
                             keep_trailing_newline=True)
    env.filters["cell"] = lambda value: str(value).replace("|", r"\|")  # Markdown cells
    return env.from_string(template).render(**context)
