"""``make mutation``: cosmic-ray on the physics core, one session per module.

Copies the tree (tracked and untracked, not ignored files) to a scratch
directory, where cosmic-ray mutates the sources in place; for each module of
``mutation/targets.toml`` it creates a session, keeps only the operators and the
functions configured there, times the module's tests on the unmutated code and
runs every mutant against them. Prints the score per module (equivalent
mutants listed in ``mutation/equivalent.toml`` left out) and lists the
survivors.

With ``--sample N`` (default: ``sample`` in targets.toml, else all) a seeded random
sample of N mutants per module is run (the rest are marked skipped), so that the
run fits its time budget; the printed interval is the 95 % binomial (Wilson)
interval of the score. Modules run ``--jobs`` at a time, each in its own copy.

Usage: ``python mutation/run.py [--work DIR] [--only MODULE ...] [--jobs 2] [--report-only]``
"""

from __future__ import annotations

import argparse
import ast
import math
import os
import random
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

#: Operators left out (regular expressions on cosmic-ray's names): bit and shift
#: operators the physics does not use, identity comparisons, the less informative
#: arithmetic swaps (each of + - * / keeps its inverse) and the random variable
#: replacers. What stays is the classic sufficient set: arithmetic inverse,
#: relational boundary and negation, constants +-1, removed minus, not, and/or,
#: true/false, break/continue and zero-iteration loops.
EXCLUDE = [
    r"core/ReplaceBinaryOperator_.*_(BitOr|BitAnd|BitXor|LShift|RShift|Mod|Pow|FloorDiv)$",
    r"core/ReplaceBinaryOperator_(BitOr|BitAnd|BitXor|LShift|RShift)_",
    r"core/ReplaceBinaryOperator_(Add|Sub)_(Mul|Div)$",
    r"core/ReplaceBinaryOperator_(Mul|Div)_(Add|Sub)$",
    r"core/ReplaceBinaryOperator_Pow_(Add|Sub|Div)$",
    r"core/ReplaceBinaryOperator_(FloorDiv|Mod)_(Add|Sub|Mul)$",
    r"core/ReplaceComparisonOperator_.*_(Is|IsNot)$",
    r"core/ReplaceComparisonOperator_(Is|IsNot)_",
    r"core/ReplaceComparisonOperator_Lt_(Eq|NotEq|Gt)$",
    r"core/ReplaceComparisonOperator_LtE_(Eq|NotEq|GtE)$",
    r"core/ReplaceComparisonOperator_Gt_(Eq|NotEq|Lt)$",
    r"core/ReplaceComparisonOperator_GtE_(Eq|NotEq|LtE)$",
    r"core/ReplaceComparisonOperator_(Eq|NotEq)_(Lt|LtE|Gt|GtE)$",
    r"core/ReplaceUnaryOperator_.*Invert",
    r"core/ReplaceUnaryOperator_(UAdd|USub)_Not$",
    r"core/ExceptionReplacer",
    r"core/RemoveDecorator",
    r"core/VariableReplacer",
    r"core/VariableInserter",
]


def bin_path(name: str) -> str:
    return str(Path(sys.executable).with_name(name))


def copy_tree(work: Path) -> None:
    files = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split("\n")
    if work.exists():
        shutil.rmtree(work)
    for f in files:
        src = ROOT / f
        if f and src.is_file():
            dst = work / f
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)


def function_lines(path: Path, names: list[str] | None) -> list[tuple[int, int]]:
    """Line ranges of the named functions (all functions and methods when ``names`` is None)."""
    tree = ast.parse(path.read_text())
    out = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            if names is None or node.name in names:
                # decorators excluded: the body only
                out.append((node.body[0].lineno, node.end_lineno))
    missing = set(names or ()) - {n.name for n in ast.walk(tree) if hasattr(n, "name")}
    if missing:
        raise SystemExit(f"{path}: functions not found: {sorted(missing)}")
    return out


