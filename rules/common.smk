# Helpers shared by every rules/<stage>.smk (included first by the Snakefile).
#
# Config values reach a rule only through these providers, built from the declaration
# of the command the rule runs (PARAMS in that command's module, see pipeline/params.py):
#   params: p=cfg_params("fem.cli:condense", "fem")   the JSON of exactly its fem keys
#   input:  code=code("fem.cli:condense")              the modules its command imports
# A config value that shapes the DAG (job lists, input files) is read with dag_key(),
# which records the rules whose jobs or inputs it changes. tests/test_rerun_matrix.py
# checks all three against a dry run for every schema key and source module.
#
# Every path in a shell command is quoted ({PY:q}, {input.x:q}, ...): the project may
# live in a folder whose name has spaces.

import shlex
import sys

from formats import gauges as gauges_file
from formats import labels as _labels
from formats import ltca as ltca_file
from formats import steady as steady_file
from pipeline import params as _params

PY = sys.executable
RESULTS = "results"
#: Final outputs; each rules/<stage>.smk appends its own.
ALL_TARGETS = []


def cfg_params(cid, section, adjust=None, **override):
    """``params:`` entry: the ``section`` keys command ``cid`` declares, as JSON.

    ``override``: section-relative keys (``steady.rtol`` spelled ``steady__rtol``) the rule
    sets itself, ``key=lambda wc: value`` (per job) or ``key=cfg_key("analysis.x")``
    (another key); the config's own value of them is then not passed. ``adjust(wc, data)``
    changes passed values per job (the keys stay rerun triggers).
    """
    over = {k.replace("__", "."): f for k, f in override.items()}
    return _params.Provider(config, cid, section, over, adjust)


def cfg_key(key):
    """An override value taken from another config key (changing that key reruns the rule)."""
    return _params.Key(key)


def cfg_value(cid, key):
    """``params:`` entry: one config value that command ``cid`` declares (a plain argument)."""
    return _params.Value(config, cid, key)


def code(cid):
    """``input:`` entry: the project modules command ``cid`` imports (a code change reruns it)."""
    return list(_params.code(cid))


def dag_key(key, *rules):
    """A config value that shapes the jobs or input lists of ``rules`` (recorded for the tests)."""
    return _params.dag_key(config, key, *rules)


def num(x):
    """File-name label of a number: 0.05 -> '0.05', 150.0 -> '150', 6533.3 -> '6533.3'."""
    return _labels.number(x)


def optional(flag, paths):
    """``flag path...`` (shell-quoted) when there are paths, else nothing."""
    paths = list(paths)
    return " ".join([flag] + [shlex.quote(str(p)) for p in paths]) if paths else ""


def labelled(labels, paths):
    """``label=path`` arguments, shell-quoted."""
    return " ".join(shlex.quote(f"{lab}={p}") for lab, p in zip(labels, paths))
