"""The compiled laws equal an independent sympy transcription of docs/model.md §3 /
docs/baselines.md §1–2.

The sympy expressions below are written from the specification text, not from the
kernels, then ``lambdify``'d and evaluated at random states (including e2 = 0 and
|e2| down to 1e-14, |ω| on both sides of ωs, no drive limit). Tolerance: 1e-9 relative
to the size of the terms summed (:func:`magnitude`): where terms cancel (e.g. s ≈ 0 with
e1 ≈ −k2 sig^φ2(e2)) the float inputs fix the value only that well, whichever code
computes it. The test prints how many values also meet 1e-9 of the value itself.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from eots.config.controllers import AIBSMGains, BoundaryLayer, Estimation, NFTSMGains, PIDGains
from eots.control.registry import controller_kind
from eots.control.states import STANDARD_STATES, S
from eots.sim import engine

STATE_SIZE = len(STANDARD_STATES)
ZHAT, MUHAT, NUHAT, DELTAHAT, CHI = S


def evaluate(gains, axis, drive_limit, x, theta, omega, yd, yd1, yd2, dx, relax):
    """The compiled law of ``gains``' kind (the engine's own ``evaluate`` entry point)."""
    kind = controller_kind(gains.kind)
    return engine.evaluate(kind.inputs(gains, axis, drive_limit), x, theta, omega, yd, yd1,
                           yd2, dx, relax)

N_STATES = 1200
RTOL = 1e-9

# plant (nominal) and measured/reference quantities
J, Kt, Ke, R, S0, S1, S2, Fc, Fs, ws = sp.symbols("J K_t K_e R sigma0 sigma1 sigma2 F_c F_s "
                                                  "omega_s", positive=True)
theta, omega, yd, yd1, yd2 = sp.symbols("theta omega y_d y_d1 y_d2", real=True)
zh, muh, nuh, dh, chi = sp.symbols("zhat muhat nuhat deltahat chi", real=True)
gam, eta1, eta2, eta3, width = sp.symbols("gamma eta1 eta2 eta3 width", positive=True)
k1, k2, k3, k4, phi1, phi2 = sp.symbols("k1 k2 k3 k4 phi1 phi2", positive=True)
c1, c2, lam, ksw = sp.symbols("c1 c2 lambda k", positive=True)
kp, ki, kd, fc_ff, s2_ff, eps = sp.symbols("K_p K_i K_d Fhat_c sigmahat_2 epsilon",
                                           positive=True)

COMMON = (J, Kt, Ke, R, S0, S1, S2, Fc, Fs, ws, theta, omega, yd, yd1, yd2,
          zh, muh, nuh, dh, chi, gam, eta1, eta2, eta3, width)


def sig(x, a):
    """sig^a(x) = |x|^a sgn(x) (docs/model.md §2)."""
    return sp.Abs(x) ** a * sp.sign(x)


def switching(x, kind: str):
    """sgn(x), sat(x/width) or tanh(x/width) (docs/model.md §3 options)."""
    return {"none": sp.sign(x), "sat": sp.Max(-1, sp.Min(1, x / width)),
            "tanh": sp.tanh(x / width)}[kind]


g = (Fc + (Fs - Fc) * sp.exp(-((omega / ws) ** 2))) / S0  # eq. 4
kappa = S0 - S1 * sp.Abs(omega) / g
b = Kt / (J * R)
friction_hat = muh * zh * kappa + (muh * S1 + nuh * S2) * omega


def magnitude(expr):
    """Σ|terms| of every sum in ``expr`` (products of magnitudes): the scale to which a
    float evaluation of ``expr`` is determined."""
    if expr.is_Add:
        return sp.Add(*map(magnitude, expr.args))
    if expr.is_Mul:
        return sp.Mul(*map(magnitude, expr.args))
    return sp.Abs(expr)


def estimator(q):
    """Observer and adaptive laws driven by q (ρ s for NFTSM, e2 for AIBSM), docs/model.md §3."""
    return (omega - sp.Abs(omega) * zh / g - gam * (q / J) * kappa,
            -eta2 * (q / J) * (zh * kappa + S1 * omega),
            -eta3 * (q / J) * S2 * omega,
            -eta1 * q / J)


def nftsm_expressions(kind: str):
    """(U, s, ẑ', μ̂', ν̂', Δ̂') of docs/model.md §2–3, e1 = y − yd."""
    e1, e2 = theta - yd, omega - yd1
    s = e1 + k1 * sig(e1, phi1) + k2 * sig(e2, phi2)
    rho = k2 * phi2 * sp.Abs(e2) ** (phi2 - 1)
    shaping = (1 / (k2 * phi2)) * sig(e2, 2 - phi2) * (1 + k1 * phi1 * sp.Abs(e1) ** (phi1 - 1))
    u = (1 / b) * (yd2 + Kt * Ke / (J * R) * omega
                   + muh * zh * kappa / J + (muh * S1 + nuh * S2) * omega / J + dh / J
                   - shaping - k3 * switching(s, kind) - k4 * s)
    return (u, s, *estimator(rho * s))


def aibsm_expressions(kind: str):
    """(U, e2, ẑ', μ̂', ν̂', Δ̂', χ') of docs/baselines.md §1."""
    e1 = theta - yd
    alpha1 = yd1 - c1 * e1 - lam * chi
    e2 = omega - alpha1
    alpha1_dot = yd2 - c1 * (omega - yd1) - lam * e1
    u = (1 / b) * (alpha1_dot + Kt * Ke / (J * R) * omega + (friction_hat + dh) / J
                   - e1 - c2 * e2 - ksw * switching(e2, kind))
    return (u, e2, *estimator(e2), e1)


def pid_expression():
    """U of docs/baselines.md §2."""
    e1, e2 = theta - yd, omega - yd1
    return (R / Kt) * (J * (yd2 - kp * e1 - ki * chi - kd * e2) + Kt * Ke / R * omega
                       + fc_ff * sp.tanh(omega / eps) + s2_ff * omega)


def draw_states(rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
    """Random measurements, references and controller states; e2 near 0 in a third."""
    def log_uniform(lo, hi):
        return np.exp(rng.uniform(np.log(lo), np.log(hi), n)) * rng.choice([-1.0, 1.0], n)

    omega_ = log_uniform(1e-7, 5.0)  # across ωs = 1.7e-4 rad/s up to slew speed
    e2 = log_uniform(1e-4, 3.0)
    near = rng.random(n) < 0.3
    e2[near] = log_uniform(1e-14, 1e-5)[near]
    e2[rng.random(n) < 0.05] = 0.0
    e1 = log_uniform(1e-9, 0.5)
    yd_ = rng.uniform(-0.5, 0.5, n)
    return {
        "theta": yd_ + e1, "omega": omega_, "yd": yd_, "yd1": omega_ - e2,
        "yd2": rng.uniform(-2.0, 2.0, n),
        "zhat": rng.uniform(-2e-4, 2e-4, n), "muhat": rng.uniform(0.3, 2.5, n),
        "nuhat": rng.uniform(0.3, 2.5, n), "deltahat": rng.uniform(-2.0, 2.0, n),
        "chi": rng.uniform(-0.1, 0.1, n),
    }


def estimation(rng) -> Estimation:
    return Estimation(gamma=float(10 ** rng.uniform(-3, 0)), eta1=float(10 ** rng.uniform(0, 4)),
                      eta2=float(10 ** rng.uniform(0, 3)), eta3=float(10 ** rng.uniform(0, 3)))


def layer(kind: str) -> BoundaryLayer:
    return BoundaryLayer() if kind == "none" else BoundaryLayer(kind=kind, width=3e-4)


def random_gains(controller: str, kind: str, rng: np.random.Generator):
    if controller == "nftsm":
        p2 = float(rng.uniform(1.05, 1.95))
        return NFTSMGains(k1=float(10 ** rng.uniform(-1, 1.5)), k2=float(10 ** rng.uniform(-2, 0)),
                          phi1=p2 + float(rng.uniform(0.05, 1.5)), phi2=p2,
                          k3=float(10 ** rng.uniform(-1, 1)), k4=float(10 ** rng.uniform(0, 2)),
                          estimation=estimation(rng), boundary_layer=layer(kind))
    if controller == "aibsm":
        return AIBSMGains(c1=float(10 ** rng.uniform(0, 2)), c2=float(10 ** rng.uniform(0, 2)),
                          lam=float(10 ** rng.uniform(0, 3)), k=float(10 ** rng.uniform(-2, 0)),
                          estimation=estimation(rng), boundary_layer=layer(kind))
    kp, kd = float(10 ** rng.uniform(2, 4)), float(10 ** rng.uniform(1, 2))
    return PIDGains(kp=kp, ki=float(rng.uniform(0.01, 0.99)) * kp * kd,  # Routh: Ki < Kp Kd
                    kd=kd, coulomb_ff=float(rng.uniform(0, 5)),
                    viscous_ff=float(rng.uniform(0, 0.2)),
                    ff_width=float(10 ** rng.uniform(-4, -2)))


def symbol_values(axis, gains, state: dict[str, float]) -> list[float]:
    m, f = axis.motor, axis.friction
    est = getattr(gains, "estimation", Estimation())
    bl = getattr(gains, "boundary_layer", BoundaryLayer())
    return [m.inertia, m.torque_constant, m.back_emf_constant, m.resistance, f.sigma0,
            f.sigma1, f.sigma2, f.coulomb, f.stiction, f.stribeck_velocity,
            *(state[k] for k in ("theta", "omega", "yd", "yd1", "yd2", "zhat", "muhat",
                                 "nuhat", "deltahat", "chi")),
            est.gamma, est.eta1, est.eta2, est.eta3, bl.width or 1.0]


def law_symbols(controller: str):
    return {"nftsm": (k1, k2, phi1, phi2, k3, k4), "aibsm": (c1, c2, lam, ksw),
            "pid": (kp, ki, kd, fc_ff, s2_ff, eps)}[controller]


def law_values(gains) -> list[float]:
    names = {"nftsm": ("k1", "k2", "phi1", "phi2", "k3", "k4"), "aibsm": ("c1", "c2", "lam", "k"),
             "pid": ("kp", "ki", "kd", "coulomb_ff", "viscous_ff", "ff_width")}[gains.kind]
    return [getattr(gains, n) for n in names]


def compiled(gains, axis, state: dict[str, float]):
    """(U, U before saturation, s, dx) from the kernels."""
    x = np.zeros(STATE_SIZE)
    x[ZHAT], x[MUHAT], x[NUHAT], x[DELTAHAT], x[CHI] = (state["zhat"], state["muhat"],
                                                        state["nuhat"], state["deltahat"],
                                                        state["chi"])
    dx, relax = np.zeros(STATE_SIZE), np.zeros(STATE_SIZE)
    u, u_raw, s, _ = evaluate(gains, axis, None, x, state["theta"], state["omega"],
                              state["yd"], state["yd1"], state["yd2"], dx, relax)
    return u, u_raw, s, dx


@pytest.mark.parametrize("kind", ["none", "sat", "tanh"])
@pytest.mark.parametrize("controller", ["nftsm", "aibsm"])
def test_law_and_estimator_rates_match_spec(controller: str, kind: str, paper_axis) -> None:
    exprs = nftsm_expressions(kind) if controller == "nftsm" else aibsm_expressions(kind)
    args = (*COMMON, *law_symbols(controller))
    fn = sp.lambdify(args, exprs, modules="numpy")
    scale_fn = sp.lambdify(args, [magnitude(e) for e in exprs], modules="numpy")
    rng = np.random.default_rng(20190 + len(controller) + len(kind))
    states = draw_states(rng, N_STATES)
    got, want, scale = [], [], []
    for i in range(N_STATES):
        state = {k: float(v[i]) for k, v in states.items()}
        gains = random_gains(controller, kind, rng)
        u, u_raw, s, dx = compiled(gains, paper_axis, state)
        values = (*symbol_values(paper_axis, gains, state), *law_values(gains))
        want.append(fn(*values))
        scale.append(scale_fn(*values))
        rates = [dx[ZHAT], dx[MUHAT], dx[NUHAT], dx[DELTAHAT]]
        if controller == "aibsm":
            rates.append(dx[CHI])
        assert u == u_raw  # no drive limit: nothing clipped
        got.append([u, s, *rates])
    got, want, scale = (np.array(a, dtype=float) for a in (got, want, scale))
    err = np.abs(got - want)
    names = ["U", "s", "zhat'", "muhat'", "nuhat'", "deltahat'", "chi'"][: got.shape[1]]
    relative_to_terms = np.max(err / np.where(scale > 0, scale, 1.0), axis=0)
    strict = np.sum(err <= RTOL * np.abs(want), axis=0)
    print(f"{controller}/{kind}: largest error / term size "
          f"{dict(zip(names, relative_to_terms.round(18).tolist(), strict=True))}; within 1e-9 "
          f"of the value itself: {dict(zip(names, strict.tolist(), strict=True))} of {N_STATES}")
    for j, name in enumerate(names):
        bad = np.flatnonzero(err[:, j] > RTOL * scale[:, j])
        assert bad.size == 0, (f"{name}: {bad.size} states differ, first {got[bad[0], j]!r} "
                               f"vs docs/model.md {want[bad[0], j]!r}")
    assert np.sum(np.abs(states["omega"] - states["yd1"]) < 1e-5) > N_STATES // 5


def test_pid_matches_baselines(paper_axis) -> None:
    fn = sp.lambdify((*COMMON, *law_symbols("pid")), pid_expression(), modules="numpy")
    rng = np.random.default_rng(2)
    states = draw_states(rng, N_STATES)
    for i in range(N_STATES):
        state = {k: float(v[i]) for k, v in states.items()}
        gains = random_gains("pid", "none", rng)
        u, _, _, _ = compiled(gains, paper_axis, state)
        want = fn(*symbol_values(paper_axis, gains, state), *law_values(gains))
        assert u == pytest.approx(want, rel=RTOL, abs=0)


def test_drive_limit_clips_and_reports_the_raw_value(paper_axis) -> None:
    gains = NFTSMGains(k1=10.0, k2=0.3, phi1=2.2, phi2=1.5, k3=5.0, k4=50.0)
    x = np.array([0.0, 1.0, 1.0, 0.0, 0.0])
    dx, relax = np.zeros(STATE_SIZE), np.zeros(STATE_SIZE)
    for theta_, sign in ((0.5, -1.0), (-0.5, 1.0)):
        u, u_raw, _, _ = evaluate(gains, paper_axis, 24.0, x, theta_, 0.0, 0.0, 0.0, 0.0, dx,
                                  relax)
        assert abs(u_raw) > 24.0
        assert u == sign * 24.0
