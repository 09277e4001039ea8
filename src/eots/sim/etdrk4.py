"""The exponential RK4 step (Cox & Matthews' ETDRK4), once for every plant
(docs/numerics.md "Method", "One engine").

A state Y with a diagonal linear part −L0·Y, frozen at the step's start, and the rest
N = Y' + L0·Y advances over h from t by

    a = e^(z/2) Y + (h/2)φ1(z/2) N(Y, t)
    b = e^(z/2) Y + (h/2)φ1(z/2) N(a, t + h/2)
    c = e^(z/2) a + (h/2)φ1(z/2) (2 N(b, t + h/2) − N(Y, t))
    Y ← e^z Y + f_u N(Y) + f_ab (N(a) + N(b)) + f_c N(c)

with z = −L0 h, f_u = h(φ1 − 3φ2 + 4φ3), f_ab = h(2φ2 − 4φ3), f_c = h(4φ3 − φ2)
(J. Comput. Phys. 176, 2002). Unlike the Lawson form it is exact for a constant forcing,
so a bristle deflection settles at g(ω) sgn(ω) at any a h; where L0 = 0 it is classical
RK4, exactly.

The per-state formulas (:func:`weights`, :func:`slope`, :func:`half_stage`,
:func:`third_stage`, :func:`combine`) are written once and used in two layouts:

- rows of a work array (:func:`first_stage`, :func:`stage`): the ideal loops, whose
  state includes any number of controller states;
- tuples (:func:`plant_start`, :func:`plant_advance`): a plant stepped alone with its
  input held (rig mode), so that the stage chain stays in registers. The plant is a
  parameter, given as five functions (its *interface*, below); the one-axis plant
  (``eots.sim.engine``) and the two-axis gimbal (``eots.sim.engine_azel``) are its two
  instances, and a new plant is a third set of five functions, not a third step.

A plant's interface, each function ``njit(inline="always")`` and called with the
plant's own ``ctx`` (its parameters and input tables, a tuple):

- ``inputs(ctx, t)``: the tuple of external inputs its rates read at t (disturbance
  torques, base motion), evaluated once per distinct stage time;
- ``load(ctx, X, aux)``: Y from the state X (momenta for rates), ``aux`` what
  ``prepare`` gives for X;
- ``prepare(ctx, y)``: what the rates need from a stage state, computed once per stage
  (the gimbal's sines and cosines; ``0.0`` where nothing);
- ``rates(ctx, y, aux, sig, u)``: (Y', L0, extra) at y with the inputs ``sig`` and the
  held input u, L0 the tuple of relaxation rates (0.0 for a state that does not relax),
  ``extra`` what a logged row takes from the step's start;
- ``store(ctx, X, x)``: the new state from Y's variables x into X; returns ``prepare``
  of it for the next step's start.

:func:`plant_advance` returns the inputs of its stage 4 (time t + h) with that time; the
caller hands them to the next step's :func:`plant_start`, which takes them when its time
is the same number (about 70 % of the steps at 10 steps a sample; the same numbers).
"""

from __future__ import annotations

import math

from numba import njit

from eots.sim.tuples import tmap

# below |z| = 1/2, φ3(z) = Σ_j z^j/(j+3)! by its Taylor series (the closed forms cancel
# there); 13 terms leave a remainder below 0.5**13 / 16! ≈ 6e-18
_SERIES_BELOW = 0.5
_PHI3_COEFFS = tuple(1.0 / math.factorial(j + 3) for j in range(13))


@njit(cache=True, inline="always")
def phi_series(z):
    """(φ1, φ2, φ3)(z) for |z| < 1/2: φ3 from its series, φ2 = 1/2 + z φ3, φ1 = 1 + z φ2."""
    p3 = 0.0
    for j in range(len(_PHI3_COEFFS) - 1, -1, -1):
        p3 = p3 * z + _PHI3_COEFFS[j]
    p2 = 0.5 + z * p3
    return 1.0 + z * p2, p2, p3


@njit(cache=True, inline="always")
def phi(z):
    """(φ1, φ2, φ3)(z) of exponential integrators, φ_k(z) = Σ_j z^j/(j+k)!, for z ≤ 0.

    φ1 = (e^z − 1)/z, φ2 = (φ1 − 1)/z, φ3 = (φ2 − 1/2)/z where these do not cancel;
    nearer 0, :func:`phi_series`.
    """
    if -z < _SERIES_BELOW:
        return phi_series(z)
    p1 = math.expm1(z) / z
    p2 = (p1 - 1.0) / z
    return p1, p2, (p2 - 0.5) / z


@njit(cache=True, inline="always")
def weights(L0, h):
    """ETDRK4 weights for z = −L0 h: (e^z, e^(z/2), (h/2)φ1(z/2), f_u, f_ab, f_c).

    With L0 = 0 they are classical RK4's (1, 1, h/2, h/6, h/3, h/6), exactly.
    """
    if L0 == 0.0:
        return 1.0, 1.0, 0.5 * h, h / 6.0, h / 3.0, h / 6.0
    z = -L0 * h
    E2 = math.exp(0.5 * z)
    half, _, _ = phi(0.5 * z)
    p1, p2, p3 = phi(z)
    return (E2 * E2, E2, 0.5 * h * half, h * (p1 - 3.0 * p2 + 4.0 * p3),
            h * (2.0 * p2 - 4.0 * p3), h * (4.0 * p3 - p2))


@njit(cache=True, inline="always")
def slope(f, L0, y):
    """N = Y' + L0·Y of one state."""
    return f + L0 * y


