"""Float precision study of a generated controller (issue 11 item 3; docs/codegen.md).

For one scenario and controller:

1. replay: the float C step is fed the measurement sequence of the engine's (double)
   run and compared with ``DigitalController.update`` sample for sample: the largest
   |U_float − U_double|;
2. closed loop: the float C controller (and its float rate estimator) closes the rig
   loop on the simulated plant (:func:`eots.codegen.closed_loop.close_loop`); its RMS
   and max error are compared with the engine's double run;
3. sensitivity: the engine's double runs from initial angles 1e-8, 1e-7 and 1e-6 rad
   off (under 1 % of a 0.01° encoder count) show how far the RMS error moves under any
   tiny perturbation of these quantisation-driven loops; a float change is read
   against that spread.

Run ``python -m eots.codegen.study`` for the table in docs/codegen.md.
"""

from __future__ import annotations

import argparse
import math
import tempfile
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eots.analysis.metrics import rms
from eots.codegen.build import build
from eots.codegen.closed_loop import close_loop
from eots.codegen.render import render
from eots.codegen.spec import ControllerSpec
from eots.config.presets import CONTROLLER_IDS
from eots.config.scenario import Scenario
from eots.control.stepper import DigitalController, Reference
from eots.sim.simulate import simulate

RMS_WARNING_FRACTION = 0.10  # issue 11: warn when float moves the RMS error by more
PERTURBATIONS = (1e-8, 1e-7, 1e-6)  # rad, initial-angle offsets of the sensitivity runs


@dataclass(frozen=True)
class PrecisionResult:
    """One row of the study; angles in degrees, voltages in V."""

    scenario: str
    controller: str
    replay_max_du: float
    rms_double: float
    rms_float: float
    rms_perturbed: tuple[float, ...]
    max_double: float
    max_float: float
    float_diverged_at: float | None

    @property
    def rms_change(self) -> float:
        """(RMS_float − RMS_double)/RMS_double; inf when the float loop diverged."""
        if self.float_diverged_at is not None:
            return math.inf
        return (self.rms_float - self.rms_double) / self.rms_double

    @property
    def sensitivity(self) -> float:
        """Largest |RMS change| of the double loop under the initial-angle offsets."""
        return max(abs(p - self.rms_double) for p in self.rms_perturbed) / self.rms_double

    @property
    def warns(self) -> bool:
        return abs(self.rms_change) > RMS_WARNING_FRACTION

    def header_notes(self) -> tuple[str, ...]:
        """Lines for the float header comment."""
        head = (f"Float precision study on scenario {self.scenario!r} (docs/codegen.md): replay "
                f"max |U_float - U_double| = {self.replay_max_du:.3g} V;")
        if self.float_diverged_at is not None:
            loop = f"closed loop on the rig plant DIVERGED at t = {self.float_diverged_at:.4g} s."
        else:
            loop = (f"closed loop on the rig plant: RMS error {self.rms_float:.4g} deg vs "
                    f"{self.rms_double:.4g} deg in double ({100 * self.rms_change:+.1f} %; "
                    f"max {self.max_float:.4g} deg vs {self.max_double:.4g} deg; the double "
                    f"loop itself moves by up to {100 * self.sensitivity:.1f} % when started "
                    f"1e-8..1e-6 rad off).")
        lines = [head, loop]
        if self.warns:
            within = (" (within the double loop's own sensitivity)"
                      if abs(self.rms_change) <= self.sensitivity else "")
            lines.append(f"WARNING: float changes the closed-loop RMS error by more than "
                         f"{100 * RMS_WARNING_FRACTION:.0f} %{within}: check the loop on the "
                         "target or use double.")
        return tuple(lines)


def _degrees(t: np.ndarray, e: np.ndarray) -> tuple[float, float]:
    return math.degrees(rms(t, e)), math.degrees(float(np.max(np.abs(e))))


def replay_difference(scenario: Scenario, result, ctl) -> float:
    """max |U_C − U_Python| over the logged measurement sequence of ``result``."""
    ref = DigitalController(scenario.controller, scenario.controller_model,
                            sample_period=scenario.rig.sample_period,
                            drive_limit=scenario.rig.drive_limit)
    ctl.reset()
    worst = 0.0
    for k in range(len(result.t)):
        args = (result.t[k], result.angle_meas[k], result.rate_meas[k], result.yd[k],
                result.yd_rate[k], result.yd_accel[k])
        u_py = ref.update(args[0], args[1], args[2], Reference(*args[3:]))
        worst = max(worst, abs(ctl.step(*args) - u_py))
    return worst


def precision_study(scenario: Scenario, spec: ControllerSpec, folder: Path) -> PrecisionResult:
    """Replay, closed-loop and sensitivity comparison of float against double."""
    single = build(render(spec, "float"), folder)
    result = simulate(scenario)
    du = replay_difference(scenario, result, single)
    run = close_loop(scenario, single)
    rms_d, max_d = _degrees(result.t, result.error)
    rms_p = tuple(_degrees(r.t, r.error)[0] for r in (
        simulate(scenario.with_(initial_angle=scenario.initial_angle + d))
        for d in PERTURBATIONS))
    rms_f, max_f = _degrees(run.t, run.error) if run.diverged_at is None else (math.nan,) * 2
    return PrecisionResult(scenario.name, spec.controller_id, du, rms_d, rms_f, rms_p, max_d,
                           max_f, run.diverged_at)


def table(rows: list[PrecisionResult]) -> str:
    """The Markdown table of docs/codegen.md."""
    out = ["| scenario | controller | replay max \\|ΔU\\| (V) | RMS double (°) | RMS float (°) "
           "| change | double, θ0 offset: largest change | max double (°) | max float (°) |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r.float_diverged_at is not None:
            float_cells = f"diverged at {r.float_diverged_at:.4g} s | — "
            max_cell = "—"
        else:
            flag = " ⚠" if r.warns else ""
            float_cells = f"{r.rms_float:.4g} | {100 * r.rms_change:+.1f} %{flag}"
            max_cell = f"{r.max_float:.4g}"
        out.append(f"| {r.scenario} | {r.controller} | {r.replay_max_du:.2g} | "
                   f"{r.rms_double:.4g} | {float_cells} | {100 * r.sensitivity:.1f} % | "
                   f"{r.max_double:.4g} | {max_cell} |")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    from eots.codegen.provenance import load_with_provenance
    from eots.codegen.spec import spec_from_scenario

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", nargs="+", default=["sine", "multisine", "step"])
    parser.add_argument("--controllers", nargs="+", default=list(CONTROLLER_IDS))
    args = parser.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as tmp, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name in args.scenarios:
            for cid in args.controllers:
                sc, prov = load_with_provenance(name, cid)
                spec = spec_from_scenario(sc, cid, provenance=prov)
                rows.append(precision_study(sc, spec, Path(tmp) / f"{name}-{cid}"))
    print(table(rows))


if __name__ == "__main__":
    main()
