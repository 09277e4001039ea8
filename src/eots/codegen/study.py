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

from eots.analysis.metrics import rms, steady_window
from eots.codegen.build import build
from eots.codegen.closed_loop import close_loop
from eots.codegen.render import render
from eots.codegen.spec import ControllerSpec
from eots.config.scenario import Scenario
from eots.control.registry import codegen_ids
from eots.control.stepper import DigitalController, Reference
from eots.sim.simulate import CoarseEncoderWarning, simulate

RMS_WARNING_FRACTION = 0.10  # issue 11: warn when float moves the RMS error by more
PERTURBATIONS = (1e-8, 1e-7, 1e-6)  # rad, initial-angle offsets of the sensitivity runs


@dataclass(frozen=True)
class Errors:
    """Tracking error of one run in degrees: RMS, max |e|, RMS over the last 20 %."""

    rms: float
    max: float
    steady_rms: float

    @classmethod
    def of(cls, t: np.ndarray, e: np.ndarray) -> Errors:
        late = steady_window(t)
        return cls(math.degrees(rms(t, e)), math.degrees(float(np.max(np.abs(e)))),
                   math.degrees(rms(t[late], e[late])))


def _change(new: float, old: float) -> float:
    return (new - old) / old if old > 0 else (0.0 if new == old else math.inf)


@dataclass(frozen=True)
class PrecisionResult:
    """One row of the study: replay difference (V), and the errors of the engine's double
    run, of the float closed loop (None if it diverged) and of the perturbed double runs."""

    scenario: str
    controller: str
    replay_max_du: float
    double: Errors
    single: Errors | None
    perturbed: tuple[Errors, ...]
    float_diverged_at: float | None

    def change(self, measure: str) -> float:
        """Relative change of ``measure`` (``rms``, ``steady_rms``) from double to float;
        inf when the float loop diverged."""
        if self.single is None:
            return math.inf
        return _change(getattr(self.single, measure), getattr(self.double, measure))

    def sensitivity(self, measure: str) -> float:
        """Largest |relative change| of ``measure`` in the perturbed double runs."""
        old = getattr(self.double, measure)
        return max(abs(_change(getattr(p, measure), old)) for p in self.perturbed)

    @property
    def warns(self) -> bool:
        """Float moves the RMS error, or its last-20 % RMS, by more than 10 %."""
        return any(abs(self.change(m)) > RMS_WARNING_FRACTION for m in ("rms", "steady_rms"))

    def header_notes(self) -> tuple[str, ...]:
        """Lines for the float header comment."""
        head = (f"Float precision study on scenario {self.scenario!r} (docs/codegen.md): replay "
                f"max |U_float - U_double| = {self.replay_max_du:.3g} V;")
        if self.single is None:
            return (head, f"closed loop on the rig plant DIVERGED at t = "
                          f"{self.float_diverged_at:.4g} s.",
                    "WARNING: the float controller does not hold this loop; use double.")
        d, f = self.double, self.single
        loop = (f"closed loop on the rig plant, float vs double: RMS error {f.rms:.4g} vs "
                f"{d.rms:.4g} deg ({100 * self.change('rms'):+.1f} %), last 20 % "
                f"{f.steady_rms:.4g} vs {d.steady_rms:.4g} deg "
                f"({100 * self.change('steady_rms'):+.1f} %), max {f.max:.4g} vs {d.max:.4g} deg;")
        spread = (f"the double loop itself moves by up to {100 * self.sensitivity('rms'):.1f} % "
                  f"(last 20 %: {100 * self.sensitivity('steady_rms'):.1f} %) when started "
                  "1e-8..1e-6 rad off.")
        lines = [head, loop, spread]
        if self.warns:
            within = all(abs(self.change(m)) <= self.sensitivity(m) for m in ("rms", "steady_rms"))
            lines.append(f"WARNING: float changes the closed-loop RMS error by more than "
                         f"{100 * RMS_WARNING_FRACTION:.0f} %"
                         + (" (no more than tiny perturbations move the double loop)" if within
                            else "") + ": check the loop on the target or use double.")
        return tuple(lines)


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
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseEncoderWarning)  # the scenario's, said by `run`
        result = simulate(scenario)
        perturbed = tuple(Errors.of(r.t, r.error) for r in (
            simulate(scenario.with_(initial_angle=scenario.initial_angle + d))
            for d in PERTURBATIONS))
    du = replay_difference(scenario, result, single)
    run = close_loop(scenario, single)
    single_errors = Errors.of(run.t, run.error) if run.diverged_at is None else None
    return PrecisionResult(scenario.name, spec.controller_id, du, Errors.of(result.t, result.error),
                           single_errors, perturbed, run.diverged_at)


def table(rows: list[PrecisionResult]) -> str:
    """The Markdown table of docs/codegen.md (⚠: the header warns)."""
    out = ["| scenario | controller | replay max \\|ΔU\\| (V) | RMS double (°) | RMS float (°) "
           "| change | double spread | last-20 % RMS double (°) | float (°) | change "
           "| double spread | max double (°) | max float (°) |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        d, f = r.double, r.single
        cells = [r.scenario, r.controller, f"{r.replay_max_du:.2g}", f"{d.rms:.4g}"]
        if f is None:
            cells += [f"diverged at {r.float_diverged_at:.4g} s ⚠", "—",
                      f"{100 * r.sensitivity('rms'):.1f} %", f"{d.steady_rms:.4g}", "—", "—",
                      f"{100 * r.sensitivity('steady_rms'):.1f} %", f"{d.max:.4g}", "—"]
        else:
            flag = {m: " ⚠" if abs(r.change(m)) > RMS_WARNING_FRACTION else ""
                    for m in ("rms", "steady_rms")}
            cells += [f"{f.rms:.4g}", f"{100 * r.change('rms'):+.1f} %{flag['rms']}",
                      f"{100 * r.sensitivity('rms'):.1f} %", f"{d.steady_rms:.4g}",
                      f"{f.steady_rms:.4g}",
                      f"{100 * r.change('steady_rms'):+.1f} %{flag['steady_rms']}",
                      f"{100 * r.sensitivity('steady_rms'):.1f} %", f"{d.max:.4g}", f"{f.max:.4g}"]
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    from eots.codegen.provenance import load_with_provenance
    from eots.codegen.spec import spec_from_scenario

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", nargs="+", default=["sine", "multisine", "step"])
    parser.add_argument("--controllers", nargs="+", default=list(codegen_ids()))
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
