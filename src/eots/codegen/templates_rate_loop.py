"""The rate-loop stabilizer's C template (docs/rate_loop.md §1, eqs. R1–R6; jinja2).

The source mirrors one call of ``DigitalController.update`` for
``eots.control.rate_loop.rate_loop_law``: the outer angle loop and the PI rate loop, the
lead/lag and the notch (compiled in only when the gains have them), the optional
nominal friction feed-forward, the motor conversion and the drive saturation; then
the states over one sample period as the engine advances them (``sample_update``):
forward Euler for χ_θ, χ_ω and q1, exponential Euler for x_L and q2 with their decay
ωp and 2ζp ωn, every rate taken at the sample's start. The integrators freeze while
the drive saturates and their error would deepen it (``integrator_rate``); an
integrator whose gain is 0 is not generated and its state stays 0, as in Python.
Operations keep the law's order, so double precision agrees to rounding. The decay
factors e^(−ωp Ts) and e^(−2ζp ωn Ts) are header constants, computed when generating
with the same ``exp`` the engine calls at run time.
"""

from __future__ import annotations

import math

from eots.codegen.spec import Constants, ControllerSpec, motor_constants
from eots.codegen.templates_common import HEADER
from eots.config.controllers import RateLoopGains

STATES_COMMENT = ("Controller states, as DigitalController.state (docs/rate_loop.md §1); "
                  "0 if off.")
STATE_DOCS = {"angle_integral": "chi_theta = integral of e_theta (outer loop), rad s",
              "rate_integral": "chi_omega = integral of e_omega (rate loop), rad",
              "lead": "lead/lag state x_L, rad/s^2",
              "notch_position": "notch state q1, rad",
              "notch_rate": "notch state q2 = q1', rad/s"}


def _gains(spec: ControllerSpec) -> RateLoopGains:
    if not isinstance(spec.gains, RateLoopGains):
        raise TypeError(f"not rate-loop gains: {type(spec.gains).__name__}")
    return spec.gains


def constant_groups(spec: ControllerSpec) -> list[tuple[str, Constants]]:
    """Axis values, gains and filter constants; a zero integral gain, a filter that is
    off and the feed-forward when off have none."""
    g, ts, f = _gains(spec), spec.sample_period, spec.nominal.friction
    axis = motor_constants(spec)
    if g.friction_ff:
        axis += [("FC", f.coulomb, "N m"), ("SIGMA2", f.sigma2, "N m s/rad")]
    law: Constants = [("K_THETA", g.k_theta, "1/s")]
    if g.ki_theta != 0.0:
        law.append(("KI_THETA", g.ki_theta, "1/s^2"))
    law.append(("KP_RATE", g.kp_rate, "1/s"))
    if g.ki_rate != 0.0:
        law.append(("KI_RATE", g.ki_rate, "1/s^2"))
    if g.friction_ff:
        law.append(("FF_WIDTH", g.ff_width, "rad/s, tanh(omega/FF_WIDTH)"))
    filters: Constants = []
    if g.lead is not None:
        filters += [("LEAD_ZERO", g.lead_zero, f"rad/s, 2 pi x {g.lead.zero:g} Hz"),
                    ("LEAD_POLE", g.lead_pole, f"rad/s, 2 pi x {g.lead.pole:g} Hz"),
                    ("LEAD_DECAY", math.exp(-g.lead_pole * ts), "exp(-LEAD_POLE Ts)")]
    if g.notch is not None:
        relax = 2.0 * g.notch_zeta_pole * g.notch_omega
        filters += [("NOTCH_OMEGA", g.notch_omega, f"rad/s, 2 pi x {g.notch.frequency:g} Hz"),
                    ("NOTCH_ZETA_POLE", g.notch_zeta_pole, "-, damping"),
                    ("NOTCH_ZETA_ZERO", g.notch_zeta_zero, "-, depth x damping"),
                    ("NOTCH_DECAY", math.exp(-relax * ts),
                     "exp(-2 NOTCH_ZETA_POLE NOTCH_OMEGA Ts)")]
    return [("nominal axis model (source: axis model)", axis),
            ("law gains (source: gains)", law),
            ("lead/lag and notch (source: gains; the decays with the sample period)", filters)]


def context(spec: ControllerSpec) -> dict:
    """The variables :data:`SOURCE` branches on: which parts run."""
    g = _gains(spec)
    return {"angle_integral": g.ki_theta != 0.0, "rate_integral": g.ki_rate != 0.0,
            "lead": g.lead is not None, "notch": g.notch is not None,
            "friction_ff": g.friction_ff}


