"""Fair tuning (docs/baselines.md §4):
one procedure, one objective, one budget for every controller.

For a gains family the ``[tuning]`` table of ``presets/controllers/<family>.toml`` is
the plan: the scenario the objective is measured on (shortened to ``duration``; the
ideal variant for the families the scenarios use, the rig variant for the ``-rig``
families of the sensitivity study in docs/gains.md),
the objective (:class:`~eots.campaigns.objective.Objective`), the budget (``trials``),
the ``seed``, the fixed options (projection, boundary-layer kind) and the rig check.
Each controller gets an Optuna study (multivariate TPE, seeded, SQLite storage) whose
first trial is its hand-chosen start (:mod:`eots.campaigns.spaces`).

Rig check (docs/model.md §3a): every trial's gains also run on the rig variant of the scenario
for the same duration; a trial is infeasible (Optuna constraints, never chosen as best)
if either run diverges or if, over the second half of the rig run, the drive is
saturated more than ``rig_max_late_saturation`` of the time (a full-drive limit
cycle), the RMS error exceeds ``rig_max_late_rms_error`` (deg), or the drive command
varies faster than ``rig_max_late_control_variation`` (V/s, total variation per
second: a chattering limit cycle that the plant's inertia hides from the angle).

Two-axis plans (a family whose ``[tuning]`` names ``scenarios``, such as
``stabilization``): the objective is summed over those two-axis scenarios (the exposure
jitter at the plan's ``exposure`` plus ``drift_weight`` times the drift, µrad;
:mod:`eots.campaigns.stabilization_objective`),
both axes take the trial's gains, and a trial is infeasible if a run diverges, if an
axis's RMS voltage or TV(U)/T exceeds the plan's bound, or, for a plan with
``min_phase_margin`` / ``min_gain_margin``, if an axis's sampled-loop margin falls short
(:func:`eots.interop.axis_margins.axis_margins`; laws without a linear part at zero have
none to bound). There is no separate rig check: the scenarios are rig runs already.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import optuna
from optuna.trial import TrialState

from eots.campaigns.objective import Objective, evaluate
from eots.campaigns.spaces import SPACES, tunable
from eots.campaigns.stabilization_objective import (
    AXES,
    MEASURE_NAMES,
    StabilizationObjective,
    evaluate_all,
)
from eots.campaigns.storage import open_storage
from eots.config.gimbal_presets import is_gimbal_data
from eots.config.gimbal_scenario import GimbalScenario
from eots.config.presets import (
    ConfigError,
    load_scenario,
    preset_root,
    read_toml,
    resolve_preset,
    scenario_names,
    tuning_info,
)
from eots.config.scenario import Scenario


def __getattr__(name: str):
    if name == "TUNABLE":  # every registered controller with a search space
        return tunable()
    raise AttributeError(name)


# how long check_resumable waits for the plan of a study another process has just created
PLAN_WAIT_S = 10.0
PLAN_KEYS = ("scenario", "duration", "error_measure", "chatter_weight", "trials", "seed",
             "projection", "boundary_layer")
CHECK_KEYS = ("rig_max_late_saturation", "rig_max_late_rms_error",
              "rig_max_late_control_variation")
#: a two-axis plan's keys (``duration`` optional: absent, each scenario runs its own length)
AZEL_PLAN_KEYS = ("scenarios", "error_measure", "exposure", "drift_weight", "max_rms_voltage",
                  "max_control_variation", "trials", "seed", "projection", "boundary_layer")
AZEL_MEASURE = "exposure_jitter"
MARGIN_KEYS = ("min_phase_margin", "min_gain_margin")  # optional in a two-axis plan


@dataclass(frozen=True)
class Plan:
    """How a family is tuned; read from its ``[tuning]`` table (:meth:`from_preset`)."""

    family: str
    scenario: str
    check_scenario: str | None
    duration: str | None
    objective: Objective | StabilizationObjective
    trials: int
    seed: int
    fixed: dict[str, Any]
    rig_max_late_saturation: float = 0.0
    rig_max_late_rms_error: float = 0.0
    rig_max_late_control_variation: float = 0.0
    validation: tuple[str, ...] = ()
    #: two-axis plans: the scenarios the objective sums over (``scenario`` is the first)
    scenarios: tuple[str, ...] = ()
    max_rms_voltage: float = 0.0
    max_control_variation: float = 0.0
    min_phase_margin: float | None = None
    min_gain_margin: float | None = None

    @property
    def two_axis(self) -> bool:
        return bool(self.scenarios)

    @classmethod
    def from_preset(cls, family: str, *, trials: int | None = None,
                    seed: int | None = None) -> Plan:
        """The plan of ``family``; ``trials`` and ``seed`` may override the preset's."""
        info = tuning_info(family)
        if "scenarios" in info:
            return cls._two_axis(family, info, trials, seed)
        needed = PLAN_KEYS + (CHECK_KEYS if "check_scenario" in info else ())
        missing = [k for k in needed if k not in info]
        if missing:
            raise ConfigError(f"gains family {family!r}: [tuning] lacks {', '.join(missing)}")
        if _is_two_axis(info["scenario"]):
            raise ConfigError(f"gains family {family!r}: [tuning] scenario "
                              f"{info['scenario']!r} is a two-axis scenario; name two-axis "
                              f"scenarios in 'scenarios' with error_measure = {AZEL_MEASURE!r}")
        trials = _trials(info, trials)
        return cls(family=family, scenario=info["scenario"],
                   check_scenario=info.get("check_scenario"), duration=info["duration"],
                   objective=Objective(info["error_measure"], float(info["chatter_weight"])),
                   trials=int(trials), seed=int(info["seed"] if seed is None else seed),
                   fixed={"projection": info["projection"],
                          "boundary_layer": info["boundary_layer"]},
                   validation=tuple(info.get("validation_scenarios", family_scenarios(family))),
                   **{k: float(info[k]) for k in CHECK_KEYS if k in info})

    @classmethod
    def _two_axis(cls, family: str, info: dict[str, Any], trials: int | None,
                  seed: int | None) -> Plan:
        """A two-axis plan (module docstring), its keys checked."""
        def bad(text: str) -> ConfigError:
            return ConfigError(f"gains family {family!r}: [tuning] {text}")

        missing = [k for k in AZEL_PLAN_KEYS if k not in info]
        if missing:
            raise bad(f"lacks {', '.join(missing)}")
        for key in ("scenario", "check_scenario", *CHECK_KEYS):
            if key in info:
                raise bad(f"has both 'scenarios' (a two-axis plan) and {key!r} (a one-axis "
                          "plan's); a two-axis plan has no rig check: its runs are rig runs")
        if info["error_measure"] != AZEL_MEASURE:
            raise bad(f"error_measure must be {AZEL_MEASURE!r} for two-axis scenarios; got "
                      f"{info['error_measure']!r}")
        names = info["scenarios"]
        if not isinstance(names, list) or not names or not all(isinstance(n, str)
                                                                for n in names):
            raise bad("scenarios must be a non-empty list of two-axis scenario names")
        if len(set(names)) != len(names):
            raise bad(f"scenarios lists one twice: {', '.join(names)}")
        for name in names:
            if not _is_two_axis(name):
                raise bad(f"scenarios: {name!r} is a one-axis scenario; a two-axis plan sums "
                          "over two-axis scenarios (give a one-axis one as 'scenario')")
        try:
            exposure = _seconds(info["exposure"], "exposure")
            duration = info.get("duration")
            if duration is not None:
                _seconds(duration, "duration")
            objective = StabilizationObjective(exposure, float(info["drift_weight"]),
                                               tuple(names))
        except ValueError as exc:
            raise bad(str(exc)) from None
        limits = {k: float(info[k]) for k in ("max_rms_voltage", "max_control_variation",
                                              *MARGIN_KEYS) if k in info}
        for key, value in limits.items():
            if not (math.isfinite(value) and value > 0):
                raise bad(f"{key} must be > 0; got {value}")
        for name in info.get("validation_scenarios", ()):
            if not _is_two_axis(name):
                raise bad(f"validation_scenarios: {name!r} is a one-axis scenario; a two-axis "
                          "plan validates on two-axis scenarios")
        plan = cls(family=family, scenario=names[0], check_scenario=None, duration=duration,
                   objective=objective, trials=_trials(info, trials),
                   seed=int(info["seed"] if seed is None else seed),
                   fixed={"projection": info["projection"],
                          "boundary_layer": info["boundary_layer"]},
                   validation=tuple(info.get("validation_scenarios", dict.fromkeys(
                       [*names, *family_scenarios(family)]))),
                   scenarios=tuple(names), **limits)
        plan.check_exposure()
        return plan

    def check_exposure(self) -> None:
        """ConfigError if the exposure is shorter than two logged samples or longer than a
        scenario's measured record (:func:`eots.analysis.jitter.check_exposures`, as
        ``eots run --exposure`` checks it)."""
        from eots.analysis.gimbal_metrics import measured_record_s
        from eots.analysis.jitter import check_exposures

        for name in self.scenarios:
            scenario = self.scenario_for(None, name)
            sample = max(scenario.solver.step, scenario.solver.log_period)
            try:
                check_exposures([self.objective.exposure], measured_record_s(scenario.duration),
                                sample, field=f"gains family {self.family!r}: [tuning] "
                                              f"exposure on {name!r}")
            except ValueError as exc:
                raise ConfigError(str(exc)) from None

    def scenario_for(self, controller: str | None, scenario_id: str
                     ) -> Scenario | GimbalScenario:
        overrides = {} if self.duration is None else {"duration": self.duration}
        return load_scenario(scenario_id, controller, overrides=overrides)


