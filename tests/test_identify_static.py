"""Static Stribeck fit (docs/model.md §5, eq. 7–10) on synthetic data with known parameters."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import approx_fprime

from eots.identify import IdentificationError, StaticFrictionFit, UndeterminedWarning
from eots.identify.static import stribeck_jacobian
from eots.model.friction import steady_state_friction

TRUTH = {"Fc": 1.52, "Fs": 4.78, "omega_s": 0.0175, "sigma2": 0.143}
NOISE = 0.005  # N m


def synthetic(truth=TRUTH, *, noise=NOISE, seed=0, speeds=None):
    """Both directions, log-spaced speeds ωs/10 … 2 rad/s, Gaussian torque noise."""
    grid = np.geomspace(0.1 * truth["omega_s"], 2.0, 16) if speeds is None else speeds
    velocity = np.concatenate([grid, -grid])
    torque = steady_state_friction(velocity, truth["Fc"], truth["Fs"], truth["omega_s"],
                                   truth["sigma2"])
    return velocity, torque + np.random.default_rng(seed).normal(0.0, noise, velocity.size)


def test_recovers_known_parameters_within_four_standard_errors() -> None:
    fit = StaticFrictionFit().fit(*synthetic())
    for name, true in TRUTH.items():
        assert abs(fit.params_[name] - true) < 4 * fit.stderr_[name], name
        assert fit.params_[name] == pytest.approx(true, rel=0.02), name
    assert fit.rms_ == pytest.approx(NOISE, rel=0.35)
    assert fit.n_ == 32 and fit.undetermined_ == []


def test_standard_errors_match_the_scatter_over_noise_seeds() -> None:
    fits = [StaticFrictionFit().fit(*synthetic(seed=s)) for s in range(40)]
    for name in TRUTH:
        scatter = np.std([f.params_[name] for f in fits], ddof=1)
        typical = np.median([f.stderr_[name] for f in fits])
        assert typical == pytest.approx(scatter, rel=0.35), name


def test_noise_free_data_is_fitted_exactly() -> None:
    fit = StaticFrictionFit().fit(*synthetic(noise=0.0))
    for name, true in TRUTH.items():
        assert fit.params_[name] == pytest.approx(true, rel=1e-6), name


def test_jacobian_matches_finite_differences() -> None:
    velocity = np.array([-1.0, -0.02, -0.004, 0.003, 0.0175, 0.05, 1.5])
    p = np.array(list(TRUTH.values()))
    numeric = approx_fprime(p, lambda q: steady_state_friction(velocity, *q), 1e-7 * p)
    assert stribeck_jacobian(velocity, *p) == pytest.approx(numeric, rel=1e-4, abs=1e-6)


def test_one_sided_and_per_direction_fits_see_an_asymmetric_axis() -> None:
    positive = {"Fc": 1.5, "Fs": 4.5, "omega_s": 0.02, "sigma2": 0.15}
    negative = {"Fc": 1.8, "Fs": 5.0, "omega_s": 0.015, "sigma2": 0.12}
    vp, tp = synthetic(positive, noise=0.0)
    vn, tn = synthetic(negative, noise=0.0)
    velocity = np.concatenate([vp[vp > 0], vn[vn < 0]])
    torque = np.concatenate([tp[vp > 0], tn[vn < 0]])
    each = StaticFrictionFit("each").fit(velocity, torque)
    for side, truth in (("positive", positive), ("negative", negative)):
        one = StaticFrictionFit(side).fit(velocity, torque)
        for name, true in truth.items():
            assert one.params_[name] == pytest.approx(true, rel=1e-5), (side, name)
            assert each.directions_[side].params_[name] == pytest.approx(true, rel=1e-5)
    # the symmetric fit lies between the two sides
    assert positive["Fc"] < each.params_["Fc"] < negative["Fc"]


def test_prediction_is_odd_and_on_the_curve() -> None:
    fit = StaticFrictionFit().fit(*synthetic(noise=0.0))
    w = np.array([0.001, 0.0175, 0.5])
    assert fit.predict(-w) == pytest.approx(-fit.predict(w))
    assert fit.predict(w) == pytest.approx(steady_state_friction(w, *TRUTH.values()), rel=1e-6)
    assert fit.friction_fields()["stribeck_velocity"] == fit.params_["omega_s"]


def test_speeds_far_above_the_stribeck_velocity_leave_it_undetermined() -> None:
    speeds = np.geomspace(1.0, 3.0, 8)  # ≥ 57 ωs: exp(−(ω/ωs)²) = 0 to machine precision
    with pytest.warns(UndeterminedWarning, match="omega_s"):
        fit = StaticFrictionFit().fit(*synthetic(speeds=speeds, noise=0.001))
    assert fit.params_["Fc"] == pytest.approx(TRUTH["Fc"], rel=0.01)


def test_torque_that_drives_the_motion_is_rejected() -> None:
    velocity, torque = synthetic(noise=0.0)
    with pytest.raises(IdentificationError, match="does not oppose the motion"):
        StaticFrictionFit().fit(velocity, -torque)


def test_bad_arrays_name_the_index() -> None:
    velocity, torque = synthetic(noise=0.0)
    torque[3] = np.nan
    with pytest.raises(IdentificationError, match="index 3, column 'torque'"):
        StaticFrictionFit().fit(velocity, torque)
    with pytest.raises(IdentificationError, match=r"index 0, column 'velocity'.*speed 0"):
        StaticFrictionFit().fit(np.r_[0.0, velocity[1:]], np.nan_to_num(torque))
