"""The closed-loop engine: one numba kernel for every controller (docs/model.md §1 "Numerics").

State X = [θ, ω, z, controller states…] (the controller's states are named by its
:class:`~eots.control.registry.ControllerKind`). A fixed step h advances it by an
exponential RK4 (Cox & Matthews' ETDRK4, :mod:`eots.sim.etdrk4`; :func:`_stages`) in the
variables Y = [θ, p, z, ẑ, …], where the generalized momentum p = J ω + μ σ1 z replaces ω.
The linear bristle relaxation −|ω|/g(ω)·z of the plant (and of the observer's ẑ) is
frozen at the step's start and integrated exactly, the rest to fourth order. Both choices
matter at slew speed, where z relaxes at a = |ω|/g(ω) ≫ 1/h (docs/model.md §1):

- in (θ, ω, z) the damping term σ1 z' of eq. 5 turns into an impulse inside each step
  that RK stage samples cannot integrate: an integrating-factor RK4 there is unstable
  above ~1 rad/s at h = 1e-4 s (step-map eigenvalue 1.02 at 10 rad/s on
  ``paper-2019-swapped``). In p the term is absorbed (p' = T_m − μσ0 z − νσ2 ω − Δ) and
  z's relaxation is the only stiff term left;
- a Lawson (integrating-factor) RK4 settles z at (1 + 4e^(−ah/2) + e^(−ah)) ah /
  (6 (1 − e^(−ah))) times its true value g(ω) sgn(ω): 18 % too high at a h = 5.7
  (10 rad/s, h = 1e-4 s on ``paper-2019``), about a h/6 beyond. ETDRK4 is exact for a
  constant forcing and settles z exactly.

Modes:
- ideal: the controller's states integrate with the plant's, and the law is evaluated
  at every RK stage (a continuous controller);
- rig: the controller runs every ``ts`` from the quantised, noisy angle and an
  estimated rate, its output held (ZOH), optionally delayed by one sample; the plant
  runs ``substeps`` steps per sample.

A logged row at time t holds the state at t and the values computed from it; in rig mode
the controller states logged over [t_k, t_k+1) are those the held U was computed from.
``logs`` has one row per name in ``LOG_COLUMNS`` followed by one per controller state,
and one column per logged time. Status: 0 ok, 1 non-finite state, 2 |ω| too large.

Inputs are the namedtuples of :mod:`eots.sim.inputs`. The controller's law is data: the
address of its compiled adapter in ``ControllerInputs.law``, called through
:func:`eots.sim.law_call.call_law`, so this module is compiled and cached once for every
controller kind (docs/numerics.md "One engine"). Entry points: ``run_ideal``,
``run_rig``, ``sample_update``, ``evaluate``, and ``run_batch_ideal``, which runs many
scenarios in one call per thread (:mod:`eots.sim.batch`; rig batches run in
:mod:`eots.sim.lockstep`, per run through :func:`_batch_rig_run`).

In rig mode the plant (θ, ω, z) steps alone with U held, as the first instance of the
plant interface of :mod:`eots.sim.etdrk4` (``_axis_*``), one sample at a time through
:func:`eots.sim.rig_sample.plant_over_sample`.

Performance: the stepping kernels run without the Numba runtime (see the note above
:func:`_load_start`), work arrays are allocated once per run, the reference and disturbance
are evaluated once per distinct stage time (t, t + h/2, t + h), and the exponentials
are skipped where the relaxation rate is zero.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from eots.control.common import saturate
from eots.control.discrete import clamp, exponential_euler
from eots.control.params import UMAX
from eots.model.axis import momentum, momentum_rates, rate_from_momentum
from eots.sim import etdrk4 as etd
from eots.sim.inputs import ControllerInputs, RigInputs, Signals, Steps
from eots.sim.law_call import call_law
from eots.sim.rate_estimators import MEMORY, estimate_rate
from eots.sim.rig_sample import plant_over_sample
from eots.sim.running_metrics import accumulate
from eots.sim.status import (
    INTERRUPTED,
    NONFINITE,
    OK,
    STOP_EVERY_STEPS,
    TOO_FAST,
    after_sample,
    stop_asked,
)
from eots.sim.waveforms import disturbance_at, reference_at, reference_sample

N_PLANT = 3  # θ, ω, z
PLANT_STATES = ("angle", "rate", "bristle")
LOG_COLUMNS = (
    "t", "yd", "yd_rate", "yd_accel", "angle", "rate", "bristle", "voltage", "friction",
    "disturbance", "angle_meas", "rate_meas", "sliding", "friction_est",
)
N_LOG = len(LOG_COLUMNS)  # then one row per controller state

# out = [U, F_f, Δ, s, F̂, yd, yd', yd'']
_OUT_SIZE = 8
_NO_SIG = (0.0, 0.0, 0.0, 0.0)  # (yd, yd', yd'', Δ) not evaluated yet (at time NaN)
_NO_INPUTS = (0.0,)  # the plant's inputs (Δ,) not evaluated yet (at time NaN)


@njit(cache=True, inline="always")
def _signals_at(signals, t):
    """(yd, yd', yd'', Δ) at time t: everything the ideal mode's stage rates need from
    outside (the law runs inside the step). The rig plant reads Δ alone
    (:func:`_axis_inputs`)."""
    yd, yd1, yd2 = reference_at(signals.ref_kind, signals.ref_params, signals.ref_table, t)
    return yd, yd1, yd2, disturbance_at(signals.dist_params, signals.dist_table, t)


@njit(cache=True, inline="always")
def _evaluate(cp, x, theta, omega, yd, yd1, yd2, dx, relax):
    """(U saturated, U before saturation, sliding variable, F̂) of the law at ``cp.law``;
    fills dx, relax.

    ``dx`` and ``relax`` are zeroed first: a law sets only the rates of its own states.
    """
    for i in range(dx.size):
        dx[i] = 0.0
        relax[i] = 0.0
    u_raw, s, f_hat = call_law(cp.law, cp.params, x, dx, relax, theta, omega, yd, yd1, yd2)
    return saturate(u_raw, cp.params[UMAX]), u_raw, s, f_hat


@njit(cache=True, error_model="numpy")
def evaluate(cp, x, theta, omega, yd, yd1, yd2, dx, relax):
    """The continuous-time law at one instant (:func:`_evaluate`); ``cp`` the
    :class:`~eots.control.params.ControllerInputs`."""
    return _evaluate(cp, x, theta, omega, yd, yd1, yd2, dx, relax)


@njit(cache=True, error_model="numpy")
def sample_update(cp, x, theta, omega, yd, yd1, yd2, ts, dx, relax):
    """One controller sample: U from the measurements, then the states advanced by ``ts``
    (exponential Euler) and clamped into their bounds (docs/model.md §3a.2–3).

    Returns (U saturated, U before saturation, sliding variable, friction estimate).
    """
    u, u_raw, s, f_hat = _evaluate(cp, x, theta, omega, yd, yd1, yd2, dx, relax)
    exponential_euler(x, dx, relax, ts)
    clamp(x, cp.lower, cp.upper)
    return u, u_raw, s, f_hat


@njit(cache=True, inline="always")
def _law(W, offset, cp, theta, omega, sig, xc, dxc, rlc):
    """The controller in ideal mode at a stage: its states from W[etd.XS] at ``offset`` (a
    copy into ``xc`` for the law to read), their rates into W[etd.F], W[etd.RL]; ``sig`` = (yd,
    yd', yd'', Δ). Returns (U saturated, s, F̂). The two-axis engine calls it per axis."""
    yd, yd1, yd2, _ = sig
    for i in range(xc.size):
        xc[i] = W[etd.XS, offset + i]
    u, _, s, f_hat = _evaluate(cp, xc, theta, omega, yd, yd1, yd2, dxc, rlc)
    for i in range(xc.size):
        W[etd.F, offset + i] = dxc[i]
        W[etd.RL, offset + i] = rlc[i]
    return u, s, f_hat


@njit(cache=True, inline="always")
def _rates(W, P, cp, sig, xc, dxc, rlc, out):
    """W[etd.F] = Y', W[etd.RL] = relaxation rates at Y = W[etd.XS] (ideal mode: the law at the
    stage); out = [U, F_f, Δ, s, F̂, yd, …].

    ``sig`` = (yd, yd', yd'', Δ) at the stage time; ``xc`` receives a copy of the
    controller states for the law to read.
    """
    yd, yd1, yd2, delta = sig
    theta, z = W[etd.XS, 0], W[etd.XS, 2]
    omega = rate_from_momentum(W[etd.XS, 1], z, P)
    u, s, f_hat = _law(W, N_PLANT, cp, theta, omega, sig, xc, dxc, rlc)
    out[3], out[4] = s, f_hat
    dp, dz, ff, a = momentum_rates(z, omega, u, delta, P)
    W[etd.F, 0], W[etd.F, 1], W[etd.F, 2] = omega, dp, dz
    W[etd.RL, 0], W[etd.RL, 1], W[etd.RL, 2] = 0.0, 0.0, a
    out[0], out[1], out[2], out[5], out[6], out[7] = u, ff, delta, yd, yd1, yd2


# The stepping kernels below (and the time loops they are inlined into) only index arrays
# they are given: compiled without the Numba runtime (_nrt=False, the switch numba's own
# maintainers use to show the cost, numba issue #2350) they carry no reference counting,
# which in this branchy code the refcount pruner cannot remove and which otherwise costs
# more than half the run time. They must not allocate (the compiler refuses if they do);
# run_ideal / run_rig allocate the work arrays and call the loops.
@njit(cache=True, inline="always")
def _load_start(X, W, P):
    """Y = X with p for ω into W[Y] and into the stage state W[XS] (stage 1)."""
    n = X.size
    for i in range(n):
        W[etd.Y, i] = X[i]
    W[etd.Y, 1] = momentum(X[1], X[2], P)
    for i in range(n):
        W[etd.XS, i] = W[etd.Y, i]


@njit(cache=True, inline="always")
def _stages(X, t, h, first, last, P, cp, signals, W, xc, dxc, rlc, out, t_sig, sig):
    """Stages ``first``..``last`` of the ideal mode's ETDRK4 step (:mod:`eots.sim.etdrk4`,
    array layout) of size h from t: 1..1 (the step's start: Y from X, its rates and
    values into ``out``) or 2..4 (the rest of the step, X then the new state); callers
    pass them as constants. Returns the time and values (yd, yd', yd'', Δ) of its last
    stage's signals, which it was given as (``t_sig``, ``sig``) from the call before: a
    stage at that very time takes them instead of evaluating them again (the same
    numbers): stage 3 those of stage 2, and stage 1 those of the step before's stage 4
    where k h = (k − 1) h + h in floating point.

    The four stages are one loop around one call of :func:`_rates`, so that the law is
    compiled (inlined) once per call site of this function (docs/numerics.md "Compile
    time").
    """
    n = X.size
    for k in range(first, last + 1):
        if k == 1:
            _load_start(X, W, P)
        elif k == 2:
            etd.first_stage(W, n, h)
        ts = etd.stage_time(k, t, h)
        if ts != t_sig:  # one call site: the reference is compiled once too
            t_sig, sig = ts, _signals_at(signals, ts)
        _rates(W, P, cp, sig, xc, dxc, rlc, out)
        if k > 1:
            etd.stage(W, n, k, X)
    if last == 4:
        X[1] = rate_from_momentum(X[1], X[2], P)
    return t_sig, sig


# The one-axis plant (θ, ω, z) as an instance of etdrk4's plant interface, for the rig
# mode's plant step on tuples; ctx = (P, signals). Y = (θ, p, z): θ and p do not relax
# (L0 = 0, classical RK4), z at a = |ω|/g(ω).
@njit(cache=True, inline="always")
def _axis_inputs(ctx, t):
    """(Δ,) at t: the disturbance torque."""
    signals = ctx[1]
    return (disturbance_at(signals.dist_params, signals.dist_table, t),)


@njit(cache=True, inline="always")
def _axis_load(ctx, X, aux):
    """Y = (θ, p, z) from X = (θ, ω, z)."""
    return X[0], momentum(X[1], X[2], ctx[0]), X[2]


@njit(cache=True, inline="always")
def _axis_prepare(ctx, y):
    """Nothing to compute once per stage."""
    return 0.0


@njit(cache=True, inline="always")
def _axis_rates(ctx, y, aux, sig, u):
    """(θ', p', z'), L0 = (0, 0, a), and (F_f,) at Y under U = u (θ is not read: the rates
    do not depend on it)."""
    P = ctx[0]
    omega = rate_from_momentum(y[1], y[2], P)
    dp, dz, ff, a = momentum_rates(y[2], omega, u, sig[0], P)
    return (omega, dp, dz), (0.0, 0.0, a), (ff,)


@njit(cache=True, inline="always")
def _axis_store(ctx, X, x):
    """X = (θ, ω, z) from Y's variables x."""
    X[0], X[1], X[2] = x[0], x[1], x[2]
    X[1] = rate_from_momentum(X[1], X[2], ctx[0])
    return 0.0


@njit(cache=True, inline="always")
def _axis_check(ctx, X, max_rate):
    """:func:`_check` in the plant interface's form (:mod:`eots.sim.rig_sample`)."""
    return _check(X, max_rate)


@njit(cache=True, inline="always")
def _no_record(rec, j, tj, X, aux, start, row, step):
    """Nothing kept of a plant step (the SIL harness's samples)."""
    return row


@njit(cache=True, inline="always")
def _rig_record(rec, j, tj, Xp, aux, start, row, step):
    """The rig loop's record of a plant step's start (:mod:`eots.sim.rig_sample`): the
    running measures and the logged row on the log grid. ``rec`` = (logs, acc, out,
    xlog, log_every, the sample's measured angle and rate, U, the sample's (yd, yd',
    yd''), the reference's kind, parameters and table)."""
    logs, acc, out, xlog, log_every, angle, rate, u, ref, rkind, rp, rtab = rec
    on_grid = step % log_every == 0
    logging = on_grid and row < logs.shape[1]
    if logging or (on_grid and acc.size > 0):
        out[0], out[1], out[2] = u, start[4][0], start[3][0]
        if j == 0:  # tj is t: the sample's reference
            out[5], out[6], out[7] = ref
        else:
            out[5], out[6], out[7] = reference_sample(rkind, rp, rtab, tj)
        if acc.size > 0:
            accumulate(acc[0], tj, Xp[0] - out[5], out[0])
    if logging:
        _log(logs, row, tj, Xp, xlog, out, angle, rate)
        row += 1
    return row


@njit(cache=True, _nrt=False, error_model="numpy")
def _check(X, max_rate):
    for i in range(X.size):
        if not math.isfinite(X[i]):
            return NONFINITE
    if abs(X[1]) > max_rate:
        return TOO_FAST
    return OK


@njit(cache=True, _nrt=False, error_model="numpy")
def _log(logs, row, t, X, xc, out, angle_meas, rate_meas):
    """Write column ``row`` of ``logs`` (one row per name in ``LOG_COLUMNS``, then one per
    controller state, so that each signal is contiguous): plant state X[0:3], states xc."""
    logs[0, row] = t
    logs[1, row], logs[2, row], logs[3, row] = out[5], out[6], out[7]
    logs[4, row], logs[5, row], logs[6, row] = X[0], X[1], X[2]
    logs[7, row], logs[8, row], logs[9, row] = out[0], out[1], out[2]
    logs[10, row], logs[11, row] = angle_meas, rate_meas
    logs[12, row], logs[13, row] = out[3], out[4]
    for i in range(xc.size):
        logs[N_LOG + i, row] = xc[i]


@njit(cache=True, _nrt=False, error_model="numpy")
def _clamp(cp, X, xc):
    """Projection of the controller states held in X[3:] (via the work copy xc)."""
    for i in range(xc.size):
        xc[i] = X[N_PLANT + i]
    clamp(xc, cp.lower, cp.upper)
    for i in range(xc.size):
        X[N_PLANT + i] = xc[i]


@njit(cache=True, error_model="numpy")
def advance_sample(X, t, h, substeps, u, P, signals, max_rate):
    """The rig's plant (θ, ω, z) in X over one sample from t: ``substeps`` plant steps
    of h with U = u held, the same steps as :func:`run_rig`'s
    (:func:`eots.sim.rig_sample.plant_over_sample`). Returns (status, the time
    reached): for a sample loop outside the engine, such as the SIL harness of
    eots.codegen."""
    status, t_end, _, _, _, _, _ = plant_over_sample(
        _axis_inputs, _axis_load, _axis_prepare, _axis_rates, _axis_store, _no_record,
        _axis_check, (P, signals), X, 0.0, t, h, substeps, u, math.nan, _NO_INPUTS, 0, 0, 0,
        max_rate)
    return status, t_end


@njit(cache=True, nogil=True, error_model="numpy")
def run_ideal(X, P, cp, signals, steps, logs, acc):
    """Continuous controller (ideal mode). Returns (rows logged, status, time reached).

    ``acc``: an empty array, or one record of ``ACC_DTYPE`` that every logged time is
    added to (:func:`eots.sim.running_metrics.accumulate`), whether or not ``logs`` has
    room for the row."""
    n_ctrl = X.size - N_PLANT
    return _ideal_loop(X, P, cp, signals, steps, logs, acc,
                       np.zeros((etd.ROWS, X.size)), np.zeros(n_ctrl), np.zeros(n_ctrl),
                       np.zeros(n_ctrl), np.zeros(_OUT_SIZE))


@njit(cache=True, _nrt=False, error_model="numpy")
def _ideal_loop(X, P, cp, signals, steps, logs, acc, W, xc, dxc, rlc, out):
    """The time loop of :func:`run_ideal` over its preallocated work arrays.

    Each step runs :func:`_stages` 1..1 at t (the values logged, and the refinement
    test, read ``out`` before the later stages overwrite it), then 2..4; or, where
    the velocity error e2 = ω − yd' at t is below ``steps.refine_below`` in magnitude
    (never by default), ``steps.refine_substeps`` ETDRK4 steps of h/m, the first from the
    rates at t, counted in ``steps.refined[0]``: near e2 = 0 the NFTSM law's
    sig^(2−φ2)(e2) makes the loop stiff as 1/√|e2| (docs/numerics.md "NFTSM ideal:
    refinement at e2 = 0"). Two call sites of :func:`_stages`, stage 1 and stages 2–4,
    each with constant stage bounds: two copies of the law, which cost 1.6× the compile
    time of one and save 4–5 % of the run time (docs/numerics.md "Compile time").
    """
    h, n_steps, log_every = steps.h, steps.count, steps.log_every
    row = 0
    t_sig, sig = math.nan, _NO_SIG  # the signals of the last stage (none yet)
    for k in range(n_steps + 1):
        t = k * h
        on_grid = k % log_every == 0
        logging = on_grid and row < logs.shape[1]
        measuring = on_grid and acc.size > 0
        if not (logging or measuring or k < n_steps):
            break
        j, m, hm = 0, 1, h  # substep j of m, of size hm
        while True:
            t_sig, sig = _stages(X, t + j * hm, hm, 1, 1, P, cp, signals, W, xc, dxc, rlc,
                                 out, t_sig, sig)
            if j == 0:  # the step's start, at t
                if logging:
                    _log(logs, row, t, X, xc, out, X[0], X[1])
                    row += 1
                if measuring:
                    accumulate(acc[0], t, X[0] - out[5], out[0])
                if k == n_steps:
                    break
                if abs(X[1] - out[6]) < steps.refine_below:
                    steps.refined[0] += 1
                    m = steps.refine_substeps
                    hm = h / m
            t_sig, sig = _stages(X, t + j * hm, hm, 2, 4, P, cp, signals, W, xc, dxc, rlc,
                                 out, t_sig, sig)
            j += 1
            if j == m:
                break
            _clamp(cp, X, xc)
        if k == n_steps:
            break
        _clamp(cp, X, xc)
        status = _check(X, steps.max_rate)
        if status != OK:
            return row, status, t + h
        if stop_asked(k, STOP_EVERY_STEPS, steps.stop):
            return row, INTERRUPTED, t + h
    return row, OK, n_steps * h


@njit(cache=True, nogil=True, error_model="numpy")
def run_rig(X, P, cp, signals, steps, rig, logs, acc):
    """Sampled controller with ZOH (rig mode). Returns (rows logged, status, failure time);
    ``acc`` as for :func:`run_ideal`."""
    n_ctrl = X.size - N_PLANT
    return _rig_loop(X, P, cp, signals, steps, rig, logs, acc, np.zeros(N_PLANT), np.zeros(n_ctrl),
                     np.zeros(n_ctrl), np.zeros(n_ctrl), np.zeros(n_ctrl),
                     np.zeros(MEMORY), np.zeros(_OUT_SIZE))


@njit(cache=True, _nrt=False, error_model="numpy")
def _rig_loop(X, P, cp, signals, steps, rig, logs, acc, Xp, xc, xlog, dxc, rlc, est, out):
    """The sample loop of :func:`run_rig` over its preallocated work arrays: ``xc`` the
    controller states (advanced once per sample), ``xlog`` the states the held U was
    computed from, ``est`` the rate estimator's memory. ``steps.count`` is the number of
    samples, ``steps.h`` the plant step ts / substeps."""
    for i in range(xc.size):
        xc[i] = X[N_PLANT + i]
    for i in range(N_PLANT):
        Xp[i] = X[i]
    ts, substeps, resolution = rig.ts, rig.substeps, rig.resolution
    h = ts / substeps
    rkind, rp, rtab = signals.ref_kind, signals.ref_params, signals.ref_table
    ctx = (P, signals)
    t_sig, sig = math.nan, _NO_INPUTS  # the inputs of the last stage (none yet)
    u_apply = 0.0  # voltage applied over the current interval
    u_pending = 0.0  # computed, waiting one sample (computation_delay)
    row = 0
    step = 0
    status = OK
    n_samples = steps.count
    t_end = n_samples * ts
    for k in range(n_samples):
        t = k * ts
        angle = Xp[0] + rig.noise[k] if rig.noise.size > 0 else Xp[0]  # x + 0.0 is x
        if resolution > 0.0:
            angle = resolution * math.floor(angle / resolution + 0.5)
        rate = estimate_rate(rig.est_kind, rig.est_params, est, k, angle, ts, u_apply)
        yd, yd1, yd2 = reference_sample(rkind, rp, rtab, t)
        for i in range(xc.size):
            xlog[i] = xc[i]
        u_new, _u_raw, s, f_hat = sample_update(cp, xc, angle, rate, yd, yd1, yd2, ts, dxc,
                                                rlc)
        if rig.delay:
            u_apply, u_pending = u_pending, u_new
        else:
            u_apply = u_new
        out[3], out[4] = s, f_hat
        rec = (logs, acc, out, xlog, steps.log_every, angle, rate, u_apply, (yd, yd1, yd2),
               rkind, rp, rtab)
        status, t_reached, _, t_sig, sig, step, row = plant_over_sample(
            _axis_inputs, _axis_load, _axis_prepare, _axis_rates, _axis_store, _rig_record,
            _axis_check, ctx, Xp, 0.0, t, h, substeps, u_apply, t_sig, sig, rec, step, row,
            steps.max_rate)
        status, t_end = after_sample(status, t_reached, t_end, k, t, ts, steps.stop)
        if status != OK:
            break
    for i in range(N_PLANT):
        X[i] = Xp[i]
    for i in range(xc.size):
        X[N_PLANT + i] = xc[i]
    return row, status, t_end


@njit(cache=True, inline="always")
def _part(ragged, i):
    """Run i's rows of a :class:`~eots.sim.inputs.Ragged` concatenation."""
    return ragged.values[ragged.at[i]:ragged.at[i + 1]]


@njit(cache=True, inline="always")
def _run_inputs(batch, i):
    """Run i's (ControllerInputs, Signals, Steps) of a :class:`~eots.sim.inputs.Batch`."""
    c, s, g = batch.controller, batch.signals, batch.steps
    cp = ControllerInputs(c.law[i], c.params[i], c.lower[i], c.upper[i])
    signals = Signals(s.ref_kind[i], _part(s.ref_params, i), _part(s.ref_table, i),
                      _part(s.dist_params, i), _part(s.dist_table, i))
    steps = Steps(g.h[i], g.count[i], g.log_every[i], g.max_rate[i], g.stop,
                  g.refine_below[i], g.refine_substeps[i], g.refined[i:i + 1])
    return cp, signals, steps


@njit(cache=True, error_model="numpy")
def _batch_ideal_run(i, X, batch, logs, acc, rows, status, t_end):
    """Run i of :func:`run_batch_ideal`: :func:`_ideal_loop` on its own work arrays."""
    n_ctrl = X.shape[1] - N_PLANT
    cp, signals, steps = _run_inputs(batch, i)
    rows[i], status[i], t_end[i] = _ideal_loop(
        X[i], batch.plants[i], cp, signals, steps, logs[i], acc[i:i + 1],
        np.zeros((etd.ROWS, X.shape[1])), np.zeros(n_ctrl), np.zeros(n_ctrl),
        np.zeros(n_ctrl), np.zeros(_OUT_SIZE))


@njit(cache=True, error_model="numpy")
def _batch_rig_run(i, X, batch, rig, logs, acc, rows, status, t_end):
    """Run i of a rig batch alone (:func:`eots.sim.lockstep.run_batch_lockstep`'s groups
    of fewer than ``MIN_LANES`` runs): :func:`_rig_loop` on its own work arrays."""
    n_ctrl = X.shape[1] - N_PLANT
    cp, signals, steps = _run_inputs(batch, i)
    rig_i = RigInputs(rig.ts[i], rig.substeps[i], rig.resolution[i], _part(rig.noise, i),
                      rig.est_kind[i], _part(rig.est_params, i), rig.delay[i])
    rows[i], status[i], t_end[i] = _rig_loop(
        X[i], batch.plants[i], cp, signals, steps, rig_i, logs[i], acc[i:i + 1],
        np.zeros(N_PLANT), np.zeros(n_ctrl),
        np.zeros(n_ctrl), np.zeros(n_ctrl), np.zeros(n_ctrl),
        np.zeros(MEMORY), np.zeros(_OUT_SIZE))


@njit(cache=True, nogil=True, error_model="numpy")
def run_batch_ideal(X, batch, logs, acc, rows, status, t_end, first, stride):
    """:func:`run_ideal` of runs first, first + stride, … of ``batch`` (row i of X, logs,
    acc); each run's (rows, status, time reached) into ``rows``, ``status``, ``t_end``.
    Without the GIL: :mod:`eots.sim.batch` runs one call per thread, each on its share.
    Each run goes through the same loop as a single run, so gives the same bits."""
    for i in range(first, X.shape[0], stride):
        _batch_ideal_run(i, X, batch, logs, acc, rows, status, t_end)