def _is_two_axis(scenario_id: str) -> bool:
    return is_gimbal_data(read_toml(resolve_preset("scenarios", scenario_id)))


def _trials(info: dict[str, Any], trials: int | None) -> int:
    trials = info["trials"] if trials is None else trials
    if trials < 1:
        raise ValueError(f"trials must be ≥ 1; got {trials}")
    return int(trials)


def _seconds(text: Any, what: str) -> float:
    from eots.units import to_si

    if not isinstance(text, str):
        raise ValueError(f"{what} needs a unit, e.g. \"10 ms\"; got {text!r}")
    return to_si(text, "s", what=what)


def with_gains(scenario: Scenario | GimbalScenario, gains: dict[str, Any]
               ) -> Scenario | GimbalScenario:
    """``scenario`` with ``gains`` as its controller (on both axes of a two-axis one)."""
    if isinstance(scenario, GimbalScenario):
        data = scenario.model_dump()
        data["axes"] = [dict(axis, controller=gains) for axis in data["axes"]]
        return GimbalScenario.model_validate(data)
    return scenario.with_(controller=gains)


def _kind_and_nominal(scenario: Scenario | GimbalScenario):
    """The controller kind of ``scenario`` and the axis its controller believes in (the
    azimuth's on two axes: both are the paper's axis in the presets)."""
    if isinstance(scenario, GimbalScenario):
        return scenario.azimuth.controller.kind, scenario.azimuth.controller_model
    return scenario.controller.kind, scenario.controller_model