def keep_functions(
    db_path: Path, ranges: list[tuple[int, int]], sample: int | None, seed: str
) -> int:
    """Skip the mutants outside ``ranges`` and, with ``sample``, all but a seeded sample."""
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    with use_db(str(db_path), WorkDB.Mode.open) as db:
        # sorted by the mutation itself (job ids are random): the same seed, the same sample
        pending = sorted(
            db.pending_work_items,
            key=lambda it: (
                it.mutations[0].start_pos,
                it.mutations[0].operator_name,
                it.mutations[0].occurrence,
            ),
        )
        inside = [
            it for it in pending if any(a <= it.mutations[0].start_pos[0] <= b for a, b in ranges)
        ]
        keep = inside
        if sample is not None and sample < len(inside):
            keep = random.Random(seed).sample(inside, sample)
        keep_ids = {it.job_id for it in keep}
        skip = [it.job_id for it in pending if it.job_id not in keep_ids]
        db.set_multiple_results(
            skip, WorkResult(output="not in the run", worker_outcome=WorkerOutcome.SKIPPED)
        )
        return len(keep)


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion ``k / n``."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return c - h, c + h


def write_config(path: Path, module: str, command: str, timeout: float) -> None:
    ex = ", ".join(f"'{e}'" for e in EXCLUDE)
    path.write_text(
        "[cosmic-ray]\n"
        f'module-path = "{module}"\n'
        f"timeout = {timeout:.0f}\n"
        "excluded-modules = []\n"
        f"test-command = {command!r}\n"
        "[cosmic-ray.distributor]\n"
        'name = "local"\n'
        "[cosmic-ray.filters.operators-filter]\n"
        f"exclude-operators = [{ex}]\n"
    )


def equivalents() -> dict[str, list[dict]]:
    p = HERE / "equivalent.toml"
    return tomllib.loads(p.read_text()).get("equivalent", {}) if p.exists() else {}


def _source_line(work: Path, module: str, line: int) -> str:
    return (work / module).read_text().splitlines()[line - 1].strip()


def _stem(key: str) -> str:
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in key)


def source_of(key: str, t: dict) -> str:
    """The file a target mutates: ``module`` when given, else the key itself."""
    return t.get("module", key)


def _mutated_line(diff: str) -> str:
    """The mutant's version of the changed line (stripped), from cosmic-ray's diff."""
    for d in diff.splitlines():
        if d.startswith("+") and not d.startswith("+++"):
            return d[1:].strip()
    return ""


def report(work: Path, modules: list[str], targets: dict) -> list[tuple[str, int, int, int]]:
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome

    eq = equivalents()
    rows = []
    for module in modules:
        path = source_of(module, targets[module])
        stem = _stem(module)
        db_path = work / stem / "mutation-sessions" / (stem + ".sqlite")
        if not db_path.exists():
            continue
        with use_db(str(db_path), WorkDB.Mode.open) as db:
            done = db.completed_work_items
            pending = db.num_work_items - db.num_results
        killed, survivors, equivalent = 0, [], 0
        for item, res in done:
            if res.worker_outcome == WorkerOutcome.SKIPPED:
                continue
            m = item.mutations[0]
            if res.test_outcome == TestOutcome.SURVIVED:
                src = _source_line(ROOT, path, m.start_pos[0])
                op = m.operator_name.removeprefix("core/")
                to = _mutated_line(res.diff or "")
                if any(
                    e["operator"] == op
                    and e["line"] == src
                    and e.get("occurrence", m.occurrence) == m.occurrence
                    and "".join(e.get("to", to).split()) == "".join(to.split())
                    for e in eq.get(module, [])
                ):
                    equivalent += 1
                else:
                    survivors.append((m.start_pos[0], op, m.occurrence, src, res.diff or ""))
            else:
                killed += 1
        total = killed + len(survivors)
        rows.append((module, killed, total, equivalent, pending))
        print(f"\n== {module}: {killed}/{total} killed", end="")
        print(
            f" ({100 * killed / max(total, 1):.1f} %), {equivalent} equivalent, {pending} not run"
        )
        for line, op, occ, src, diff in sorted(survivors):
            changed = [
                d for d in diff.splitlines() if d.startswith("+") and not d.startswith("+++")
            ]
            print(f"  survived L{line} {op} #{occ}: {src}")
            for d in changed[:1]:
                print(f"      -> {d[1:].strip()}")
    print("\nmodule                           killed / run     score   95 % interval")
    for module, k, t, _e, p in rows:
        flag = "" if p == 0 else f"  ({p} not run)"
        lo, hi = wilson(k, t)
        print(
            f"{module:32s} {k:6d} / {t:<6d} {100 * k / max(t, 1):6.1f} %"
            f"  [{100 * lo:.0f}, {100 * hi:.0f}] %{flag}"
        )
    return rows


