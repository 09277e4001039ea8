"""Sentences that explain numbers the report prints, computed from the runs themselves.

Today: why the friction estimate's error reaches hundreds of N m on a step while the
true friction stays below 6 N m (:func:`friction_paragraphs`). Every number in the text
comes from the run's :func:`eots.reproduction.friction_peak.friction_peak`.
"""

from __future__ import annotations

from collections.abc import Sequence

from eots.reproduction.plan import COMPARED, CONTROLLER_LABELS
from eots.reproduction.runner import Outcome


def _peak_text(o: Outcome) -> str:
    p = o.friction_peak
    assert p is not None
    at_bound = []
    if abs(abs(p["zhat_rad"]) - p["z_bound_rad"]) <= 1e-3 * p["z_bound_rad"]:
        at_bound.append("ẑ sits on its projection bound")
    if abs(p["muhat"] - p["mu_high"]) <= 1e-6 * p["mu_high"]:
        at_bound.append("μ̂ on its upper bound")
    opposite = p["zhat_rad"] * p["z_rad"] < 0
    return (
        f"In `{o.scenario}` with {CONTROLLER_LABELS.get(o.controller, o.controller)}, "
        f"|F̂ − F_f| peaks at {abs(p['error_Nm']):.4g} N m (t = {p['t_s']:.3g} s) while "
        f"|F_f| never exceeds {p['max_abs_friction_Nm']:.3g} N m. At that instant the "
        f"controller's rate is {p['rate_rad_s']:.3g} rad/s, so κ = σ0 − σ1|ω|/g(ω) = "
        f"{p['kappa_Nm_rad']:.3g} N m/rad. The true friction is "
        f"μ z κ + (μσ1 + νσ2)ω = {p['true_bristle_term_Nm']:.4g} + "
        f"{p['true_rate_term_Nm']:.4g} = {p['friction_Nm']:.3g} N m: two large terms that "
        "nearly cancel. The estimate F̂ = μ̂ ẑ κ + (μ̂σ1 + ν̂σ2)ω has "
        f"ẑ = {p['zhat_rad']:.3g} rad (true z = {p['z_rad']:.3g} rad"
        + (", the opposite sign" if opposite else "") +  f") and μ̂ = {p['muhat']:.3g} "
        f"(true μ = {p['mu']:g})" + (f" — {' and '.join(at_bound)}" if at_bound else "")
        + f", so its terms are {p['est_bristle_term_Nm']:.4g} + "
        f"{p['est_rate_term_Nm']:.4g} = {p['friction_est_Nm']:.4g} N m and add instead of "
        "cancelling. The cause is the observer correction −γ(ρ s/J)κ (docs/model.md §3): "
        "while the drive is saturated the law cannot hold the reaching law, s stays "
        f"large and, multiplied by |κ| = {abs(p['kappa_Nm_rad']):.2g} N m/rad, pushes ẑ "
        "away from z (to its bound when projection is on) and μ̂ with it "
        "(docs/model.md §3a.1–2). The drive voltage at that instant is "
        f"{p['voltage_V']:.3g} V, so the estimate does not reach the axis while the "
        "drive is saturated. Over the second half of the run the RMS of F̂ − F_f is "
        f"{p['rms_error_second_half_Nm']:.3g} N m."
    )


def peaks_table(outcomes: Sequence[Outcome]) -> dict:
    """The largest |F̂ − F_f| of every compared run, with μ̂ and ẑ at that instant."""
    runs = [o for o in outcomes
            if o.ok and o.controller in COMPARED and o.friction_peak is not None]
    return {"header": ["scenario", "controller", "max |F̂ − F_f| [N m]", "at t [s]",
                       "μ̂ (true μ)", "ẑ [rad] (bound)", "U [V]"],
            "rows": [[o.scenario, o.controller, f"{abs(p['error_Nm']):.3g}", f"{p['t_s']:.3g}",
                      f"{p['muhat']:.3g} ({p['mu']:g})",
                      f"{p['zhat_rad']:.3g} (±{p['z_bound_rad']:.3g})", f"{p['voltage_V']:.3g}"]
                     for o in runs for p in (o.friction_peak,)]}


def friction_paragraphs(outcomes: Sequence[Outcome]) -> list[str]:
    """The compared run with the largest |F̂ − F_f| in the whole reproduction, explained;
    empty when no compared run has a friction estimate."""
    runs = [o for o in outcomes
            if o.ok and o.controller in COMPARED and o.friction_peak is not None]
    if not runs:
        return []
    worst = max(runs, key=lambda o: abs(o.friction_peak["error_Nm"]))
    return [_peak_text(worst),
            "The table gives the same instant for every compared run. Where μ̂ stays near "
            "its initial value 1 (adaptation is slow, docs/model.md §3a.4), F̂ misses the "
            "bristle friction by the fraction (μ − μ̂)/μ."]