@dataclass
class Outcome:
    """The best feasible trial of one controller's study: its gains, objective value,
    the measures of the run the objective scored (``run``) and of the rig check
    (``check``, ``None`` without a rig variant)."""

    family: str
    controller: str
    gains: dict[str, Any]
    value: float
    trial: int
    trials: int
    feasible: int
    diverged: int
    run: dict[str, Any]
    check: dict[str, Any] | None
    study_name: str
    storage: str
    validation: dict[str, dict[str, Any]] = field(default_factory=dict)


def study_name(family: str, controller: str) -> str:
    return f"{family}-{controller}"


class PlanMismatch(ValueError):
    """A stored study was made by another plan; it is neither resumed nor replaced."""


class NoFeasibleTrial(RuntimeError):
    """Every trial of a study diverged or failed the rig check."""


def plan_record(plan: Plan, controller: str) -> dict[str, Any]:
    """What makes two studies the same search (everything but the budget ``trials``)."""
    space = SPACES[_kind_and_nominal(plan.scenario_for(controller, plan.scenario))[0]]
    if plan.two_axis:
        record = {"family": plan.family, "controller": controller,
                  "scenarios": list(plan.scenarios), "duration": plan.duration,
                  "objective": plan.objective.describe(), "seed": plan.seed,
                  "fixed": plan.fixed, "max_rms_voltage": plan.max_rms_voltage,
                  "max_control_variation": plan.max_control_variation,
                  "space": [[p.name, p.low, p.high] for p in space.params]}
        if _margin_checked(plan):  # the plan's margin bounds, recorded with the study
            record |= {k: getattr(plan, k) for k in MARGIN_KEYS}
        return record
    return {"family": plan.family, "controller": controller, "scenario": plan.scenario,
            "check_scenario": plan.check_scenario, "duration": plan.duration,
            "objective": plan.objective.describe(), "seed": plan.seed, "fixed": plan.fixed,
            "rig_max_late_saturation": plan.rig_max_late_saturation,
            "rig_max_late_rms_error": plan.rig_max_late_rms_error,
            "rig_max_late_control_variation": plan.rig_max_late_control_variation,
            "space": [[p.name, p.low, p.high] for p in space.params]}