SOURCE = """\
{% include "prelude" %}
{% if angle_integral or rate_integral %}
{% include "integrator_rate" %}
{% endif %}

{% include "init_and_step" %}
    /* outer angle loop: held-angle error and rate command (R1), rate error (R2) */
    const {{ R }} e_theta = angle_meas - yd;
{% if angle_integral %}
    const {{ R }} omega_cmd = yd_rate - {{ P }}_K_THETA * e_theta
        - {{ P }}_KI_THETA * s->angle_integral;
{% else %}
    const {{ R }} omega_cmd = yd_rate - {{ P }}_K_THETA * e_theta; /* no outer integral */
{% endif %}
    const {{ R }} e_omega = omega - omega_cmd;
    /* PI rate loop (R3), rad/s^2 */
{% if rate_integral %}
    const {{ R }} v = -{{ P }}_KP_RATE * e_omega
        - {{ P }}_KI_RATE * s->rate_integral;
{% else %}
    const {{ R }} v = -{{ P }}_KP_RATE * e_omega; /* no rate integral */
{% endif %}
{% set v_in = "v_lead" if lead else "v" %}
{% if lead %}
    /* lead/lag (R4): v_L = (wp/wz) v + (1 - wp/wz) x_L, x_L' = wp (v - x_L) */
    const {{ R }} lead_ratio = {{ P }}_LEAD_POLE / {{ P }}_LEAD_ZERO;
    const {{ R }} d_lead = {{ P }}_LEAD_POLE * (v - s->lead);
    const {{ R }} v_lead = lead_ratio * v + ({{ L(1) }} - lead_ratio) * s->lead;
    const {{ R }} lead_step = ({{ L(1) }} - {{ P }}_LEAD_DECAY) / {{ P }}_LEAD_POLE;
{% endif %}
{% if notch %}
    /* notch (R5): q1' = q2, q2' = v_L - wn^2 q1 - 2 zp wn q2, v_N = v_L - 2 (zp - zz) wn q2 */
    const {{ R }} wn = {{ P }}_NOTCH_OMEGA;
    const {{ R }} q2 = s->notch_rate;
    const {{ R }} notch_relax = {{ L(2) }} * {{ P }}_NOTCH_ZETA_POLE * wn;
    const {{ R }} notch_step = ({{ L(1) }} - {{ P }}_NOTCH_DECAY) / notch_relax;
    const {{ R }} d_q2 = {{ v_in }} - wn * wn * s->notch_position
        - {{ L(2) }} * {{ P }}_NOTCH_ZETA_POLE * wn * q2;
    const {{ R }} v_notch = {{ v_in }}
        - {{ L(2) }} * ({{ P }}_NOTCH_ZETA_POLE - {{ P }}_NOTCH_ZETA_ZERO) * wn * q2;
{% endif %}
{% set v_cmd = "v_notch" if notch else v_in %}
{% if friction_ff %}
    /* nominal friction feed-forward Fc tanh(omega/eps) + sigma2 omega */
    const {{ R }} friction_ff = {{ P }}_FC * {{ M("tanh") }}(omega / {{ P }}_FF_WIDTH)
        + {{ P }}_SIGMA2 * omega;
{% else %}
    const {{ R }} friction_ff = {{ L(0) }}; /* no friction feed-forward */
{% endif %}
    /* drive voltage (R6): (R/Kt) [J (yd'' + v_N) + (Kt Ke/R) omega + friction] */
    const {{ R }} torque = {{ P }}_J * (yd_accel + {{ v_cmd }})
        + {{ P }}_KT * {{ P }}_KE / {{ P }}_R * omega + friction_ff;
    const {{ R }} u_raw = torque * {{ P }}_R / {{ P }}_KT;
    (void)t; /* the law is time-invariant */
    /* the states over one sample, from their rates at its start: forward Euler, and
       exponential Euler for the decays of x_L and q2 */
{% if angle_integral %}
    s->angle_integral += {{ P }}_SAMPLE_PERIOD * integrator_rate(e_theta, u_raw);
{% endif %}
{% if rate_integral %}
    s->rate_integral += {{ P }}_SAMPLE_PERIOD * integrator_rate(e_omega, u_raw);
{% endif %}
{% if lead %}
    s->lead = {{ P }}_LEAD_DECAY * s->lead
        + lead_step * (d_lead + {{ P }}_LEAD_POLE * s->lead);
{% endif %}
{% if notch %}
    s->notch_position += {{ P }}_SAMPLE_PERIOD * q2;
    s->notch_rate = {{ P }}_NOTCH_DECAY * q2 + notch_step * (d_q2 + notch_relax * q2);
{% endif %}
{% if not (angle_integral or rate_integral or lead or notch) %}
    (void)s; /* no integrator and no filter: the states stay at their initial values */
{% endif %}
    return clamp(u_raw, -{{ P }}_DRIVE_LIMIT, {{ P }}_DRIVE_LIMIT);
}
{% include "rate_estimator" %}
"""

__all__ = ["HEADER", "SOURCE", "STATES_COMMENT", "STATE_DOCS", "constant_groups", "context"]