@njit(cache=True, inline="always")
def half_stage(E2, P1, y, n):
    """Stage a (from Y and N(Y)) or b (from Y and N(a)) of one state."""
    return E2 * y + P1 * n


@njit(cache=True, inline="always")
def third_stage(E2, P1, a, n3, n1):
    """Stage c of one state, from a, N(b) and N(Y)."""
    return E2 * a + P1 * (2.0 * n3 - n1)


@njit(cache=True, inline="always")
def combine(E, FU, FAB, FC, y, n1, n2, n3, n4):
    """The new value of one state from its start Y and the four slopes."""
    return E * y + FU * n1 + FAB * (n2 + n3) + FC * n4


# rows of the work array in the array layout (all in Y's variables): rates, relaxation
# rates, frozen relaxation L0, the six weights, the slopes N1..N3, the stage-2 state a,
# the stage state, the start-of-step state
F, RL, L0, E, E2, P1, FU, FAB, FC, K1, K2, K3, A, XS, Y = range(15)
ROWS = 15


@njit(cache=True, inline="always")
def first_stage(W, n, h):
    """Array layout, after the rates at Y (W[F], W[RL]): each state's weights, N(Y) and
    the stage-2 state a (into W[XS])."""
    for i in range(n):
        lr = W[RL, i]
        W[L0, i] = lr
        W[E, i], W[E2, i], W[P1, i], W[FU, i], W[FAB, i], W[FC, i] = weights(lr, h)
        W[K1, i] = slope(W[F, i], lr, W[Y, i])
        W[A, i] = half_stage(W[E2, i], W[P1, i], W[Y, i], W[K1, i])
        W[XS, i] = W[A, i]


@njit(cache=True, inline="always")
def stage(W, n, k, X):
    """Array layout, with the rates of stage k (2, 3, 4) at W[XS] in W[F]: the next
    stage state into W[XS], or after stage 4 the new state into X[:n]."""
    for i in range(n):
        nk = slope(W[F, i], W[L0, i], W[XS, i])
        if k == 2:
            W[K2, i] = nk
            W[XS, i] = half_stage(W[E2, i], W[P1, i], W[Y, i], nk)
        elif k == 3:
            W[K3, i] = nk
            W[XS, i] = third_stage(W[E2, i], W[P1, i], W[A, i], nk, W[K1, i])
        else:
            X[i] = combine(W[E, i], W[FU, i], W[FAB, i], W[FC, i], W[Y, i], W[K1, i],
                           W[K2, i], W[K3, i], nk)


@njit(cache=True, inline="always")
def stage_time(k, t, h):
    """The time of stage k (1, 2, 3 or 4) of the step of size h from t."""
    if k == 1:
        return t
    if k < 4:
        return t + 0.5 * h
    return t + h


@njit(cache=True, inline="always")
def plant_start(inputs, load, rates, ctx, X, aux, t, u, t_sig, sig):
    """Tuple layout, stage 1 of a plant step from X at t under the held input u:
    (Y, Y', L0, the inputs at t, the rates' extra values). ``aux`` is ``prepare`` of X
    (the ``store`` of the step before); (``t_sig``, ``sig``) the inputs the step before
    ended with (:func:`plant_advance`), taken if ``t_sig`` is this very t."""
    y = load(ctx, X, aux)
    if t_sig != t:
        sig = inputs(ctx, t)
    f, lr, extra = rates(ctx, y, aux, sig, u)
    return y, f, lr, sig, extra


@njit(cache=True, inline="always")
def _pick(w, j):
    return w[j]


@njit(cache=True, inline="always")
def plant_advance(inputs, prepare, rates, store, ctx, X, t, h, start, u):
    """Tuple layout, stages 2–4 of the plant step begun by :func:`plant_start`: the new
    state into X. Returns (``prepare`` of it, t + h, the inputs at t + h) for the next
    step's :func:`plant_start`. One call site of the plant's rates, so that the plant is
    compiled once per caller (docs/numerics.md "Compile time"). Each state's formulas
    are the scalar functions above, mapped over the tuples by :func:`eots.sim.tuples.tmap`:
    where the plant gives L0 = 0.0 the weights fold to classical RK4's constants."""
    y, f, lr, sig, _ = start
    w = tmap(weights, (lr, h))
    e, e2, p1 = tmap(_pick, (w, 0)), tmap(_pick, (w, 1)), tmap(_pick, (w, 2))
    fu, fab, fc = tmap(_pick, (w, 3)), tmap(_pick, (w, 4)), tmap(_pick, (w, 5))
    n1 = tmap(slope, (f, lr, y))
    a = tmap(half_stage, (e2, p1, y, n1))
    ys, n2, n3, n4 = a, n1, n1, n1
    t_sig = t
    for k in range(2, 5):
        if k != 3:  # stages 2 and 3 share t + h/2
            t_sig = t + 0.5 * h if k == 2 else t + h
            sig = inputs(ctx, t_sig)
        nk = tmap(slope, (rates(ctx, ys, prepare(ctx, ys), sig, u)[0], lr, ys))
        if k == 2:  # N(a), then b
            n2, ys = nk, tmap(half_stage, (e2, p1, y, nk))
        elif k == 3:  # N(b), then c
            n3, ys = nk, tmap(third_stage, (e2, p1, a, nk, n1))
        else:  # N(c)
            n4 = nk
    return store(ctx, X, tmap(combine, (e, fu, fab, fc, y, n1, n2, n3, n4))), t_sig, sig
