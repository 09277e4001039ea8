"""Loading TOML presets and user files into validated models (DESIGN "config / units").

Axis files carry a unit on every dimensional value (``sigma0 = "473 N*m/deg"``);
pint converts them to SI radians once, here. Presets live in ``eots/presets``:
``axes/<name>.toml``, ``scenarios/<id>.toml``, ``controllers/<family>.toml``.
"""

from __future__ import annotations

import contextlib
import tomllib
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from eots.catalog import names as _names
from eots.catalog import preset_root
from eots.config._base import first_error_line
from eots.config.gimbal_presets import gimbal_scenario_data, is_gimbal_data
from eots.config.plant import Axis
from eots.config.scenario import Scenario
from eots.io.paths import check_regular_file, not_regular


class ConfigError(ValueError):
    """A configuration file or preset that cannot be used, in one line."""


def axis_names() -> list[str]:
    return _names("axes")


def scenario_names() -> list[str]:
    return _names("scenarios")


def gains_families() -> list[str]:
    return _names("controllers")


def read_toml(path: Path | str) -> dict[str, Any]:
    """The TOML document at ``path``; one-line errors for a missing, unreadable or bad file."""
    path = check_regular_file(path, kind="a TOML file", error=ConfigError)
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror or exc})") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not valid TOML (not UTF-8 text)") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML ({' '.join(str(exc).split())})") from None


def validate(model: type[BaseModel], data: dict[str, Any], source: str):
    """Validate ``data`` requiring units on dimensional values; one-line errors."""
    try:
        return model.model_validate(data, context={"require_units": True})
    except ValidationError as exc:
        raise ConfigError(f"{source}: {first_error_line(exc)}") from None


PATH_SEPARATORS = ("/", "\\")
KIND_NAMES = {"axes": "an axis", "scenarios": "a scenario", "controllers": "a gains",
              "gimbal": "a gimbal", "base": "a base-motion"}


def is_path(name_or_path: str | Path) -> bool:
    """A :class:`~pathlib.Path`, or text with a path separator or a ``.toml`` suffix, is a
    file path; any other text is a preset name (docs/decisions.md "Preset names")."""
    if isinstance(name_or_path, Path):
        return True
    text = str(name_or_path)
    return text.endswith(".toml") or any(sep in text for sep in PATH_SEPARATORS)


def resolve_preset(kind: str, name_or_path: str | Path) -> Path:
    """The file of a preset name (one of the listed presets) or of a path given as such."""
    what = KIND_NAMES[kind]
    if is_path(name_or_path):
        path = Path(name_or_path)
        reason = not_regular(path)
        if reason is not None:
            reason += "" if reason == "no such file" else ", not a file"
            raise ConfigError(f"{path}: {reason} (read as a path, not as {what} preset name, "
                              "because it contains a path separator or ends in .toml)")
        return path
    names = _names(kind)
    if name_or_path not in names:
        raise ConfigError(f"unknown {what.split()[1]} preset {str(name_or_path)!r}; valid: "
                          f"{', '.join(names)} (or a path to a TOML file)")
    return preset_root() / kind / f"{name_or_path}.toml"


def axis_data(name_or_path: str | Path) -> dict[str, Any]:
    return read_toml(resolve_preset("axes", name_or_path))


def axis_table(axis: str | dict[str, Any], truth: dict[str, Any]) -> dict[str, Any]:
    """An axis preset name or table, with the true μ, ν of ``truth`` in its friction."""
    table = axis_data(axis) if isinstance(axis, str) else dict(axis)
    if truth:
        table["friction"] = dict(table.get("friction", {})) | truth
    return table


def load_axis(name_or_path: str | Path, *, warn: bool = True) -> Axis:
    """An :class:`Axis` from a preset name or a TOML file; warns when Fs < Fc."""
    path = resolve_preset("axes", name_or_path)
    axis = validate(Axis, read_toml(path), str(path))
    if warn:
        axis.friction.warn_if_no_stribeck_dip(f"axis {axis.name!r}")
    return axis


def __getattr__(name: str):
    if name == "CONTROLLER_IDS":  # every registered controller id (eots.control.registry)
        from eots.control.registry import controller_ids

        return controller_ids()
    raise AttributeError(name)


def gains_data(family: str, controller: str) -> dict[str, Any]:
    """The gains table of ``controller`` in family ``family`` (variants derived: the
    ablations are the nftsm table with its registered changes)."""
    from eots.control.registry import resolve_id

    try:
        kind, change = resolve_id(controller)
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    data = read_toml(resolve_preset("controllers", family))
    if kind.name not in data:
        raise ConfigError(f"gains family {family!r} has no [{kind.name}] table")
    return _merge(dict(data[kind.name]), dict(change))


def family_kinds(family: str) -> tuple[str, ...]:
    """The controller kinds that family ``family`` holds gains for, in its file's order."""
    data = read_toml(resolve_preset("controllers", family))
    return tuple(k for k, v in data.items() if k != "tuning" and isinstance(v, dict))


def scenario_family(name_or_path: str | Path) -> str | None:
    """The gains family a scenario preset names (its ``gains`` key), or None."""
    return read_toml(resolve_preset("scenarios", name_or_path)).get("gains")


def tuning_info(family: str) -> dict[str, Any]:
    """The ``[tuning]`` table of a gains family: objective, budget, seed, how chosen."""
    return dict(read_toml(resolve_preset("controllers", family)).get("tuning", {}))


