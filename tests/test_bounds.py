"""Finite-time bounds (docs/model.md §4): closed forms vs quadrature, ODE integration and the
closed loop; out-of-range parameters; the ``eots bounds`` command."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp, trapezoid
from scipy.special import hyp2f1
from typer.testing import CliRunner

from eots.analysis.bounds import (
    first_time_within,
    reaching_time_bound,
    rho,
    sliding_time,
    sliding_time_quadrature,
)
from eots.cli.main import app
from eots.config.controllers import Estimation, NFTSMGains
from eots.config.rig import Rig, Solver
from eots.config.scenario import Scenario
from eots.config.signals import StepReference
from eots.sim.simulate import simulate

EXAMPLE = {"k1": 2.0, "k2": 0.05, "phi1": 2.2, "phi2": 1.6}


def random_surfaces(n: int, seed: int = 4):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        phi2 = float(rng.uniform(1.02, 1.98))
        yield (float(10 ** rng.uniform(-2, 2)), float(10 ** rng.uniform(-3, 1)),
               phi2 + float(rng.uniform(0.01, 2.0)), phi2, float(10 ** rng.uniform(-4, 0.5)))


def surface_dynamics(k1, k2, phi1, phi2):
    """e1' on s = 0 (docs/model.md §4)."""
    def rhs(_t, y):
        e = abs(y[0])
        return [-math.copysign(((e + k1 * e**phi1) / k2) ** (1 / phi2), y[0])]
    return rhs


def test_spec_example() -> None:
    assert sliding_time(**EXAMPLE, e1_0=0.3) == pytest.approx(0.24586, abs=5e-6)
    assert sliding_time(**EXAMPLE, e1_0=-0.3) == sliding_time(**EXAMPLE, e1_0=0.3)
    assert sliding_time(**EXAMPLE, e1_0=0.0) == 0.0


def test_closed_form_equals_quadrature() -> None:
    for k1, k2, phi1, phi2, e in random_surfaces(60):
        closed = sliding_time(k1, k2, phi1, phi2, e)
        assert closed == pytest.approx(sliding_time_quadrature(k1, k2, phi1, phi2, e),
                                       rel=1e-9), (k1, k2, phi1, phi2, e)
        part = sliding_time(k1, k2, phi1, phi2, e, e1_end=0.1 * e)
        assert part == pytest.approx(sliding_time_quadrature(k1, k2, phi1, phi2, e, 0.1 * e),
                                     rel=1e-9)
        assert 0 < part < closed


@pytest.mark.parametrize("fraction", [1e-1, 1e-3, 1e-6])
def test_closed_form_equals_integrated_surface_dynamics(fraction: float) -> None:
    for k1, k2, phi1, phi2, e in random_surfaces(8, seed=5):
        eps = fraction * e

        def reached(_t, y, eps=eps):
            return y[0] - eps
        reached.terminal, reached.direction = True, -1
        horizon = 2 * sliding_time(k1, k2, phi1, phi2, e)
        sol = solve_ivp(surface_dynamics(k1, k2, phi1, phi2), (0, horizon), [e],
                        method="DOP853", events=reached, rtol=1e-11, atol=1e-14 * e)
        assert sol.status == 1
        assert sol.t_events[0][0] == pytest.approx(
            sliding_time(k1, k2, phi1, phi2, e, e1_end=eps), rel=1e-8)


def test_paper_printed_prefactor_is_wrong() -> None:
    """docs/model.md §8.6: the printed (19)/(49) prefactor φ2 |e1|^(1−1/φ2) / (k1 (φ2 − 1)) lacks
    k2^(1/φ2) and divides by k1; it gives 0.799 s where quadrature gives 0.24586 s."""
    k1, phi1, phi2, e = EXAMPLE["k1"], EXAMPLE["phi1"], EXAMPLE["phi2"], 0.3
    beta = (phi2 - 1) / ((phi1 - 1) * phi2)
    printed = (phi2 * e ** (1 - 1 / phi2) / (k1 * (phi2 - 1))
               * hyp2f1(1 / phi2, beta, 1 + beta, -k1 * e ** (phi1 - 1)))  # eq. 49 as printed
    assert printed == pytest.approx(0.799, abs=5e-3)
    assert sliding_time_quadrature(**EXAMPLE, e1_0=0.3) == pytest.approx(0.24586, abs=5e-6)


@pytest.mark.parametrize(("k3", "k4", "s0", "rho_min"),
                         [(5.0, 50.0, 0.1, 0.2), (0.1, 1.0, -2.0, 1.5), (20.0, 0.5, 1e-3, 0.01)])
def test_reaching_bound_equals_comparison_system(k3, k4, s0, rho_min) -> None:
    """Lemma 1 is exact for V' = −τ2 V^½ − τ1 V: check by quadrature and by an ODE."""
    bound = reaching_time_bound(k3, k4, s0, rho_min)
    tau1, tau2 = 2 * k4 * rho_min, math.sqrt(2) * k3 * rho_min
    v0 = s0**2 / 2
    # ∫ dV / (τ2 V^½ + τ1 V) over (0, V0]: V^(−½) singularity as the alg weight
    by_quad, _ = quad(lambda v: 1 / (tau2 + tau1 * math.sqrt(v)), 0, v0, weight="alg",
                      wvar=(-0.5, 0.0), epsabs=0, epsrel=1e-12)
    assert bound == pytest.approx(by_quad, rel=1e-9)

    def rhs(_t, y):  # s' = −ρmin (k3 sgn s + k4 s)
        return [-rho_min * (k3 * math.copysign(1.0, y[0]) + k4 * y[0])]

    def hit(_t, y):
        return y[0]
    hit.terminal = True
    sol = solve_ivp(rhs, (0, 2 * bound), [s0], method="DOP853", events=hit, rtol=1e-11,
                    atol=1e-15)
    assert sol.t_events[0][0] == pytest.approx(bound, rel=1e-8)


