"""The session's shared scratch workflow (tests/workflow_utils.shared_workflow): built once
for every pytest-xdist worker, a failed build not retried, a write into it found."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.workflow_utils import check_unchanged, copy_workflow, prune_to_dag, shared_workflow

#: A worker: asks for the shared project ``demo`` under ROOT_DIR, whose build takes 0.5 s
#: and logs one line per build (or fails, when asked to).
WORKER = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    sys.path.insert(0, {root!r})
    from tests.workflow_utils import shared_workflow

    root, fail = Path(sys.argv[1]), sys.argv[2] == "fail"

    def build(work):
        with open(root / "builds.log", "a") as fh:
            fh.write("build\\n")
        time.sleep(0.5)
        if fail:
            raise RuntimeError("the build broke")
        (work / "results").mkdir(parents=True)
        (work / "config.yaml").write_text("{{}}\\n")
        (work / "results" / "table.csv").write_text("a\\n1\\n")

    try:
        work = shared_workflow(root, "demo", build)
    except BaseException as exc:
        print("error:", exc)
        sys.exit(1)
    print("ok", (work / "results" / "table.csv").read_text().split()[1])
    """
)


def _workers(tmp_path: Path, mode: str) -> list[subprocess.CompletedProcess]:
    script = tmp_path / "worker.py"
    script.write_text(WORKER.format(root=str(ROOT)))
    procs = [
        subprocess.Popen(
            [sys.executable, str(script), str(tmp_path), mode],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        for _ in range(2)
    ]
    return [(p.wait(timeout=60), p.stdout.read()) for p in procs]


def test_two_workers_build_the_shared_project_once_and_all_read_it(tmp_path):
    results = _workers(tmp_path, "ok")
    assert [r for r, _ in results] == [0, 0], results
    assert all(out.strip() == "ok 1" for _, out in results), results
    assert (tmp_path / "builds.log").read_text() == "build\n"
    check_unchanged(tmp_path / "demo")


def test_a_failed_build_is_not_tried_again_and_each_worker_names_it(tmp_path):
    results = _workers(tmp_path, "fail")
    assert [r for r, _ in results] == [1, 1], results
    assert all("the build broke" in out for _, out in results), results
    assert (tmp_path / "builds.log").read_text() == "build\n"


def test_a_write_into_the_shared_project_is_found_and_a_copy_may_change(tmp_path):
    def build(work: Path) -> None:
        (work / "results").mkdir(parents=True)
        (work / "config.yaml").write_text("{}\n")
        (work / "results" / "table.csv").write_text("a\n1\n")

    work = shared_workflow(tmp_path, "demo", build)
    mine = copy_workflow(work, tmp_path / "copy" / "demo")
    (mine / "results" / "table.csv").write_text("a\n2\n")
    check_unchanged(work)
    (work / "results" / "extra.csv").write_text("b\n")
    with pytest.raises(AssertionError, match="results/extra.csv"):
        check_unchanged(work)


def test_prune_keeps_the_outputs_of_the_dag_and_the_logs(tmp_path):
    """A copy given another config loses the files no job of its DAG writes, logs kept."""
    (tmp_path / "Snakefile").write_text(
        textwrap.dedent(
            """
            rule all:
                input: "results/a/table.csv", "results/folder"
            rule a:
                output: "results/a/table.csv"
                log: "results/logs/a.log"
                shell: "echo 1 > {output}"
            rule folder:
                output: directory("results/folder")
                shell: "mkdir -p {output} && touch {output}/x.csv"
            """
        )
    )
    for rel in ("a/table.csv", "folder/x.csv", "b/old.csv", "logs/a.log", "logs/b.log"):
        (tmp_path / "results" / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / "results" / rel).write_text("1\n")
    assert prune_to_dag(tmp_path, "all") == 1
    left = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("results/**/*.*"))
    assert left == [
        "results/a/table.csv",
        "results/folder/x.csv",
        "results/logs/a.log",
        "results/logs/b.log",
    ]
