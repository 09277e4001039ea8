"""Loop margins of a two-axis scenario's gimbal axes at the zero state (issue 21 item 7;
docs/frequency.md §10).

Each gimbal axis at the zero state (gimbal angles 0, base still, frictionless) is a
single-input loop: the drive voltage U turns the axis, θ' = ω,
ω' = (Kt/(R J))(U − Ke ω), with J the gimbal's inertia about that axis there
(:meth:`~eots.config.gimbal.Gimbal.azimuth_inertia` at θe = 0, J_Ey); the law reads
(θ, ω) and returns U. The law is linearised about zero by python-control's
``linearize`` (its states, inputs (angle, rate), output U; yd = yd' = yd'' = 0). The
loop is broken at the drive input, every loop of the law closed:
L(s) = −C(s) M(s) P(s) D(s), and ``control.stability_margins`` gives the gain margin,
the phase margin and their crossover frequencies.

Two models: ``ideal`` (M = D = 1: the ideal loop's continuous law) and ``rig``, with the
gyro's first-order lag on the rate (and on the gyro-held angle) in M and, in D, the
zero-order hold as half a sample and the computation delay as one sample, each a
Padé approximant of order :data:`PADE_ORDER`. Encoder quantisation, noise, the drive
limit and friction are left out: this is the linear part only.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import control
import numpy as np

from eots.config.gimbal_scenario import GimbalAxis, GimbalScenario
from eots.control.stepper import DigitalController

EPS = (1e-5, 1e-7)
"""Two finite-difference steps of the linearisation; Jacobians that differ between them
mark a law that is not differentiable at zero (a fractional power, a sign function)."""
PADE_ORDER = 6
"""Order of the delay's Padé approximant: its phase error at the Nyquist rate of a 1 kHz
rig with a 1.5 ms delay is below 0.1°."""


class NotLinearisable(ValueError):
    """The law has no derivative at the zero state."""


@dataclass(frozen=True)
class Margins:
    """One axis's loop at the drive input: the highest gain crossover (the loop's
    bandwidth), the smallest phase margin over the gain crossovers, the gain increase
    that destabilises it and where (phase crossover), and for a conditionally stable loop
    the gain *reduction* that does (``gain_reduction_margin_db``, a positive dB figure).
    ``None`` where the loop has no such crossing, or where the law is not linearisable
    (``note`` says why)."""

    model: str
    crossover_hz: float | None
    phase_margin_deg: float | None
    gain_margin_db: float | None
    phase_crossover_hz: float | None
    gain_reduction_margin_db: float | None
    closed_loop_stable: bool | None
    note: str = ""

    def to_dict(self) -> dict[str, float | str | bool | None]:
        return asdict(self)


def axis_inertia(scenario: GimbalScenario, axis: GimbalAxis) -> float:
    """J of the gimbal about ``axis`` at zero elevation (docs/gimbal.md §3)."""
    g = scenario.gimbal
    return g.azimuth_inertia(0.0) if axis.name == "azimuth" else g.elevation.y


def law_system(axis: GimbalAxis, sample_period: float) -> control.StateSpace:
    """The axis's law, linearised about the zero state: inputs (angle, rate), output U."""
    ctl = DigitalController(axis.controller, axis.controller_model,
                            sample_period=sample_period)
    x0 = ctl.state_vector

    def updfcn(t, x, u, params):
        ctl.set_state(x)
        return ctl.derivatives(u[0], u[1], (0.0, 0.0, 0.0))[1]

    def outfcn(t, x, u, params):
        ctl.set_state(x)
        return np.array([ctl.derivatives(u[0], u[1], (0.0, 0.0, 0.0))[0]])

    law = control.nlsys(updfcn, outfcn, inputs=["angle", "rate"], outputs=["voltage"],
                        states=list(ctl.state_names), name=f"{axis.name}-law")
    coarse, fine = (control.linearize(law, x0, np.zeros(2), eps=eps) for eps in EPS)
    for a, b in zip(control.ssdata(coarse), control.ssdata(fine), strict=True):
        if not (np.isfinite(a).all() and np.isfinite(b).all()) or not np.allclose(
                a, b, rtol=1e-3, atol=1e-9 * max(1.0, float(np.abs(b).max()))):
            raise NotLinearisable("no linear part: the law is not differentiable at the "
                                  "zero state")
    return _without_idle_states(fine)


def _without_idle_states(sys: control.StateSpace) -> control.StateSpace:
    """``sys`` less the states nothing drives (zero rows of A and B: a filter switched
    off), which stay at rest and would add poles at 0 (``minreal`` needs slycot)."""
    a, b, c, d = control.ssdata(sys)
    keep = ~(np.all(a == 0, axis=1) & np.all(b == 0, axis=1))
    if keep.all():
        return sys
    return control.ss(a[np.ix_(keep, keep)], b[keep], c[:, keep], d,
                      inputs=sys.input_labels, outputs=sys.output_labels)