def run_module(work_root: Path, module: str, targets: dict, sample: int | None) -> None:
    """One module's session in its own copy of the tree (cosmic-ray edits files in place)."""
    t = targets[module]
    path = source_of(module, t)
    stem = _stem(module)
    work = work_root / stem
    copy_tree(work)
    sessions = work / "mutation-sessions"
    sessions.mkdir()
    log = (sessions / "log.txt").open("w")
    env = dict(os.environ, PYTHONPATH=str(work))
    cmd = [sys.executable, "mutation/runtests.py"] + (["--no-jit"] if t.get("no_jit") else [])
    command = shlex.join(cmd + list(t["tests"]))
    t0 = time.perf_counter()
    base = subprocess.run(shlex.split(command), cwd=work, env=env, capture_output=True, text=True)
    t_base = time.perf_counter() - t0
    if base.returncode != 0:
        print(base.stdout[-2000:], base.stderr[-2000:])
        raise SystemExit(f"{module}: the tests fail on the unmutated code")
    cfg, db = sessions / f"{stem}.toml", sessions / f"{stem}.sqlite"
    write_config(cfg, path, command, max(120.0, 4 * t_base))

    def run(*c: str) -> None:
        subprocess.run(list(c), cwd=work, env=env, check=True, stdout=log, stderr=log)

    run(bin_path("cosmic-ray"), "init", str(cfg), str(db))
    run(bin_path("cr-filter-operators"), str(db), str(cfg))
    n = keep_functions(
        db,
        function_lines(work / path, t.get("functions")),
        sample if sample is not None else t.get("sample"),
        module,
    )
    print(f"{module}: {n} mutants, tests {t_base:.1f} s on the unmutated code", flush=True)
    run(bin_path("cosmic-ray"), "exec", str(cfg), str(db))
    report(work_root, [module], targets)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "gear-rig-mutation"))
    ap.add_argument("--only", nargs="*", help="modules to run (default: all in targets.toml)")
    ap.add_argument("--sample", type=int, default=None, help="mutants per module (default all)")
    ap.add_argument("--jobs", type=int, default=2, help="modules run at the same time")
    ap.add_argument("--report-only", action="store_true", help="print the scores of a finished run")
    a = ap.parse_args(argv)
    targets = tomllib.loads((HERE / "targets.toml").read_text())["modules"]
    modules = a.only or list(targets)
    work = Path(a.work)
    if not a.report_only:
        from concurrent.futures import ThreadPoolExecutor

        work.mkdir(parents=True, exist_ok=True)
        with ThreadPoolExecutor(max_workers=a.jobs) as pool:
            for f in [pool.submit(run_module, work, m, targets, a.sample) for m in modules]:
                f.result()
    rows = report(work, modules, targets)
    low = [m for m, k, t, _, _ in rows if t and k / t < 0.85]
    return 1 if low else 0


if __name__ == "__main__":
    sys.exit(main())
