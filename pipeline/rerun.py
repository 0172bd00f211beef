"""What reruns when a config key or a source module changes, from the rules' declarations.

``python -m pipeline.rerun`` writes docs/rerun.md: for every leaf key of the schema and
every project module, the rules that read it (their ``params:`` providers and
``dag_key`` records, or their ``code`` inputs, see pipeline/params.py) and the rules
downstream of those, which Snakemake reruns because their inputs change.
tests/test_rerun_matrix.py checks the same sets against real dry runs.
"""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

from pipeline import params

DOC = Path("docs/rerun.md")


@dataclass
class Plan:
    """A parsed workflow and its DAG: readers of each key/module, jobs to run."""

    key_readers: dict[str, set[str]] = field(default_factory=dict)
    code_readers: dict[str, set[str]] = field(default_factory=dict)
    #: rule -> rules with a job depending on one of its jobs (directly)
    downstream_of: dict[str, set[str]] = field(default_factory=dict)
    #: rules that have jobs in the DAG
    in_dag: set[str] = field(default_factory=set)
    #: rules with at least one job to run
    needrun: set[str] = field(default_factory=set)
    #: rule -> rules with a job downstream of one of its jobs that run (dry runs)
    needrun_downstream: dict[str, set[str]] = field(default_factory=dict)

    def readers(self, item: str) -> set[str]:
        """Rules that read a config leaf key or a source file (``pkg/mod.py``)."""
        if item.endswith(".py"):
            return set(self.code_readers.get(item, ()))
        return set(self.key_readers.get(item, ()))

    def downstream(self, rules: Iterable[str]) -> set[str]:
        """``rules`` that have jobs, and every rule downstream of them (but ``all``)."""
        todo = [r for r in rules if r in self.in_dag]
        seen: set[str] = set()
        while todo:
            r = todo.pop()
            if r not in seen:
                seen.add(r)
                todo.extend(self.downstream_of.get(r, ()))
        return seen - {"all"}

    def expected(self, item: str) -> set[str]:
        """Rules a dry run after a change of ``item`` must schedule: every reader that has
        jobs, and the rules downstream of the readers' jobs that run (a new torque's FE
        jobs rerun what uses that torque's tables, not what uses the others')."""
        readers = self.readers(item) & self.in_dag
        out = set(readers)
        for r in readers:
            out |= self.needrun_downstream.get(r, set())
        return out - {"all"}


def _covers(declared: str, leaf: str) -> bool:
    return leaf == declared or leaf.startswith(declared + ".")


def plan(workdir: str | Path = ".", targets: Iterable[str] = ()) -> Plan:
    """Parse the workflow in ``workdir`` and build its DAG (nothing runs)."""
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import (
        DAGSettings,
        OutputSettings,
        Quietness,
        ResourceSettings,
    )

    workdir = Path(workdir).resolve()
    params.DAG_KEYS.clear()  # recorded afresh by this parse
    out = Plan()
    with SnakemakeApi(OutputSettings(quiet={Quietness.ALL})) as api:
        wf_api = api.workflow(
            resource_settings=ResourceSettings(cores=1),
            snakefile=workdir / "Snakefile",
            workdir=workdir,
        )
        wf_api.dag(DAGSettings(targets=set(targets)))
        wf = wf_api._workflow
        leaves = params.leaf_keys()
        for rule in wf.rules:
            keys: set[str] = set()
            for value in rule.params:
                if isinstance(value, params.Provider | params.Value):
                    keys.update(value.keys)
            for leaf in leaves:
                if any(_covers(k, leaf) for k in keys):
                    out.key_readers.setdefault(leaf, set()).add(rule.name)
            code = getattr(rule.input, "code", []) if "code" in rule.input.keys() else []
            for f in code:
                out.code_readers.setdefault(str(f), set()).add(rule.name)
        for key, rules in params.DAG_KEYS.items():
            for leaf in leaves:
                if _covers(key, leaf):
                    out.key_readers.setdefault(leaf, set()).update(rules)
        # a dry run's DAG: which jobs would run, and which depend on which
        wf._prepare_dag(forceall=False, ignore_incomplete=False, lock_warn_only=True, nolock=True)
        wf._build_dag()
        dag = wf.dag
        for job in dag.jobs:
            out.in_dag.add(job.rule.name)
            for dep in dag.depending[job]:
                out.downstream_of.setdefault(job.rule.name, set()).add(dep.rule.name)
        needrun = list(dag.needrun_jobs())
        out.needrun = {job.rule.name for job in needrun}
        for job in needrun:
            seen, todo = set(), list(dag.depending[job])
            while todo:
                j = todo.pop()
                if j not in seen:
                    seen.add(j)
                    todo.extend(dag.depending[j])
            rules = out.needrun_downstream.setdefault(job.rule.name, set())
            rules.update(j.rule.name for j in seen)
    return out


def source_modules(root: Path = params.ROOT) -> list[str]:
    """Project modules (tracked ``*.py`` of the stage packages), relative paths."""
    files = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "*.py"],
        cwd=root,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return sorted(f for f in files if f.split("/")[0] in params.PACKAGES and "/" in f)


def table(p: Plan, modules: Iterable[str]) -> str:
    """docs/rerun.md: what reruns when you change each config key or module."""

    def cell(rules: set[str]) -> str:
        return ", ".join(f"`{r}`" for r in sorted(rules)) or "nothing"

    lines = [
        "# What reruns when you change X",
        "",
        "Generated by `python -m pipeline.rerun` from the rules' declarations (each",
        "command's `PARAMS` and the rules' `dag_key` records; see pipeline/params.py) and",
        "the default config's DAG; do not edit by hand. *Reads it*: the rules whose",
        "commands get the value (or whose jobs or inputs it shapes); *reruns*: those and",
        "every rule downstream of them (their inputs change). tests/test_rerun_matrix.py",
        "checks these sets against dry runs.",
        "",
        "## Config keys",
        "",
        "| key | reads it | reruns |",
        "|---|---|---|",
    ]
    for key in params.leaf_keys():
        readers = p.readers(key)
        lines.append(f"| `{key}` | {cell(readers)} | {cell(p.downstream(readers))} |")
    lines += ["", "## Source modules", "", "| module | imported by | reruns |", "|---|---|---|"]
    for mod in modules:
        readers = p.readers(mod)
        lines.append(f"| `{mod}` | {cell(readers)} | {cell(p.downstream(readers))} |")
    return "\n".join(lines) + "\n"


def render(root: Path = params.ROOT) -> str:
    """The text of docs/rerun.md for the project at ``root`` (its config.yaml)."""
    return table(plan(root), source_modules(root))


def main(argv: list[str] | None = None) -> int:
    """Write docs/rerun.md (``--check``: exit 1 if it is not up to date)."""
    argv = sys.argv[1:] if argv is None else argv
    text = render()
    path = params.ROOT / DOC
    if "--check" in argv:
        same = path.is_file() and path.read_text() == text
        print(f"{DOC} is {'up to date' if same else 'stale: run python -m pipeline.rerun'}")
        return 0 if same else 1
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    print(f"wrote {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