def test_reaching_bound_holds_in_closed_loop(paper_axis) -> None:
    """Reaching from s(0) ≈ 0.42 with the model known to the controller (μ = ν = 1,
    Δ = 0, non-adapted estimates, γ → 0 so ẑ = z): s' = ρ(−k3 sgn s − k4 s) exactly, so
    ∫₀^Tr ρ dt = ln(1 + k4|s0|/k3)/k4, and Tr ≤ the bound for the run's measured ρmin."""
    k3, k4 = 5.0, 50.0
    gains = NFTSMGains(**EXAMPLE, k3=k3, k4=k4,
                       estimation=Estimation(gamma=1e-12, adaptation=False))
    sc = Scenario(axis=paper_axis, controller=gains, reference=StepReference(amplitude=0.0),
                  rig=Rig(mode="ideal"), solver=Solver(step=1e-5, log_period=1e-5),
                  duration=1.5, initial_angle=0.3, initial_rate=-0.5)
    r = simulate(sc)
    s0 = r.sliding[0]
    measured = first_time_within(r.t, r.sliding, 1e-6 * abs(s0))
    before = r.t <= measured
    rho_run = rho(r.rate[before], EXAMPLE["k2"], EXAMPLE["phi2"])
    bound = reaching_time_bound(k3, k4, s0, float(rho_run.min()))
    integral = trapezoid(rho_run, r.t[before])
    exact = math.log1p(k4 * abs(s0) / k3) / k4
    print(f"s0 = {s0:.4f}: measured reaching time {measured:.4f} s, bound {bound:.4f} s "
          f"(rho_min = {rho_run.min():.4f}); ∫rho dt = {integral:.6f} vs {exact:.6f}")
    assert measured <= bound
    assert integral == pytest.approx(exact, rel=5e-3)


@pytest.mark.parametrize(("changes", "name"), [
    ({"k1": 0.0}, "k1"), ({"k2": -1.0}, "k2"), ({"phi2": 1.0}, "phi2"), ({"phi2": 2.0}, "phi2"),
    ({"phi1": 1.6}, "phi1"), ({"phi1": 1.2}, "phi1"), ({"k1": math.nan}, "k1"),
    ({"e1_0": math.inf}, "e1_0"), ({"e1_end": 0.5}, "e1_end"), ({"e1_end": -0.1}, "e1_end"),
])
def test_sliding_time_rejects_out_of_range(changes, name) -> None:
    args = {**EXAMPLE, "e1_0": 0.3} | changes
    for fn in (sliding_time, sliding_time_quadrature):
        with pytest.raises(ValueError, match=name):
            fn(**args)


@pytest.mark.parametrize(("changes", "name"), [
    ({"k3": 0.0}, "k3"), ({"k4": -2.0}, "k4"), ({"rho_min": 0.0}, "rho_min"),
    ({"s0": math.nan}, "s0"),
])
def test_reaching_bound_rejects_out_of_range(changes, name) -> None:
    with pytest.raises(ValueError, match=name):
        reaching_time_bound(**({"k3": 5.0, "k4": 50.0, "s0": 0.1, "rho_min": 0.2} | changes))


def test_first_time_within_interpolates_and_raises() -> None:
    t = np.array([0.0, 1.0, 2.0])
    assert first_time_within(t, np.array([1.0, 0.5, 0.0]), 0.25) == pytest.approx(1.5)
    with pytest.raises(ValueError, match="never falls"):
        first_time_within(t, np.ones(3), 0.5)


SURFACE_ARGS = ["bounds", "--k1", "2", "--k2", "0.05", "--phi1", "2.2", "--phi2", "1.6",
                "--e1", "0.3 rad"]
REACHING_ARGS = ["--k3", "5", "--k4", "50", "--s0", "0.1 rad", "--rho-min", "0.2"]


def test_cli_prints_sliding_time() -> None:
    result = CliRunner().invoke(app, SURFACE_ARGS)
    assert result.exit_code == 0, result.output
    assert "0.245858 s" in result.output


def test_cli_json() -> None:
    out = CliRunner().invoke(app, [*SURFACE_ARGS, "--json"])
    assert out.exit_code == 0, out.output
    assert json.loads(out.output) == {"sliding_time_s": pytest.approx(0.24586, abs=5e-6)}
    out = CliRunner().invoke(app, [*SURFACE_ARGS, *REACHING_ARGS, "--json"])
    data = json.loads(out.output)
    assert data["reaching_time_bound_s"] == pytest.approx(
        reaching_time_bound(5.0, 50.0, 0.1, 0.2), rel=1e-12)
    assert set(data) == {"sliding_time_s", "reaching_time_bound_s"}


def test_cli_text_states_the_rho_assumption() -> None:
    out = CliRunner().invoke(app, [*SURFACE_ARGS, *REACHING_ARGS])
    assert out.exit_code == 0
    assert "rho_min" in out.output and "reaching time bound" in out.output


@pytest.mark.parametrize(("args", "message"), [
    (["--phi2", "2.5"], "phi2 must lie in (1, 2)"),
    (["--k1", "-1"], "k1 must be"),
    (["--phi1", "1.5"], "phi1 must"),
    (REACHING_ARGS[:4], "missing --s0 --rho-min"),
    ([*REACHING_ARGS[:6], "--rho-min", "0"], "rho_min must be"),
])
def test_cli_rejects_out_of_range(args, message) -> None:
    out = CliRunner().invoke(app, [*SURFACE_ARGS, *args])
    assert out.exit_code == 2
    assert message in out.output
