"""Open-loop presliding model and the dynamic fit (docs/model.md §5, eq. 11–15)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from eots.config.rig import Rig
from eots.identify import (
    BreakawayWarning,
    IdentificationError,
    PreslidingExcitation,
    PreslidingFit,
    PreslidingResolutionWarning,
    presliding_torque,
    run_presliding_experiment,
)
from eots.model.axis import plant_vector
from eots.model.open_loop import run_open_loop, torque_driven

DEG = math.pi / 180
SHORT = PreslidingExcitation(ramp_time=2.0, chirp_time=2.0, steps=2)


def reference_angle(axis, segments, ts):
    """Plain-Python LuGre (eq. 1, 3–5, current drive) by SciPy Radau, segment by segment."""
    f, J = axis.friction, axis.motor.inertia

    def rhs(_t, x, torque):
        _, w, z = x
        g = (f.coulomb + (f.stiction - f.coulomb) * math.exp(-(w / f.stribeck_velocity) ** 2)
             ) / f.sigma0
        dz = w - abs(w) * z / g
        return [w, (torque - f.sigma0 * z - f.sigma1 * dz - f.sigma2 * w) / J, dz]

    x, t0, out = np.zeros(3), 0.0, [np.zeros(3)]
    for duration, torque in segments:
        n = round(duration / ts)
        grid = t0 + ts * np.arange(1, n + 1)
        sol = solve_ivp(rhs, (t0, grid[-1]), x, args=(torque,), method="Radau", t_eval=grid,
                        rtol=1e-11, atol=[1e-14, 1e-12, 1e-14])
        out.extend(sol.y.T)
        x, t0 = sol.y[:, -1], grid[-1]
    return np.array(out)


def test_open_loop_kernel_matches_a_stiff_reference_solver(swapped_axis) -> None:
    ts = 1e-3
    # presliding steps, then 6 N m > Fs: gross sliding, relaxation rate ~4e3 1/s
    segments = [(0.05, 0.0), (0.1, 1.0), (0.1, -0.8), (0.05, 6.0), (0.1, 0.0)]
    torque = np.concatenate([np.full(round(d / ts), v) for d, v in segments])
    time = np.arange(torque.size + 1) * ts
    torque = np.append(torque, 0.0)
    ref = reference_angle(swapped_axis, segments, ts)
    plant = torque_driven(plant_vector(swapped_axis))
    err = {n: np.abs(run_open_loop(plant, time, torque, np.zeros(3), n) - ref).max(axis=0)
           for n in (10, 40)}
    span = np.ptp(ref, axis=0)
    assert np.all(err[10] < 2e-5 * span)
    # fourth order: 4× more steps, ~4⁴ = 256× smaller error
    assert np.all(err[10] / err[40] > 100)


def test_fit_recovers_sigma0_sigma1_from_exact_data(swapped_axis) -> None:
    exact = Rig(mode="rig", sample_period=1e-3)  # no quantisation, no noise
    time, torque, angle = run_presliding_experiment(swapped_axis, exact, SHORT)
    fit = PreslidingFit(swapped_axis).fit(time, torque, angle)
    f = swapped_axis.friction
    assert fit.params_["sigma0"] == pytest.approx(f.sigma0, rel=1e-3)
    assert fit.params_["sigma1"] == pytest.approx(f.sigma1, rel=1e-3)
    assert fit.rms_ < 1e-4 * np.ptp(angle)
    # eq. 11–12 first guesses: σ0 from the quasi-static slope, σ1 at critical damping
    assert fit.initial_guess_["sigma0"] == pytest.approx(f.sigma0, rel=0.25)
    critical = 2 * math.sqrt(fit.initial_guess_["sigma0"] * swapped_axis.motor.inertia)
    assert fit.initial_guess_["sigma1"] == pytest.approx(critical - f.sigma2)
    assert fit.predict(time, torque, 0.0) == pytest.approx(angle, abs=1e-3 * np.ptp(angle))
    assert fit.axis_.friction.sigma0 == fit.params_["sigma0"]


def test_excitation_stays_below_the_smallest_steady_friction() -> None:
    time, torque = presliding_torque(PreslidingExcitation(), 1.52, 1e-3)
    assert np.max(np.abs(torque)) == pytest.approx(0.8 * 1.52)
    assert np.all(np.diff(time) == pytest.approx(1e-3))
    with pytest.raises(ValueError, match="quarter of the sample rate"):
        presliding_torque(PreslidingExcitation(chirp_stop=300.0), 1.52, 1e-3)
    with pytest.raises(ValueError, match="chirp_start"):
        PreslidingExcitation(chirp_start=90.0, chirp_stop=80.0)


def test_paper_encoder_warns_presliding_is_below_resolution(paper_axis) -> None:
    rig = Rig(mode="rig", sample_period=1e-3, encoder_resolution=0.01 * DEG)
    time, torque, angle = run_presliding_experiment(paper_axis, rig, SHORT)
    with pytest.warns(PreslidingResolutionWarning, match="below the sensor resolution"), \
            pytest.raises(IdentificationError, match="never changes"):
        PreslidingFit(paper_axis).fit(time, torque, angle)


def test_a_few_counts_warn_but_still_fit(swapped_axis) -> None:
    rig = Rig(mode="rig", sample_period=1e-3, encoder_resolution=0.003 * DEG,
              angle_noise_std=0.0003 * DEG, seed=3)
    time, torque, angle = run_presliding_experiment(swapped_axis, rig, SHORT)
    with pytest.warns(PreslidingResolutionWarning, match=r"spans [1-3] encoder step"):
        fit = PreslidingFit(swapped_axis).fit(time, torque, angle)
    assert fit.resolution_ == pytest.approx(0.003 * DEG)
    assert fit.params_["sigma0"] > 0


def test_torque_above_breakaway_warns(swapped_axis) -> None:
    time = np.arange(200) * 1e-3
    torque = np.where(time > 0.05, 1.6, 0.0)  # > Fc = 1.52 N m
    angle = run_open_loop(torque_driven(plant_vector(swapped_axis)), time, torque,
                          np.zeros(3), 4)[:, 0]
    with pytest.warns(BreakawayWarning, match="may slide"):
        PreslidingFit(swapped_axis).fit(time, torque, angle)


def test_rejects_bad_weights_and_records(swapped_axis) -> None:
    with pytest.raises(ValueError, match="weights"):
        PreslidingFit(swapped_axis, c1=0.0, c2=0.0)
    with pytest.raises(IdentificationError, match=r"index 2, column 'time'.*increasing"):
        PreslidingFit(swapped_axis).fit([0.0, 0.1, 0.1, 0.2], [0, 1, 1, 0], [0, 1, 2, 3])
    with pytest.raises(IdentificationError, match="fewer than 3"):
        PreslidingFit(swapped_axis).fit([0.0, 0.1], [0, 1], [0, 1e-5])


def test_static_parameters_one_percent_off_still_give_sigma0_sigma1(paper_axis) -> None:
    # no Stribeck dip (Fs < Fc): the default ramp takes the bristle to 0.8 of its rest
    # range; eq. 12's overdamped guess once trapped the search at 12× the true σ1 here
    truth = paper_axis.with_friction(stribeck_velocity=1.0 * DEG)
    rig = Rig(mode="rig", sample_period=1e-3, encoder_resolution=0.001 * DEG,
              angle_noise_std=0.0002 * DEG)
    time, torque, angle = run_presliding_experiment(truth, rig, reference_torque=1.01 * 1.52)
    f = truth.friction
    believed = truth.with_friction(coulomb=1.01 * f.coulomb, stiction=1.01 * f.stiction)
    fit = PreslidingFit(believed).fit(time, torque, angle)
    assert fit.params_["sigma0"] == pytest.approx(f.sigma0, rel=0.05)
    assert fit.params_["sigma1"] == pytest.approx(f.sigma1, rel=0.10)
