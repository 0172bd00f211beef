"""Checks of the ``analysis`` section that the schema cannot express (config parse time).

User gauge records must be given as a pair and must exist before any job starts:
a record that is set but missing, or set without its partner, would otherwise
leave the published values in the summary without a word. The accuracy grade of the
ISO 6336 overlay names the same gears' quality as the grade the tooth deviations are
drawn from (:func:`check_sections`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pipeline.config import ConfigError

_PAIR = ("measured_speed_csv", "measured_reference_csv")


def check_config(section: dict[str, Any]) -> None:
    """Raise :class:`ConfigError` for half a pair of gauge records."""
    g = (section or {}).get("gauges") or {}
    given = {k: g.get(k) for k in _PAIR}
    set_ = [k for k, v in given.items() if v]
    if len(set_) == 1:
        other = next(k for k in _PAIR if k not in set_)
        raise ConfigError(
            f"config key analysis.gauges.{set_[0]} = {given[set_[0]]!r} is set but "
            f"analysis.gauges.{other} is not: the measured K_V needs both records "
            f"(at speed and at the 140 Hz reference); set both, or neither to compare "
            f"with the published values"
        )


def check_files(section: dict[str, Any]) -> None:
    """The configured gauge records must be files (run once by the workflow, before any job)."""
    g = (section or {}).get("gauges") or {}
    for k in _PAIR:
        if not g.get(k):
            continue
        p = Path(g[k])
        if not p.is_file():
            where = "" if p.is_absolute() else f" (relative to {Path.cwd()})"
            what = "is a directory" if p.is_dir() else "does not exist"
            raise ConfigError(f"config key analysis.gauges.{k} = {g[k]!r}: the file {what}{where}")
    if all(g.get(k) for k in _PAIR):
        from report.gauges import MeasuredFileError, check_same_gauges, record_columns

        try:
            check_same_gauges(*((g[k], record_columns(g[k])) for k in _PAIR))
        except MeasuredFileError as err:
            raise ConfigError(
                f"config keys analysis.gauges.{_PAIR[0]} and {_PAIR[1]}: {err}"
            ) from None


def check_sections(config: dict[str, Any]) -> None:
    """Raise :class:`ConfigError` when the ISO 6336 overlay's accuracy grade is not the one
    the tooth deviations are drawn from, unless the config says it differs on purpose.

    ``analysis.iso6336.accuracy_grade`` takes the pitch and profile form deviations of
    ISO 1328-1:1995 (those ISO 6336-1 Method B refers to), ``geometry.deviations.
    accuracy_grade`` the flank tolerance class of ISO 1328-1:2013: two editions, one
    quality of the same gears (for these gears the two editions' single pitch and profile
    form values agree within 3.5 % at every grade, docs/model.md, 2.1). Measured
    deviations (``source: table``) and ideal gears have no grade to compare with.
    """
    iso = ((config.get("analysis") or {}).get("iso6336")) or {}
    dev = ((config.get("geometry") or {}).get("deviations")) or {}
    if dev.get("source") != "iso1328" or iso.get("grade_differs_from_deviations"):
        return
    a, g = iso.get("accuracy_grade"), dev.get("accuracy_grade")
    if a is None or g is None or int(a) == int(g):
        return
    raise ConfigError(
        f"config keys analysis.iso6336.accuracy_grade = {a} and geometry.deviations."
        f"accuracy_grade = {g} differ: both are the accuracy grade of the same test gears "
        "(ISO 1328-1:1995 for the ISO 6336-1 Method B overlay, ISO 1328-1:2013 for the "
        "drawn tooth deviations); set them equal, or set analysis.iso6336."
        "grade_differs_from_deviations: true to compare another grade on purpose"
    )
