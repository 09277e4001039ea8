"""How a compiled run ends, for every loop of the engine (docs/numerics.md "One engine").

A loop returns one of the status codes; another thread asks it to stop by setting
``steps.stop[0]`` (Ctrl-C, :mod:`eots.sim.interrupt`), which every loop looks at
through :func:`stop_asked`, every ``STOP_EVERY_STEPS`` plant steps (ideal) or
``STOP_EVERY_SAMPLES`` samples (rig; the lockstep batch at the same samples for all its
lanes at once).
"""

from __future__ import annotations

from numba import njit

OK, NONFINITE, TOO_FAST, INTERRUPTED = 0, 1, 2, 3
STATUS_NAMES = ("ok", "diverged", "diverged", "interrupted")
STOP_EVERY_STEPS, STOP_EVERY_SAMPLES = 4096, 256


@njit(cache=True, inline="always")
def stop_asked(k, every, stop):
    """Whether a loop at its step or sample k, which polls every ``every`` of them, is to
    stop here: asked through ``stop[0]`` (how every loop of the engine polls)."""
    return k % every == every - 1 and stop[0] != 0


@njit(cache=True, inline="always")
def after_sample(status, t_reached, t_end, k, t, ts, stop):
    """(status, time reached) of a rig run after sample k at t (period ts), whose plant
    steps gave ``status`` (cut short at ``t_reached`` unless OK): a failure's status and
    time; INTERRUPTED at the sample's end where a stop is asked (looked at every
    ``STOP_EVERY_SAMPLES`` samples); else OK and ``t_end`` unchanged."""
    if status != OK:
        return status, t_reached
    if stop_asked(k, STOP_EVERY_SAMPLES, stop):
        return INTERRUPTED, t + ts
    return OK, t_end