def check_resumable(plan: Plan, controller: str, storage: optuna.storages.BaseStorage) -> int:
    """Finished trials of the stored study of ``plan`` (0 if none); a study made by
    another plan is a :class:`PlanMismatch` naming what differs."""
    name = study_name(plan.family, controller)
    if name not in {s.study_name for s in storage.get_all_studies()}:
        return 0
    study = optuna.load_study(study_name=name, storage=storage)
    stored = study.user_attrs.get("plan")
    deadline = time.monotonic() + PLAN_WAIT_S
    while stored is None and not study.trials and time.monotonic() < deadline:
        # made a moment ago by another process sharing the storage, which records its plan
        # right after creating it (tune): wait for that rather than call it another plan
        time.sleep(0.1)
        study = optuna.load_study(study_name=name, storage=storage)
        stored = study.user_attrs.get("plan")
    wanted = json.loads(json.dumps(plan_record(plan, controller)))
    if stored != wanted:
        what = ("it records no plan" if stored is None else "differs in " + ", ".join(
            f"{k} ({stored.get(k)!r} stored, {wanted[k]!r} now)" for k in wanted
            if stored.get(k) != wanted[k]))
        raise PlanMismatch(f"study {name!r} in the storage was made by another plan: {what}; "
                           "rerun with that plan to resume it, --fresh to replace it, or "
                           "use another --storage")
    return len(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)))


