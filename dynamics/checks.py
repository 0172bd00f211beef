"""Cross-key checks of the ``dynamics`` config section (run by pipeline.config.validate).

The schema bounds single keys; here the combinations: a ramp that ends where it
starts, an output rate too low to resolve the mesh frequency, a schedule above
the rig's shaft-speed limit (with the tooth count ``modal.teeth``; the runs
check again with the geometry's tooth count and every shaft of the rig), and
mesh tables from outside (``mesh_tables``): read and validated here, before any
job, with the one reader every consumer uses.
"""

from __future__ import annotations

from typing import Any

from pipeline.config import ConfigError

#: Output samples per mesh period at least required (K_V peaks, spectra).
MIN_SAMPLES_PER_PERIOD = 4.0


def _teeth(section: dict[str, Any]) -> int | None:
    modal = section.get("modal") or {}
    return modal.get("teeth")


def _speed(f_Hz: float, key: str, section: dict[str, Any]) -> None:
    teeth = _teeth(section)
    limit = section.get("max_speed_rpm")
    if teeth is None or limit is None:
        return
    rpm = 60.0 * f_Hz / teeth
    if rpm > limit:
        raise ConfigError(
            f"config key dynamics.{key} = {f_Hz:g} Hz turns the test gears at {rpm:.0f} rpm "
            f"({teeth} teeth), above dynamics.max_speed_rpm = {limit:g} rpm; allowed: "
            f"<= {limit * teeth / 60.0:.0f} Hz"
        )


def check_mesh_tables(section: dict[str, Any]) -> None:
    """``mesh_tables``: the files exist and validate; the cases have the tables they need."""
    mt = section.get("mesh_tables") or {}
    ltca, fa = mt.get("ltca"), mt.get("force_approach")
    if ltca is None and fa is None:
        return  # (the table reader is imported only when there are tables)
    from dynamics.meshtable import MeshTableError, load_force_approach, read_ltca_table

    for key, path, reader in (
        ("ltca", ltca, read_ltca_table),
        ("force_approach", fa, load_force_approach),
    ):
        if path is None:
            continue
        try:
            reader(path)
        except MeshTableError as err:
            raise ConfigError(f"config key dynamics.mesh_tables.{key} = {path!r}: {err}") from None
    if ltca is not None and fa is None:
        models = list(section.get("cases") or []) + [section.get("mesh_model")]
        if "nonlinear" in models:
            raise ConfigError(
                "config key dynamics.mesh_tables.force_approach = None with mesh_tables.ltca "
                f"= {ltca!r}: the nonlinear mesh model (in dynamics.cases {section.get('cases')} "
                f"or dynamics.mesh_model = {section.get('mesh_model')!r}) needs a force-approach "
                "table; give one or drop nonlinear (allowed cases: linear, paper)"
            )


def check_config(section: dict[str, Any]) -> None:
    """Raise :class:`ConfigError` naming the key, value and allowed range."""
    check_mesh_tables(section)
    sv = section.get("survey")
    if sv:
        f0 = sv.get("mesh_frequency_start_Hz")
        f1 = sv.get("mesh_frequency_end_Hz")
        T = sv.get("ramp_duration_s")
        if T is not None and not T > 0:
            raise ConfigError(f"config key dynamics.survey.ramp_duration_s = {T!r}: must be > 0 s")
        if f0 is not None and f1 is not None:
            if f0 == f1:
                raise ConfigError(
                    f"config key dynamics.survey.mesh_frequency_end_Hz = {f1!r} equals the start "
                    "frequency: a survey needs a ramp (use dynamics.steady for constant speed)"
                )
            for key, f in (("mesh_frequency_start_Hz", f0), ("mesh_frequency_end_Hz", f1)):
                if not f > 0:
                    raise ConfigError(f"config key dynamics.survey.{key} = {f!r}: must be > 0 Hz")
                _speed(f, f"survey.{key}", section)
            fs = sv.get("sample_rate_Hz")
            if fs is not None and fs < MIN_SAMPLES_PER_PERIOD * max(f0, f1):
                raise ConfigError(
                    f"config key dynamics.survey.sample_rate_Hz = {fs:g} is too low for mesh "
                    f"frequencies up to {max(f0, f1):g} Hz: must be >= "
                    f"{MIN_SAMPLES_PER_PERIOD * max(f0, f1):g} Hz"
                )
    sd = section.get("steady")
    if sd:
        fs = sd.get("sample_rate_Hz")
        for f in sd.get("mesh_frequencies_Hz") or []:
            if not f > 0:
                raise ConfigError(f"config key dynamics.steady.mesh_frequencies_Hz has {f!r}: > 0")
            _speed(f, "steady.mesh_frequencies_Hz", section)
            if fs is not None and fs < MIN_SAMPLES_PER_PERIOD * f:
                raise ConfigError(
                    f"config key dynamics.steady.sample_rate_Hz = {fs:g} is too low for "
                    f"{f:g} Hz: must be >= {MIN_SAMPLES_PER_PERIOD * f:g} Hz"
                )
        rec = sd.get("record_s")
        if rec is not None and not rec > 0:
            raise ConfigError(f"config key dynamics.steady.record_s = {rec!r}: must be > 0 s")


def check_files(section: dict[str, Any]) -> None:
    """The rig file named by ``dynamics.rig_file`` must load (run once by the workflow)."""
    from dynamics.rig import RigError, load_rig

    path = section.get("rig_file")
    if path is None:
        return
    try:
        load_rig(path)
    except RigError as err:
        raise ConfigError(f"config key dynamics.rig_file = {path!r}: {err}") from None
