"""The configuration reference, generated from the JSON schema in ``pipeline/schema``.

``python -m pipeline.docs`` writes ``docs/config.md``: one table per config
section (and per nested block), each key with its type, default, allowed range
and description, in the order of the schema files. ``--check`` exits non-zero
when the file on disk differs from what the schema gives, so a test keeps the
page in step with the schema (as PyPSA-Eur generates its configuration page).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from pipeline.config import SECTIONS, load_schema

DOC = Path(__file__).resolve().parents[1] / "docs" / "config.md"

_RANGE = (
    ("minimum", ">= {}"),
    ("exclusiveMinimum", "> {}"),
    ("maximum", "<= {}"),
    ("exclusiveMaximum", "< {}"),
    ("minItems", "at least {} items"),
    ("maxItems", "at most {} items"),
    ("minLength", "at least {} characters"),
    ("pattern", "matching `{}`"),
)


def _type(node: dict[str, Any]) -> str:
    t = node.get("type", "")
    if isinstance(t, list):
        t = " or ".join(t)
    if t == "array" and isinstance(node.get("items"), dict):
        inner = _type(node["items"])
        t = f"list of {inner}" if inner else "list"
    return t or "any"


def _allowed(node: dict[str, Any]) -> str:
    parts = []
    if "enum" in node:
        parts.append("one of " + ", ".join(f"`{v}`" for v in node["enum"]))
    parts += [fmt.format(node[k]) for k, fmt in _RANGE if k in node]
    items = node.get("items")
    if isinstance(items, dict):
        inner = _allowed(items)
        if inner:
            parts.append(f"each {inner}")
    return "; ".join(parts)


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _default(node: dict[str, Any]) -> str:
    if "default" not in node:
        return "(required)"
    return f"`{json.dumps(node['default'])}`"


def _blocks(name: str, node: dict[str, Any]) -> Iterator[tuple[str, dict[str, Any]]]:
    """Every object block of the schema (depth first), with its dotted key."""
    yield name, node
    for key, sub in node.get("properties", {}).items():
        if sub.get("type") == "object" and "properties" in sub:
            yield from _blocks(f"{name}.{key}", sub)


def render() -> str:
    """The whole reference page as Markdown."""
    schema = load_schema()["properties"]
    out = [
        "# Configuration reference",
        "",
        "Generated from `pipeline/schema/*.yaml` by `python -m pipeline.docs`; do not edit by",
        "hand. Every key of `config.yaml`, its type, default, allowed values and meaning.",
        "Omitted keys take their default; a value outside the allowed range stops the",
        "workflow before any job starts, with a message naming the key.",
        "",
    ]
    for section in SECTIONS:
        if section not in schema:
            continue
        for dotted, block in _blocks(section, schema[section]):
            level = "#" * min(2 + dotted.count("."), 4)
            out += [f"{level} `{dotted}`", ""]
            if block.get("description"):
                out += [_cell(block["description"]), ""]
            leaves = [
                (k, v)
                for k, v in block.get("properties", {}).items()
                if not (v.get("type") == "object" and "properties" in v)
            ]
            if not leaves:
                continue
            out += ["| key | type | default | allowed | description |", "|---|---|---|---|---|"]
            for key, leaf in leaves:
                out.append(
                    f"| `{dotted}.{key}` | {_cell(_type(leaf))} | {_cell(_default(leaf))} "
                    f"| {_cell(_allowed(leaf))} | {_cell(leaf.get('description', ''))} |"
                )
            out.append("")
    return "\n".join(out).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    """Write (or with ``--check`` compare) ``docs/config.md``."""
    ap = argparse.ArgumentParser(prog="python -m pipeline.docs", description=__doc__)
    ap.add_argument("--check", action="store_true", help="fail if docs/config.md is out of date")
    ap.add_argument("--out", type=Path, default=DOC, help="output file (default docs/config.md)")
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        current = args.out.read_text() if args.out.exists() else ""
        if current != text:
            print(f"{args.out} is out of date: run `python -m pipeline.docs`", file=sys.stderr)
            return 1
        return 0
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
