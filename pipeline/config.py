"""Validation of ``config.yaml`` against the project's JSON schema.

The schema lives in ``pipeline/schema/``, one YAML file per top-level config
section (``geometry.yaml``, ``fem.yaml``, ...), each a JSON Schema (draft 2020-12)
with a ``description`` and a ``default`` for every key. :func:`validate` fills the
defaults in place and raises :class:`ConfigError` naming the offending key, its
value and what is allowed, before any rule runs.

Stages may add cross-key checks (for example a tip relief larger than the tooth
allows) by exposing ``check_config(section: dict) -> None`` in
``<stage>/checks.py``; they raise :class:`ConfigError` too.
"""

from __future__ import annotations

import copy
import functools
import importlib
import math
from pathlib import Path
from typing import Any

import jsonschema
import yaml

SCHEMA_DIR = Path(__file__).parent / "schema"
#: Order in which sections are checked (and stage checks are run).
SECTIONS = ("geometry", "fem", "dynamics", "analysis", "report", "sweeps")
#: Sections whose checks live in another stage's package (default ``<section>.checks``).
_CHECKS = {"analysis": "report.analysis_checks"}


class ConfigError(ValueError):
    """A config value is outside what the schema or a stage allows."""


def load_schema() -> dict[str, Any]:
    """Assemble the whole-config schema from the per-section files (a fresh copy)."""
    return copy.deepcopy(_schema())


@functools.cache
def _schema() -> dict[str, Any]:
    properties = {}
    for path in sorted(SCHEMA_DIR.glob("*.yaml")):
        properties[path.stem] = yaml.safe_load(path.read_text())
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "gear test-rig workflow configuration",
        "type": "object",
        "additionalProperties": False,
        "properties": properties,
        "default": {},
    }


def _with_defaults(validator_class: type) -> type:
    """Extend a jsonschema validator so that it fills ``default`` values in place."""
    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for name, sub in properties.items():
                if "default" in sub and name not in instance:
                    instance[name] = copy.deepcopy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


_Validator = _with_defaults(jsonschema.Draft202012Validator)


def _key(path) -> str:
    return ".".join(str(p) for p in path) or "<config>"


def _describe(error: jsonschema.ValidationError) -> str:
    """One human sentence: key, value, what is allowed, what the key means."""
    schema = error.schema if isinstance(error.schema, dict) else {}
    key = _key(error.absolute_path)
    value = error.instance
    allowed = {
        "minimum": lambda v: f">= {v}",
        "exclusiveMinimum": lambda v: f"> {v}",
        "maximum": lambda v: f"<= {v}",
        "exclusiveMaximum": lambda v: f"< {v}",
        "enum": lambda v: "one of " + ", ".join(repr(x) for x in v),
        "type": lambda v: f"of type {v}",
        "minItems": lambda v: f"a list of at least {v} items",
        "maxItems": lambda v: f"a list of at most {v} items",
        "pattern": lambda v: f"matching {v!r}",
    }
    if error.validator == "additionalProperties":
        known = sorted(schema.get("properties", {}))
        extra = sorted(set(value) - set(known)) if isinstance(value, dict) else []
        names = ", ".join(f"{key}.{e}" if key != "<config>" else e for e in extra)
        return f"unknown config key {names}: allowed keys here are {', '.join(known)}"
    if error.validator == "required":
        return f"{key}: {error.message}"
    rule = allowed.get(error.validator)
    what = rule(error.validator_value) if rule else error.message
    text = f"config key {key} = {value!r} is not allowed: must be {what}"
    desc = schema.get("description")
    if desc:
        text += f" ({desc})"
    return text


def _non_finite(node: Any, path: tuple = ()):
    """NaN and infinity pass JSON-schema ranges (every comparison is false): catch them here."""
    if isinstance(node, float) and not math.isfinite(node):
        yield _key(path), node
    elif isinstance(node, dict):
        for k, v in node.items():
            yield from _non_finite(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _non_finite(v, (*path, i))


def validate(config: dict[str, Any], run_stage_checks: bool = True) -> dict[str, Any]:
    """Fill defaults into ``config`` in place and check it; return it.

    Raises
    ------
    ConfigError
        On the first offending key (all schema errors are listed in the message).
    """
    bad = list(_non_finite(config))
    if bad:
        raise ConfigError(
            "invalid config:\n  "
            + "\n  ".join(
                f"config key {k} = {v!r} is not allowed: must be a finite number" for k, v in bad
            )
        )
    errors = sorted(_Validator(_schema()).iter_errors(config), key=lambda e: list(e.absolute_path))
    if errors:
        raise ConfigError("invalid config:\n  " + "\n  ".join(_describe(e) for e in errors))
    if run_stage_checks:
        for section in SECTIONS:
            module = _CHECKS.get(section, f"{section}.checks")
            try:
                checks = importlib.import_module(module)
            except ModuleNotFoundError as exc:
                if exc.name in (module.split(".")[0], module):
                    continue
                raise
            checks.check_config(config.get(section, {}))
    return config


def load(path: str | Path, run_stage_checks: bool = True) -> dict[str, Any]:
    """Read a YAML config file, fill defaults and validate it."""
    data = yaml.safe_load(Path(path).read_text()) or {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: the top level must be a mapping of sections")
    return validate(data, run_stage_checks)


def section_defaults(section: str) -> dict[str, Any]:
    """The defaults of one section, as a stage run without a config would use."""
    cfg: dict[str, Any] = {section: {}}
    validate(cfg, run_stage_checks=False)
    return cfg[section]