def scenario_data(name_or_path: str | Path, controller: str | None = None,
                  gains: str | None = None, *, own_gains: bool = False) -> dict[str, Any]:
    """Raw scenario data with the axis and gains presets filled in (``controller``: an
    id; None: the registry's default, :func:`~eots.control.registry.default_id`).

    ``gains`` names a gains family that replaces the scenario's own (``eots list``) or
    a gains-family file; ``own_gains``: a one-axis ``[controller]`` table naming its kind
    comes from elsewhere (an override): the family's table is its base where the family
    has one for that kind, and none is needed where it has not.
    """
    path = resolve_preset("scenarios", name_or_path)
    data = dict(read_toml(path))
    if controller is None:
        from eots.control.registry import default_id

        controller = default_id()
    if is_gimbal_data(data):
        return gimbal_scenario_data(data, path, controller, gains)
    try:
        data["axis"] = axis_table(data.get("axis", "paper-2019"), data.pop("truth", {}))
    except ConfigError as exc:
        raise ConfigError(f"{path}: axis: {exc}") from None
    family = data.pop("gains", None)
    if gains is not None:
        family = gains
        data.pop("controller", None)
    if own_gains:
        data["controller_id"] = controller
        if family is not None and "controller" not in data:
            with contextlib.suppress(ConfigError):  # no table there: the override is all
                data["controller"] = gains_data(family, controller)
    elif "controller" not in data:
        if family is None:
            raise ConfigError(f"{path}: needs 'gains = <family>' or a [controller] table")
        data["controller"] = gains_data(family, controller)
        data["controller_id"] = controller
    data.setdefault("name", path.stem)
    return data


def load_scenario(name_or_path: str | Path, controller: str | None = None, *,
                  gains: str | None = None,
                  overrides: dict[str, Any] | None = None) -> Scenario:
    """A validated :class:`Scenario` from a preset id or file, for ``controller`` (a
    :class:`~eots.config.gimbal_scenario.GimbalScenario` for a two-axis file).

    ``gains`` picks another gains family (e.g. ``"paper"``, the printed law's
    configuration); ``overrides`` is merged table by table (e.g.
    ``{"rig": {"drive_limit": "24 V"}}``).
    """
    overrides = overrides or {}
    # a [controller] override naming its kind may be the whole table (a plugin's gains,
    # with no family table); one without a kind changes the family's table
    own = "kind" in overrides.get("controller", {})
    raw = scenario_data(name_or_path, controller, gains, own_gains=own)
    data = preset_names(_merge(raw, overrides))
    if is_gimbal_data(data):  # two axes (docs/gimbal.md): a GimbalScenario
        from eots.config.gimbal_scenario import GimbalScenario

        return validate(GimbalScenario, data, f"scenario {name_or_path!s}")
    scenario = validate(Scenario, data, f"scenario {name_or_path!s}")
    scenario.axis.friction.warn_if_no_stribeck_dip(f"scenario {scenario.name!r}")
    return scenario


def preset_names(data: dict[str, Any]) -> dict[str, Any]:
    """Scenario data with a preset name in place of a preset's table replaced by that
    table, wherever one is accepted (``axis``, ``nominal``, ``gimbal``, ``base_motion``,
    ``axes[i].axis``), so ``axis = "frictionless"`` in ``--config`` reads as in a file."""
    from eots.config.gimbal import _preset, base_motion_data

    def expanded(field: str, name: str, load) -> dict[str, Any]:
        try:
            return load(name)
        except ConfigError as exc:
            raise ConfigError(f"{field}: {exc}") from None

    data = dict(data)
    for field in ("axis", "nominal"):
        if isinstance(data.get(field), str):
            data[field] = expanded(field, data[field], axis_data)
    if isinstance(data.get("gimbal"), str):
        data["gimbal"] = expanded("gimbal", data["gimbal"], lambda n: _preset("gimbal", n)[1])
    if isinstance(data.get("base_motion"), str):
        data["base_motion"] = expanded("base_motion", data["base_motion"], base_motion_data)
    if isinstance(data.get("axes"), list):
        data["axes"] = [dict(a, axis=expanded(f"axes[{i}].axis", a["axis"], axis_data))
                        if isinstance(a, dict) and isinstance(a.get("axis"), str) else a
                        for i, a in enumerate(data["axes"])]
    return data


def _merge(a: dict[str, Any], b: dict[str, Any]) -> dict[str, Any]:
    """``b`` merged into ``a`` table by table; a table of another ``kind`` (a table base
    motion over sines) replaces the old one instead of mixing their keys; a two-axis
    scenario's ``[[axes]]`` merge by ``name`` (:func:`_merge_axes`)."""
    out = dict(a)
    for k, v in b.items():
        old = out.get(k)
        if k == "axes" and isinstance(v, list) and isinstance(old, list):
            out[k] = _merge_axes(old, v)
            continue
        same = isinstance(v, dict) and isinstance(old, dict) and v.get("kind", old.get("kind")) \
            == old.get("kind")
        out[k] = _merge(old, v) if same else v
    return out


def _merge_axes(old: list[Any], new: list[Any]) -> list[Any]:
    """Each ``[[axes]]`` table of an override merged into the scenario's axis of the same
    ``name``, so that ``--config`` can change one axis's gains or gyro alone; ConfigError
    for an override axis without a known name."""
    where = {a.get("name"): i for i, a in enumerate(old) if isinstance(a, dict)}
    out = list(old)
    for i, axis in enumerate(new):
        name = axis.get("name") if isinstance(axis, dict) else None
        if name not in where:
            raise ConfigError(f"axes[{i}]: an override's axis names the axis it changes; "
                              f"name = {name!r} is not one of "
                              f"{', '.join(repr(n) for n in where)}")
        out[where[name]] = _merge(out[where[name]], axis)
    return out

