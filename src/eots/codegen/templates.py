"""The built-in laws' C template: NFTSM (and its ablations), AIBSM and PID (jinja2).

The source mirrors one call of ``DigitalController.update`` (``eots.control``): the law,
the estimator rates, projection, exponential Euler for ẑ's relaxation and forward Euler
for the other states over one sample period, the clamp of the estimates, the
anti-windup of χ and the drive saturation. Operations keep the Python kernels' order
so that double precision agrees to rounding (checked sample for sample by the tests).
The header and the shared parts of the source are :mod:`eots.codegen.templates_common`'s;
:func:`constant_groups` and :func:`context` give the header's law constants and this
template's variables (``kind``, ``boundary``, ``estimator``, ``adaptation``,
``projection``).
"""

from __future__ import annotations

from eots.codegen.spec import Constants, ControllerSpec, motor_constants
from eots.codegen.templates_common import HEADER
from eots.config.controllers import AIBSMGains, Gains, NFTSMGains, PIDGains

STATES_COMMENT = ("Controller states, as DigitalController.state (docs/model.md §3, "
                  "docs/baselines.md).")
STATE_DOCS = {"zhat": "friction observer estimate of the bristle deflection, rad",
              "muhat": "estimate of mu", "nuhat": "estimate of nu",
              "deltahat": "disturbance estimate, N m",
              "integral": "chi = integral of e1 (AIBSM, PID), rad s"}


def has_estimator(spec: ControllerSpec) -> bool:
    """Whether the friction observer and adaptive laws run (docs/model.md §3)."""
    return isinstance(spec.gains, NFTSMGains | AIBSMGains) and \
        spec.gains.estimation.compensation


def law_constants(gains: Gains) -> Constants:
    """(name, value, unit) of the law's own gains."""
    if isinstance(gains, NFTSMGains):
        return [("K1", gains.k1, "rad^(1-phi1)"), ("K2", gains.k2, "s^phi2 rad^(1-phi2)"),
                ("PHI1", gains.phi1, "-"), ("PHI2", gains.phi2, "-"),
                ("K3", gains.k3, "rad/s^2"), ("K4", gains.k4, "1/s^2")]
    if isinstance(gains, AIBSMGains):
        return [("C1", gains.c1, "1/s"), ("C2", gains.c2, "1/s"), ("LAMBDA", gains.lam, "1/s^2"),
                ("K", gains.k, "rad/s^2")]
    if isinstance(gains, PIDGains):
        return [("KP", gains.kp, "1/s^2"), ("KI", gains.ki, "1/s^3"), ("KD", gains.kd, "1/s"),
                ("COULOMB_FF", gains.coulomb_ff, "N m"),
                ("VISCOUS_FF", gains.viscous_ff, "N m s/rad"),
                ("FF_WIDTH", gains.ff_width, "rad/s")]
    raise TypeError(f"not gains of a built-in law: {type(gains).__name__}")


def estimation_constants(spec: ControllerSpec) -> Constants:
    """Observer, adaptation, boundary-layer and projection constants (NFTSM, AIBSM)."""
    g = spec.gains
    if not isinstance(g, NFTSMGains | AIBSMGains):
        return []
    out = []
    if g.boundary_layer.kind != "none":
        unit = "rad" if isinstance(g, NFTSMGains) else "rad/s"
        out.append(("BL_WIDTH", g.boundary_layer.width, unit))
    if not g.estimation.compensation:
        return out
    est, f = g.estimation, spec.nominal.friction
    out.append(("GAMMA", est.gamma, "-"))
    if est.adaptation:
        out += [("ETA1", est.eta1, "-"), ("ETA2", est.eta2, "-"), ("ETA3", est.eta3, "-")]
    if est.projection:
        out += [("MU_LOW", f.mu_bounds.low, "-"), ("MU_HIGH", f.mu_bounds.high, "-"),
                ("NU_LOW", f.nu_bounds.low, "-"), ("NU_HIGH", f.nu_bounds.high, "-"),
                ("DELTA_BOUND", est.delta_bound, "N m"),
                ("Z_BOUND", f.bristle_bound, "rad, max(Fs, Fc)/sigma0")]
    return out


def axis_constants(spec: ControllerSpec) -> Constants:
    """The nominal axis values the law uses (friction only where the observer runs)."""
    out = motor_constants(spec)
    if has_estimator(spec):
        f = spec.nominal.friction
        out += [("SIGMA0", f.sigma0, "N m/rad"), ("SIGMA1", f.sigma1, "N m s/rad"),
                ("SIGMA2", f.sigma2, "N m s/rad"), ("FC", f.coulomb, "N m"),
                ("FS", f.stiction, "N m"), ("OMEGA_S", f.stribeck_velocity, "rad/s")]
    return out


def constant_groups(spec: ControllerSpec) -> list[tuple[str, Constants]]:
    """The header's groups of law constants, each titled with its source."""
    return [("nominal axis model (source: axis model)", axis_constants(spec)),
            ("law gains (source: gains)", law_constants(spec.gains)),
            ("observer, adaptation, boundary layer, projection (source: gains; mu, nu "
             "bounds and Z_BOUND: axis model)", estimation_constants(spec))]


