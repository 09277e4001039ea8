"""The parameter table that ``eots identify`` prints: a unit on every row, a verdict column.

Rows are SI (ω_s also in deg/s); an unreliable parameter shows ``UNRELIABLE [n, …]``
and each distinct reason is printed once below the table as note ``[n]`` with the
parameters it concerns.
"""

from __future__ import annotations

import math
from typing import Any

#: Unit of each parameter as printed (SI, radians).
UNITS = {"Fc": "N m", "Fs": "N m", "omega_s": "rad/s", "sigma2": "N m s/rad",
         "sigma0": "N m/rad", "sigma1": "N m s/rad"}
#: Extra rows: a parameter shown again in another unit (name, unit, factor from SI).
ALSO = {"omega_s": ("omega_s", "deg/s", 180.0 / math.pi)}


def _cell(value: float | None, factor: float, spec: str) -> str:
    width = spec.split(".")[0]
    return format("—", f">{width}") if value is None else format(value * factor, spec)


def parameter_table(entries: dict[str, Any], reasons: dict[str, list[str]]) -> list[str]:
    """Lines of the table of ``{name: {"value", "stderr", "reliable", …}}`` entries with
    ``reasons`` (name → reasons against it); a ``truth`` and ``relative_error`` in the
    entries add those columns."""
    rows = {name: e for name, e in entries.items() if isinstance(e, dict) and "value" in e}
    truth = any("truth" in e for e in rows.values())
    head = f"{'parameter':10s} {'unit':>10s} " + (f"{'truth':>12s} " if truth else "") + \
        f"{'estimate':>12s} {'stderr':>10s} " + (f"{'error':>9s} " if truth else "") + "verdict"
    lines, notes = [head], {}
    for name, entry in rows.items():
        verdict = "reliable"
        if not entry["reliable"]:
            numbers = []
            for text in reasons.get(name) or [entry["reason"]]:
                note = notes.setdefault(text, (len(notes) + 1, []))
                note[1].append(name)
                numbers.append(str(note[0]))
            verdict = f"UNRELIABLE [{', '.join(numbers)}]"
        shown = [(name, UNITS.get(name, "SI"), 1.0)]
        if name in ALSO:
            shown.append(ALSO[name])
        for label, unit, factor in shown:
            line = f"{label:10s} {unit:>10s} "
            if truth:
                line += f"{_cell(entry['truth'], factor, '12.6g')} "
            line += (f"{_cell(entry['value'], factor, '12.6g')} "
                     f"{_cell(entry['stderr'], factor, '10.2g')} ")
            if truth:
                error = entry["relative_error"]
                line += f"{'—' if error is None else f'{100 * error:+8.2f}%':>9s} "
            lines.append(line + verdict)
    for text, (number, names) in notes.items():
        lines.append(f"[{number}] {', '.join(names)}: {text}")
    return lines
