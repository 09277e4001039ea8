"""One-axis rig runs of one family advancing together (docs/numerics.md "Lockstep batch").

A group of up to :data:`~eots.sim.lanes.LANES` runs that share the sample period, the
plant steps per sample and the number of samples runs sample by sample in lockstep: per
lane, as ``engine._rig_loop`` does per run, the sensors, the rate estimator, the
reference and the law (called by address, so it stays per lane at its full cost); then
the plant steps of every lane at once in SIMD lanes (:mod:`eots.sim.lanes`), each step's
start recorded per lane (running measures, logged rows). A lane whose run diverges drops
out (swapped behind the active lanes) with the status and time it has alone, and the
others go on. Each lane does its run's operations in the order ``engine.run_rig`` does,
so every run gives the bits it gives alone (tests/test_lockstep.py).

:func:`run_batch_lockstep` is the batch driver (:mod:`eots.sim.batch`): each call takes
every ``stride``-th group on its own thread without the GIL; a group smaller than
:data:`MIN_LANES` runs per run on ``engine``'s loop, where lockstep would cost more.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from eots.sim import lanes as ln
from eots.sim.engine import _OUT_SIZE, N_PLANT, _batch_rig_run, _log, _part, sample_update
from eots.sim.inputs import ControllerInputs
from eots.sim.lanes import LANES, _at
from eots.sim.rate_estimators import MEMORY, estimate_rate
from eots.sim.running_metrics import accumulate
from eots.sim.status import INTERRUPTED, OK, STOP_EVERY_SAMPLES, stop_asked
from eots.sim.waveforms import reference_sample

MIN_LANES = 4  # below this, a group runs per run (docs/numerics.md "Lockstep batch")


@njit(cache=True, _nrt=False, error_model="numpy")
def _load_lanes(S, m, runs, X, plants, max_rate):
    """Lane q's plant record, (θ, ω, z) and |ω| limit from run runs[q]."""
    for q in range(m):
        i = runs[q]
        P = plants[i]
        S[_at(ln.J, q)], S[_at(ln.KT, q)] = P.inertia, P.torque_constant
        S[_at(ln.KE, q)], S[_at(ln.R, q)] = P.back_emf_constant, P.resistance
        S[_at(ln.SIG0, q)], S[_at(ln.SIG1, q)] = P.sigma0, P.sigma1
        S[_at(ln.SIG2, q)], S[_at(ln.FC, q)] = P.sigma2, P.coulomb
        S[_at(ln.FS, q)], S[_at(ln.WS, q)] = P.stiction, P.stribeck_velocity
        S[_at(ln.MU, q)], S[_at(ln.NU, q)] = P.mu, P.nu
        S[_at(ln.TH, q)], S[_at(ln.OM, q)], S[_at(ln.Z, q)] = X[i, 0], X[i, 1], X[i, 2]
        S[_at(ln.MAXR, q)] = max_rate[i]


@njit(cache=True, inline="always")
def _reference(sig, i, t):
    """(yd, yd', yd'') of run i at t."""
    return reference_sample(sig.ref_kind[i], _part(sig.ref_params, i), _part(sig.ref_table, i),
                            t)


@njit(cache=True, _nrt=False, error_model="numpy")
def _samples(S, m, members, runs, k, t, c, sig, rig, shared_ref, xc, xlog, dxc, rlc, est, out,
             meas, u_held):
    """Sample k at t of every active lane (``engine._rig_loop``'s sample, per lane): the
    measured angle and rate into meas[member], the law's U held into S[U] (after the
    delay), its s and F̂ into out[member]. ``c``, ``sig``, ``rig``: the batch's
    controllers, signals and rigs; ``shared_ref``: every lane has the same reference,
    evaluated once (:func:`same_reference`)."""
    ref = _reference(sig, runs[members[0]], t) if shared_ref else (0.0, 0.0, 0.0)
    for q in range(m):
        w = members[q]
        i = runs[w]
        noise = _part(rig.noise, i)
        angle = S[_at(ln.TH, q)] + noise[k] if noise.size > 0 else S[_at(ln.TH, q)]
        resolution = rig.resolution[i]
        if resolution > 0.0:
            angle = resolution * math.floor(angle / resolution + 0.5)
        ts = rig.ts[i]
        rate = estimate_rate(rig.est_kind[i], _part(rig.est_params, i), est[w], k, angle, ts,
                             u_held[w, 0])
        yd, yd1, yd2 = ref if shared_ref else _reference(sig, i, t)
        for j in range(xc.shape[1]):
            xlog[w, j] = xc[w, j]
        cp = ControllerInputs(c.law[i], c.params[i], c.lower[i], c.upper[i])
        u_new, _, s, f_hat = sample_update(cp, xc[w], angle, rate, yd, yd1, yd2, ts, dxc,
                                           rlc)
        if rig.delay[i]:
            u_held[w, 0], u_held[w, 1] = u_held[w, 1], u_new
        else:
            u_held[w, 0] = u_new
        S[_at(ln.U, q)] = u_held[w, 0]
        out[w, 3], out[w, 4] = s, f_hat
        out[w, 5], out[w, 6], out[w, 7] = yd, yd1, yd2
        meas[w, 0], meas[w, 1] = angle, rate