def tune(plan: Plan, controller: str, storage: Path | optuna.storages.BaseStorage,
         on_trial: Callable[[optuna.Study, optuna.trial.FrozenTrial], None] | None = None,
         *, fresh: bool = False) -> Outcome:
    """Run ``plan`` for ``controller`` in ``storage`` (an SQLite path or an Optuna storage).

    A stored study of the same plan is resumed up to ``plan.trials`` finished trials
    (Optuna's ``load_if_exists``; several processes may share it: the budget is counted
    over the study, ``MaxTrialsCallback``); one of another plan is a
    :class:`PlanMismatch`; ``fresh`` replaces it. No feasible trial: :class:`NoFeasibleTrial`.
    """
    if controller not in tunable():
        raise ValueError(f"controller {controller!r} is not tuned (ablations reuse the "
                         f"nftsm gains); tunable: {', '.join(tunable())}")
    scored = plan.scenario_for(controller, plan.scenario)
    rig = plan.scenario_for(controller, plan.check_scenario) if plan.check_scenario else None
    kind, nominal = _kind_and_nominal(scored)
    space = SPACES[kind]
    two_axis = {name: plan.scenario_for(controller, name) for name in plan.scenarios}
    if not isinstance(storage, optuna.storages.BaseStorage):
        storage = open_storage(Path(storage))
    name = study_name(plan.family, controller)
    if fresh and name in {s.study_name for s in storage.get_all_studies()}:
        optuna.delete_study(study_name=name, storage=storage)
    done = check_resumable(plan, controller, storage)
    study = optuna.create_study(storage=storage, study_name=name, direction="minimize",
                                sampler=optuna.samplers.TPESampler(seed=plan.seed),
                                load_if_exists=True)
    if "plan" not in study.user_attrs:  # a new study
        study.set_user_attr("plan", plan_record(plan, controller))
        study.set_user_attr("objective", plan.objective.describe())
        study.set_user_attr("scenario", f"{', '.join(plan.scenarios or (plan.scenario,))} "
                                        f"({plan.duration or 'preset lengths'})")
        study.set_user_attr("check_scenario", plan.check_scenario)
        study.enqueue_trial(space.start)

    def objective(trial: optuna.Trial) -> float:
        gains = space.build(space.suggest(trial), plan.fixed, nominal)
        trial.set_user_attr("gains", gains)
        if plan.two_axis:
            tuned = {name: with_gains(sc, gains) for name, sc in two_axis.items()}
            short = _margin_violations(plan, tuned)
            if short and any(v > 0 for v in short.values()):  # not worth running
                trial.set_user_attr("run", {"diverged": False, "skipped": "margins"})
                # not run: no divergence to report; the run limits count as unmet
                for key, value in (short | {"diverged": 0.0, "rms_voltage": 1.0,
                                            "control_variation": 1.0}).items():
                    trial.set_constraint(key, value)
                return math.inf
            runs = evaluate_all(tuned, plan.objective.exposure)
            trial.set_user_attr("run", runs)
            for key, value in (_azel_violations(plan, runs) | short).items():
                trial.set_constraint(key, value)
            return plan.objective(runs)
        run = evaluate(scored.with_(controller=gains))
        trial.set_user_attr("run", run)
        if rig is None or run["diverged"]:
            check = None
        elif plan.check_scenario == plan.scenario:  # the objective is measured on the rig
            check = run
        else:
            check = evaluate(rig.with_(controller=gains))
        if check is not None:
            trial.set_user_attr("check", check)
        for key, value in _violations(plan, run, check, rig is not None).items():
            trial.set_constraint(key, value)
        return plan.objective(run)

    if done < plan.trials:
        budget = optuna.study.MaxTrialsCallback(plan.trials, states=(TrialState.COMPLETE,))
        study.optimize(objective, n_trials=plan.trials - done,
                       callbacks=[budget, *([on_trial] if on_trial else [])])
    return _outcome(plan, controller, study, storage_url(storage))


def storage_url(storage: optuna.storages.BaseStorage) -> str:
    return getattr(storage, "url", "") or str(storage)


def _violations(plan: Plan, run: dict[str, Any], check: dict[str, Any] | None,
                checked: bool) -> dict[str, float]:
    """Constraint values (feasible iff all ≤ 0)."""
    diverged = bool(run["diverged"]) or (checked and (check is None or bool(check["diverged"])))
    out = {"diverged": 1.0 if diverged else 0.0}
    if checked:
        if check is None or check["diverged"]:
            out |= dict.fromkeys(("rig_late_saturation", "rig_late_rms_error",
                                  "rig_late_control_variation"), 1.0)
        else:
            out["rig_late_saturation"] = (check["late_saturation_fraction"]
                                          - plan.rig_max_late_saturation)
            out["rig_late_rms_error"] = (check["late_rms_error_deg"]
                                         - plan.rig_max_late_rms_error)
            out["rig_late_control_variation"] = (check["late_control_variation_V_per_s"]
                                                 / plan.rig_max_late_control_variation - 1)
    return out


def _margin_checked(plan: Plan) -> bool:
    """Whether the plan bounds a margin (for a law without a linear part at zero
    :func:`_margin_violations` still returns {}: there is none to bound)."""
    return any(getattr(plan, k) is not None for k in MARGIN_KEYS)