def context(spec: ControllerSpec) -> dict:
    """The variables :data:`SOURCE` branches on."""
    g, estimator = spec.gains, has_estimator(spec)
    sliding = isinstance(g, NFTSMGains | AIBSMGains)
    return {"boundary": g.boundary_layer.kind if sliding else "none",
            "estimator": estimator,
            "adaptation": estimator and g.estimation.adaptation,
            "projection": estimator and g.estimation.projection}


SOURCE = """\
{% include "prelude" %}
{% if kind != "pid" %}

/* sgn(x), sat(x/width) or tanh(x/width) (docs/model.md §3 options): {{ boundary }} */
static {{ R }} switching({{ R }} x)
{
{% if boundary == "none" %}
    if (x > {{ L(0) }}) {
        return {{ L(1) }};
    }
    if (x < {{ L(0) }}) {
        return {{ L(-1) }};
    }
    return {{ L(0) }};
{% elif boundary == "sat" %}
    return clamp(x / {{ P }}_BL_WIDTH, {{ L(-1) }}, {{ L(1) }});
{% else %}
    return {{ M("tanh") }}(x / {{ P }}_BL_WIDTH);
{% endif %}
}
{% endif %}
{% if estimator %}

/* |w|/g(w), g(w) = (Fc + (Fs - Fc) exp(-(w/ws)^2))/sigma0 (eq. 3-4), nominal friction */
static {{ R }} relaxation({{ R }} omega)
{
    const {{ R }} r = omega / {{ P }}_OMEGA_S;
    const {{ R }} x = r * r;
    const {{ R }} dip = x < {{ L(746) }} ? ({{ P }}_FS - {{ P }}_FC) * {{ M("exp") }}(-x)
                             : {{ L(0) }};
    return {{ M("fabs") }}(omega) / (({{ P }}_FC + dip) / {{ P }}_SIGMA0);
}
{% if projection %}

/* projection: no motion further out of [low, high] (docs/model.md §3a.2) */
static {{ R }} project({{ R }} rate, {{ R }} value, {{ R }} low, {{ R }} high)
{
    if (value >= high && rate > {{ L(0) }}) {
        return {{ L(0) }};
    }
    if (value <= low && rate < {{ L(0) }}) {
        return {{ L(0) }};
    }
    return rate;
}
{% endif %}

/* Observer and adaptive laws driven by q (corrected eq. 37-41), advanced over one sample:
   exponential Euler for the relaxation of zhat, forward Euler for the others. */
static void estimate({{ prefix }}_state *s, {{ R }} omega, {{ R }} a, {{ R }} q)
{
    const {{ R }} kappa = {{ P }}_SIGMA0 - {{ P }}_SIGMA1 * a;
    const {{ R }} w = q / {{ P }}_J;
    {{ "const " if not projection }}{{ R }} dz = omega - a * s->zhat - {{ P }}_GAMMA * w * kappa;
{% if adaptation %}
    {{ "const " if not projection }}{{ R }} dmu = -{{ P }}_ETA2 * w
        * (s->zhat * kappa + {{ P }}_SIGMA1 * omega);
    {{ "const " if not projection }}{{ R }} dnu = -{{ P }}_ETA3 * w * {{ P }}_SIGMA2 * omega;
    {{ "const " if not projection }}{{ R }} ddelta = -{{ P }}_ETA1 * w;
{% endif %}
{% if projection %}
    dz = project(dz, s->zhat, -{{ P }}_Z_BOUND, {{ P }}_Z_BOUND);
{% if adaptation %}
    dmu = project(dmu, s->muhat, {{ P }}_MU_LOW, {{ P }}_MU_HIGH);
    dnu = project(dnu, s->nuhat, {{ P }}_NU_LOW, {{ P }}_NU_HIGH);
    ddelta = project(ddelta, s->deltahat, -{{ P }}_DELTA_BOUND, {{ P }}_DELTA_BOUND);
{% endif %}
{% endif %}
    if (a > {{ L(0) }}) {
        const {{ R }} decay = {{ M("exp") }}(-a * {{ P }}_SAMPLE_PERIOD);
        s->zhat = decay * s->zhat + ({{ L(1) }} - decay) / a * (dz + a * s->zhat);
    } else {
        s->zhat += {{ P }}_SAMPLE_PERIOD * dz;
    }
{% if adaptation %}
    s->muhat += {{ P }}_SAMPLE_PERIOD * dmu;
    s->nuhat += {{ P }}_SAMPLE_PERIOD * dnu;
    s->deltahat += {{ P }}_SAMPLE_PERIOD * ddelta;
{% endif %}
{% if projection %}
    s->zhat = clamp(s->zhat, -{{ P }}_Z_BOUND, {{ P }}_Z_BOUND);
    s->muhat = clamp(s->muhat, {{ P }}_MU_LOW, {{ P }}_MU_HIGH);
    s->nuhat = clamp(s->nuhat, {{ P }}_NU_LOW, {{ P }}_NU_HIGH);
    s->deltahat = clamp(s->deltahat, -{{ P }}_DELTA_BOUND, {{ P }}_DELTA_BOUND);
{% endif %}
}
{% endif %}
{% if kind != "nftsm" %}
{% include "integrator_rate" %}
{% endif %}

{% include "init_and_step" %}
    const {{ R }} e1 = angle_meas - yd;
{% if kind == "nftsm" %}
    /* surface (eq. 24), rho, and the corrected law (eq. 36), docs/model.md §2-3 */
    const {{ R }} e2 = omega - yd_rate;
    const {{ R }} p1 = {{ M("pow") }}({{ M("fabs") }}(e1), {{ P }}_PHI1 - {{ L(1) }});
    const {{ R }} p2 = {{ M("pow") }}({{ M("fabs") }}(e2), {{ P }}_PHI2 - {{ L(1) }});
    const {{ R }} sliding = e1 + {{ P }}_K1 * e1 * p1 + {{ P }}_K2 * e2 * p2;
    const {{ R }} rho = {{ P }}_K2 * {{ P }}_PHI2 * p2;
    const {{ R }} sig_e2 = e2 != {{ L(0) }} ? e2 / p2 : {{ L(0) }};
    const {{ R }} shaping = sig_e2 * ({{ L(1) }} + {{ P }}_K1 * {{ P }}_PHI1 * p1)
        / ({{ P }}_K2 * {{ P }}_PHI2);
{% elif kind == "aibsm" %}
    /* virtual rate command and e2 (docs/baselines.md §1) */
    const {{ R }} alpha1 = yd_rate - {{ P }}_C1 * e1 - {{ P }}_LAMBDA * s->integral;
    const {{ R }} alpha1_rate = yd_accel - {{ P }}_C1 * (omega - yd_rate) - {{ P }}_LAMBDA * e1;
    const {{ R }} e2 = omega - alpha1;
{% else %}
    /* PID with friction feed-forward (docs/baselines.md §2) */
    const {{ R }} e2 = omega - yd_rate;
    const {{ R }} friction_ff = {{ P }}_COULOMB_FF * {{ M("tanh") }}(omega / {{ P }}_FF_WIDTH)
        + {{ P }}_VISCOUS_FF * omega;
    const {{ R }} torque = {{ P }}_J
        * (yd_accel - {{ P }}_KP * e1 - {{ P }}_KI * s->integral - {{ P }}_KD * e2)
        + {{ P }}_KT * {{ P }}_KE / {{ P }}_R * omega + friction_ff;
    const {{ R }} u_raw = torque * {{ P }}_R / {{ P }}_KT;
{% endif %}
{% if kind != "pid" %}
{% if estimator %}
    const {{ R }} a = relaxation(omega);
    const {{ R }} kappa = {{ P }}_SIGMA0 - {{ P }}_SIGMA1 * a;
    const {{ R }} friction_hat = s->muhat * s->zhat * kappa
        + (s->muhat * {{ P }}_SIGMA1 + s->nuhat * {{ P }}_SIGMA2) * omega;
    const {{ R }} feedforward = friction_hat + s->deltahat;
{% else %}
    const {{ R }} feedforward = {{ L(0) }}; /* no friction compensation */
{% endif %}
{% if kind == "nftsm" %}
    const {{ R }} bracket = yd_accel + {{ P }}_KT * {{ P }}_KE / ({{ P }}_J * {{ P }}_R) * omega
        + feedforward / {{ P }}_J - shaping - {{ P }}_K3 * switching(sliding)
        - {{ P }}_K4 * sliding;
{% else %}
    const {{ R }} bracket = alpha1_rate + {{ P }}_KT * {{ P }}_KE / ({{ P }}_J * {{ P }}_R) * omega
        + feedforward / {{ P }}_J - e1 - {{ P }}_C2 * e2 - {{ P }}_K * switching(e2);
{% endif %}
    const {{ R }} u_raw = bracket * {{ P }}_J * {{ P }}_R / {{ P }}_KT;
{% endif %}
    (void)t; /* the law is time-invariant */
{% if estimator %}
    estimate(s, omega, a, {{ "rho * sliding" if kind == "nftsm" else "e2" }});
{% elif kind == "nftsm" %}
    (void)rho; /* the estimator it would drive is off; the states stay at their */
    (void)s;   /* initial values */
{% endif %}
{% if kind != "nftsm" %}
    s->integral += {{ P }}_SAMPLE_PERIOD * integrator_rate(e1, u_raw);
{% endif %}
    return clamp(u_raw, -{{ P }}_DRIVE_LIMIT, {{ P }}_DRIVE_LIMIT);
}
{% include "rate_estimator" %}
"""

__all__ = ["HEADER", "SOURCE", "STATES_COMMENT", "STATE_DOCS", "constant_groups", "context"]