@njit(cache=True, _nrt=False, error_model="numpy")
def _records(S, m, members, runs, j, tj, step, sig, shared_ref, log_every, logs, acc, xlog,
             out, meas, row, xp):
    """``engine._rig_record`` of each active lane at the start of the plant step at tj
    (substep j of its sample): the running measures and the logged row on the log grid.
    A shared reference is evaluated once, at the first lane that records."""
    ref = (0.0, 0.0, 0.0)
    have_ref = False
    for q in range(m):
        w = members[q]
        i = runs[w]
        on_grid = step % log_every[i] == 0
        logging = on_grid and row[w] < logs.shape[2]
        measuring = on_grid and acc.size > 0
        if not (logging or measuring):
            continue
        o = out[w]
        o[0], o[1], o[2] = S[_at(ln.U, q)], S[_at(ln.FF, q)], S[_at(ln.DLT, q)]
        if j > 0:  # else tj is the sample's time, and o[5:8] its reference (_samples)
            if not shared_ref:
                o[5], o[6], o[7] = _reference(sig, i, tj)
            else:
                if not have_ref:
                    ref, have_ref = _reference(sig, runs[members[0]], tj), True
                o[5], o[6], o[7] = ref
        if measuring:
            accumulate(acc[i], tj, S[_at(ln.TH, q)] - o[5], o[0])
        if logging:
            xp[0], xp[1], xp[2] = S[_at(ln.TH, q)], S[_at(ln.OM, q)], S[_at(ln.Z, q)]
            _log(logs[i], row[w], tj, xp, xlog[w], o, meas[w, 0], meas[w, 1])
            row[w] += 1


@njit(cache=True, _nrt=False, error_model="numpy")
def _start_step(S, m, members, runs, dist_params, dist_table, tj, t_sig, shared, sines):
    """Stage 1 of every active lane's plant step from tj (``etdrk4.plant_start``): Y and
    its rates; F_f and Δ at tj stay in S[FF], S[DLT] for the record. ``t_sig``: the time
    of the Δ in S[DLT] (the step before's stage 4), taken if it is tj; ``shared``,
    ``sines``: as :func:`eots.sim.lanes.disturbances`."""
    ln.load(S, m)
    if t_sig != tj:
        ln.disturbances(S, m, members, runs, dist_params, dist_table, tj, shared, sines)
    ln.rates(S, m)
    ln.friction(S, m)


@njit(cache=True, _nrt=False, error_model="numpy")
def _advance(S, m, members, runs, dist_params, dist_table, tj, h, shared, sines):
    """Stages 2–4 of the step begun by :func:`_start_step` (``etdrk4.plant_advance``):
    the new (θ, ω, z) of every active lane."""
    ln.start_weights(S, m, h)
    ln.disturbances(S, m, members, runs, dist_params, dist_table, tj + 0.5 * h, shared, sines)
    ln.rates(S, m)
    ln.stage_b(S, m, h)
    ln.rates(S, m)  # stage 3 at t + h/2 too: the same Δ
    ln.stage_c(S, m, h)
    ln.disturbances(S, m, members, runs, dist_params, dist_table, tj + h, shared, sines)
    ln.rates(S, m)
    ln.stage_end(S, m, h)


@njit(cache=True, _nrt=False, error_model="numpy")
def _finish_lane(S, q, w, i, X, xc, row, rows, status, t_end, code, t_reached):
    """Run i (member w, lane q) ends: its state, rows logged, status and time."""
    X[i, 0], X[i, 1], X[i, 2] = S[_at(ln.TH, q)], S[_at(ln.OM, q)], S[_at(ln.Z, q)]
    for j in range(xc.shape[1]):
        X[i, N_PLANT + j] = xc[w, j]
    rows[i], status[i], t_end[i] = row[w], code, t_reached


@njit(cache=True, error_model="numpy")
def same_reference(runs, sig):
    """Whether runs ``runs`` have the same reference, bit for bit (its kind, parameters
    and table, :func:`eots.sim.lanes.same_bits`): :func:`_samples` may then evaluate it
    once."""
    i0 = runs[0]
    p0, t0 = _part(sig.ref_params, i0), _part(sig.ref_table, i0)
    for i in runs[1:]:
        p, tab = _part(sig.ref_params, i), _part(sig.ref_table, i)
        if sig.ref_kind[i] != sig.ref_kind[i0] or p.size != p0.size or tab.shape != t0.shape:
            return False
        for k in range(p.size):
            if not ln.same_bits(p[k], p0[k]):
                return False
        for r in range(tab.shape[0]):
            for col in range(tab.shape[1]):
                if not ln.same_bits(tab[r, col], t0[r, col]):
                    return False
    return True


