"""The rig's plant over one controller sample, for every plant (docs/numerics.md "One
engine").

With the controller's output held over the sample (ZOH), the plant takes ``substeps``
steps of h = Ts / substeps from the sample's time t, at the times t + j h, each: stage 1
(:func:`eots.sim.etdrk4.plant_start`), the plant's ``record`` of that step's start (a
logged row, the running measures), stages 2–4 (:func:`eots.sim.etdrk4.plant_advance`),
and the plant's divergence ``check``. The one-axis and two-axis rig loops and the SIL
harness's ``engine.advance_sample`` run every sample through it; a plant brings its five
interface functions (:mod:`eots.sim.etdrk4`) and these two:

- ``record(rec, j, tj, X, aux, start, row, step)``: whatever the caller keeps of the
  step's start (``start`` as :func:`~eots.sim.etdrk4.plant_start` returns it, ``aux``
  the plant's ``prepare`` of X; ``rec`` the caller's arrays and values, a tuple);
  returns the next log row;
- ``check(ctx, X, max_rate)``: OK, or the status that ends the run.
"""

from __future__ import annotations

from numba import njit

from eots.sim import etdrk4 as etd
from eots.sim.status import OK


@njit(cache=True, inline="always")
def plant_over_sample(inputs, load, prepare, rates, store, record, check, ctx, X, aux, t, h,
                      substeps, u, t_sig, sig, rec, step, row, max_rate):
    """``substeps`` plant steps of X from t under the held input u. ``aux``, ``t_sig``,
    ``sig``: what the step before left (:func:`~eots.sim.etdrk4.plant_advance`); ``step``
    counts plant steps from the run's start, ``row`` the log's next row.

    Returns (status, the time reached, aux, t_sig, sig, step, row): at a status other
    than OK, the time is that of the failing step's end and the sample is cut short.
    """
    for j in range(substeps):
        tj = t + j * h
        start = etd.plant_start(inputs, load, rates, ctx, X, aux, tj, u, t_sig, sig)
        row = record(rec, j, tj, X, aux, start, row, step)
        aux, t_sig, sig = etd.plant_advance(inputs, prepare, rates, store, ctx, X, tj, h,
                                            start, u)
        step += 1
        status = check(ctx, X, max_rate)
        if status != OK:
            return status, tj + h, aux, t_sig, sig, step, row
    return OK, t + substeps * h, aux, t_sig, sig, step, row