def plant_system(scenario: GimbalScenario, axis: GimbalAxis) -> control.StateSpace:
    """U → (θ, ω) of the frictionless axis at the zero state."""
    m = axis.axis.motor
    j = axis_inertia(scenario, axis)
    b = m.torque_constant / (m.resistance * j)
    return control.ss([[0.0, 1.0], [0.0, -b * m.back_emf_constant]], [[0.0], [b]],
                      np.eye(2), np.zeros((2, 1)))


def _measurement(scenario: GimbalScenario, axis: GimbalAxis) -> control.StateSpace:
    """(θ, ω) → what the law reads on the rig: the gyro's lag on the rate, and on the
    angle when it is the gyro-held one."""
    lag = control.tf([1.0], [1.0 / (2 * math.pi * axis.gyro.bandwidth), 1.0])
    one = control.tf([1.0], [1.0])
    angle = lag if scenario.sensors.angle_source == "gyro" else one
    return control.ss(control.append(control.ss(angle), control.ss(lag)))


def axis_loop(scenario: GimbalScenario, axis_name: str, model: str = "rig"
              ) -> control.StateSpace:
    """The open loop L(s) of one gimbal axis (``"azimuth"``/``"elevation"``) at the zero
    state, broken at the drive input, as a python-control system (module docstring);
    ``model`` ``"ideal"`` or ``"rig"``. :class:`NotLinearisable` for a law without a
    derivative there, ValueError for a rig model without a gyro rate."""
    axis = {a.name: a for a in scenario.axes}[axis_name]
    if model not in ("ideal", "rig"):
        raise ValueError(f"model: 'ideal' or 'rig'; got {model!r}")
    law = law_system(axis, scenario.rig.sample_period)
    path = plant_system(scenario, axis)
    if model == "rig":
        if scenario.sensors.rate_source != "gyro" or axis.gyro is None:
            raise ValueError(f"rig margins model the gyro rate only; sensors.rate_source is "
                             f"{scenario.sensors.rate_source!r}")
        path = control.series(path, _measurement(scenario, axis))
        ts = scenario.rig.sample_period
        delay = ts / 2 + (ts if scenario.rig.computation_delay else 0.0)
        num, den = control.pade(delay, PADE_ORDER)
        path = control.series(control.ss(control.tf(num, den)), path)
    return -control.series(path, law)


def axis_margins(scenario: GimbalScenario, axis_name: str, model: str = "rig") -> Margins:
    """The :class:`Margins` of :func:`axis_loop` (``note`` says why where there are
    none)."""
    try:
        loop = axis_loop(scenario, axis_name, model)
    except ValueError as exc:  # NotLinearisable included
        return Margins(model, None, None, None, None, None, None, str(exc))
    with np.errstate(invalid="ignore"):
        gms, pms, _, wpcs, wgcs, _ = (np.atleast_1d(v) for v in
                                      control.stability_margins(loop, returnall=True))
    closed = control.feedback(loop, 1, sign=-1)
    stable = bool(np.all(np.real(control.poles(closed)) < 0))
    gain_up = [(g, w) for g, w in zip(gms, wpcs, strict=True) if np.isfinite(g) and g > 1]
    gain_down = [(g, w) for g, w in zip(gms, wpcs, strict=True) if 0 < g < 1]
    up = min(gain_up, default=(None, None))
    down = max(gain_down, default=(None, None))
    phases = [(p, w) for p, w in zip(pms, wgcs, strict=True) if np.isfinite(p)]
    pm, _ = min(phases, default=(None, None))
    crossover = max((w for _, w in phases), default=None)
    crossover = None if crossover is None else float(crossover) / (2 * math.pi)
    nyquist = 0.5 / scenario.rig.sample_period
    note = (f"crossover above the rig's Nyquist rate ({nyquist:g} Hz): the continuous "
            "model does not hold there" if model == "rig" and crossover is not None
            and crossover > nyquist else "")
    return Margins(
        model, crossover, None if pm is None else float(pm),
        None if up[0] is None else 20 * math.log10(float(up[0])),
        None if up[1] is None else float(up[1]) / (2 * math.pi),
        None if down[0] is None else -20 * math.log10(float(down[0])), stable, note)


def scenario_margins(scenario: GimbalScenario) -> dict[str, dict[str, dict]]:
    """Per axis and model, :func:`axis_margins` as dicts (the JSON of ``eots run
    --margins`` and of the stabilization page)."""
    models = ("ideal", "rig") if scenario.rig.mode == "rig" else ("ideal",)
    return {a.name: {m: axis_margins(scenario, a.name, m).to_dict() for m in models}
            for a in scenario.axes}