@njit(cache=True, _nrt=False, error_model="numpy")
def _drop_failing(S, m, members, runs, X, xc, row, rows, status, t_end, t_reached):
    """Lanes whose step failed ``engine._check`` leave the group; returns the new m."""
    q = 0
    while q < m:
        code = ln.status_of(S, q)
        if code == OK:
            q += 1
            continue
        w = members[q]
        _finish_lane(S, q, w, runs[w], X, xc, row, rows, status, t_end, code, t_reached)
        m -= 1
        ln.swap(S, q, m)
        members[q], members[m] = members[m], members[q]
    return m


@njit(cache=True, _nrt=False, error_model="numpy")
def _group_loop(X, batch, rig, logs, acc, rows, status, t_end, runs, S, members, xc, xlog,
                dxc, rlc, est, out, meas, u_held, row, xp, shared, sines, shared_ref):
    """The lockstep sample loop of the runs ``runs`` (one family: the same ts, substeps
    and number of samples) over preallocated work arrays, indexed by member (the run's
    place in ``runs``; ``members[q]`` is lane q's); ``shared``, ``sines``: as
    :func:`eots.sim.lanes.disturbances`; ``shared_ref`` as :func:`_samples`."""
    m = runs.size
    i0 = runs[0]
    ts, substeps, n_samples = rig.ts[i0], rig.substeps[i0], batch.steps.count[i0]
    h = ts / substeps
    log_every, stop = batch.steps.log_every, batch.steps.stop
    c, sig = batch.controller, batch.signals
    dp, dt = sig.dist_params, sig.dist_table
    _load_lanes(S, m, runs, X, batch.plants, batch.steps.max_rate)
    for w in range(m):
        members[w] = w
        for j in range(xc.shape[1]):
            xc[w, j] = X[runs[w], N_PLANT + j]
    t_sig = math.nan
    step = 0
    for k in range(n_samples):
        t = k * ts
        _samples(S, m, members, runs, k, t, c, sig, rig, shared_ref, xc, xlog, dxc, rlc, est,
                 out, meas, u_held)
        for j in range(substeps):
            tj = t + j * h
            _start_step(S, m, members, runs, dp, dt, tj, t_sig, shared, sines)
            _records(S, m, members, runs, j, tj, step, sig, shared_ref, log_every, logs, acc,
                     xlog, out, meas, row, xp)
            _advance(S, m, members, runs, dp, dt, tj, h, shared, sines)
            t_sig = tj + h
            step += 1
            if ln.failing(S, m) > 0:
                m = _drop_failing(S, m, members, runs, X, xc, row, rows, status, t_end,
                                  tj + h)
        if m == 0:
            return
        if stop_asked(k, STOP_EVERY_SAMPLES, stop):
            for q in range(m):
                w = members[q]
                _finish_lane(S, q, w, runs[w], X, xc, row, rows, status, t_end,
                             INTERRUPTED, t + ts)
            return
    for q in range(m):
        w = members[q]
        _finish_lane(S, q, w, runs[w], X, xc, row, rows, status, t_end, OK, n_samples * ts)


@njit(cache=True, inline="always")
def _run_group(X, batch, rig, logs, acc, rows, status, t_end, runs):
    """:func:`_group_loop` on its own work arrays."""
    m, n_ctrl = runs.size, X.shape[1] - N_PLANT
    dist = batch.signals
    shared = ln.same_disturbance_shape(runs, dist.dist_params, dist.dist_table)
    first = dist.dist_params.at[runs[0]]
    n_sines = (dist.dist_params.at[runs[0] + 1] - first - 1) // 3
    _group_loop(X, batch, rig, logs, acc, rows, status, t_end, runs,
                np.zeros(ln.ROWS * LANES), np.zeros(m, dtype=np.int64), np.zeros((m, n_ctrl)),
                np.zeros((m, n_ctrl)), np.zeros(n_ctrl), np.zeros(n_ctrl),
                np.zeros((m, MEMORY)), np.zeros((m, _OUT_SIZE)), np.zeros((m, 2)),
                np.zeros((m, 2)), np.zeros(m, dtype=np.int64), np.zeros(N_PLANT), shared,
                np.zeros(n_sines), same_reference(runs, dist))


@njit(cache=True, nogil=True, error_model="numpy")
def run_batch_lockstep(X, batch, rig, logs, acc, rows, status, t_end, groups, sizes, first,
                       stride):
    """Groups first, first + stride, … of ``groups`` (row g: the batch's run indices,
    ``sizes[g]`` of them, at most ``LANES``): in lockstep, or per run below ``MIN_LANES``
    (``engine._batch_rig_run``). Each run's (rows, status, time reached) into
    ``rows``, ``status``, ``t_end``, its final state into X[i]; ``acc`` one accumulator per
    run (an empty array: none)."""
    for g in range(first, groups.shape[0], stride):
        runs = groups[g, :sizes[g]]
        if runs.size < MIN_LANES:
            for i in runs:
                _batch_rig_run(i, X, batch, rig, logs, acc, rows, status, t_end)
        else:
            _run_group(X, batch, rig, logs, acc, rows, status, t_end, runs)