def _margin_violations(plan: Plan, scenarios: dict[str, GimbalScenario]) -> dict[str, float]:
    """Relative shortfall of the smallest phase and gain margins over the scenarios and
    both axes (:func:`eots.interop.axis_margins.axis_margins`, the rig model; feasible iff
    ≤ 0); {} where the plan bounds none or the law has no linear part at zero."""
    if not _margin_checked(plan):
        return {}
    from eots.interop.axis_margins import axis_margins

    found = [m for sc in scenarios.values() if sc.rig.mode == "rig"
             for m in (axis_margins(sc, a.name, "rig") for a in sc.axes)
             if m.phase_margin_deg is not None]
    if not found:
        return {}
    out = {}
    if plan.min_phase_margin is not None:
        pm = min(m.phase_margin_deg for m in found)
        out["phase_margin"] = 1 - pm / plan.min_phase_margin
    if plan.min_gain_margin is not None:
        gm = min(math.inf if m.gain_margin_db is None else m.gain_margin_db for m in found)
        out["gain_margin"] = 1 - gm / plan.min_gain_margin
    return out


def _azel_violations(plan: Plan, runs: dict[str, Any]) -> dict[str, float]:
    """A two-axis plan's constraint values (feasible iff all ≤ 0): divergence, and the
    largest RMS voltage and TV(U)/T over the scenarios and axes against their bounds."""
    if runs["diverged"]:
        return {"diverged": 1.0, "rms_voltage": 1.0, "control_variation": 1.0}
    measured = [runs[name] for name in plan.scenarios]
    volts = max(m[f"rms_control_V_{a}"] for m in measured for a in AXES)
    variation = max(m[f"control_variation_V_per_s_{a}"] for m in measured for a in AXES)
    return {"diverged": 0.0, "rms_voltage": volts - plan.max_rms_voltage,
            "control_variation": variation / plan.max_control_variation - 1}


def _outcome(plan: Plan, controller: str, study: optuna.Study, url: str) -> Outcome:
    trials = study.get_trials(deepcopy=False)
    feasible = [t for t in trials if t.value is not None and math.isfinite(t.value)
                and all(v <= 0 for v in t.constraints.values())]
    if not feasible:
        raise NoFeasibleTrial(f"{study.study_name}: no feasible trial among {len(trials)}; "
                              "widen the budget or check the plan")
    best = min(feasible, key=lambda t: t.value)
    return Outcome(family=plan.family, controller=controller, gains=best.user_attrs["gains"],
                   value=float(best.value), trial=best.number, trials=len(trials),
                   feasible=len(feasible),
                   diverged=sum(t.constraints.get("diverged", 0) > 0 for t in trials),
                   run=best.user_attrs["run"], check=best.user_attrs.get("check"),
                   study_name=study.study_name, storage=url)


def family_scenarios(family: str) -> list[str]:
    """The preset scenarios whose gains come from ``family``."""
    root = preset_root() / "scenarios"
    return [name for name in scenario_names()
            if read_toml(root / f"{name}.toml").get("gains") == family]


def validate(plan: Plan, outcome: Outcome) -> dict[str, dict[str, Any]]:
    """Run the tuned gains on the plan's validation scenarios at full length (default:
    every preset scenario whose gains come from the family)."""
    out = {}
    if plan.two_axis:
        for name in plan.validation:
            if plan.duration is None and name in outcome.run:  # the scored run, full length
                run = outcome.run[name]
            else:
                base = load_scenario(name, outcome.controller)
                run = evaluate_all({name: with_gains(base, outcome.gains)},
                                   plan.objective.exposure)[name]
            out[name] = {k: run[k] for k in ("diverged", *MEASURE_NAMES)}
        outcome.validation = out
        return out
    for name in plan.validation:
        base = load_scenario(name, outcome.controller)
        run = evaluate(base.with_(controller=outcome.gains))
        out[name] = {k: run[k] for k in ("diverged", "rms_error_deg", "max_error_deg",
                                         "itae_deg", "rms_control_V",
                                         "control_variation_V_per_s")}
    outcome.validation = out
    return out
