# The helpers of every rules/<stage>.smk (included first by the Snakefile): the config
# providers, then one section per stage with the paths, the values read from the config
# and the input, params and resources functions of that stage's rules, and at the end the
# final outputs (ALL_TARGETS). The stage files hold only their rules.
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

import functools
import json
import os
import re
import shlex
import sys

from formats import gauges as gauges_file
from formats import labels as _labels
from formats import ltca as ltca_file
from formats import steady as steady_file
from formats import turn_law as turn_file
from pipeline import params as _params
from pipeline.config import ConfigError
from sweeps import design as sweeps_design
from sweeps import unknowns as unknowns_design

# ==================================================================== config providers, shell
PY = sys.executable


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


def cfg_values(cid):
    """``params:`` entry: every config key command ``cid`` declares, as one JSON mapping."""
    return _params.Values(config, cid)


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


#: the folder of every output and log (workflow.results_dir: a second config such as
#: configs/paper.yaml writes its own folder); every rule changes with it
RESULTS = dag_key("workflow.results_dir")

# the published values (report.published_file): every rule that reads them takes this path
PUBLISHED_FILE = dag_key(
    "report.published_file",
    "report_summary",
    "dynamics_modal",
    "dynamics_case_comparison",
    "dynamics_kv_figure",
    "report_reproduction",
    "analysis_band_figure",
)


# ==================================================================== geometry
# rules/geometry.smk: geometry_build writes the pair, geometry_figure its figure.

GEOM = f"{RESULTS}/geometry"
GEOMETRY_OUTPUTS = {
    "pair": f"{GEOM}/pair.json",
    "profile_a": f"{GEOM}/profile_a.csv",
    "profile_b": f"{GEOM}/profile_b.csv",
    "unloaded_te": f"{GEOM}/unloaded_te.csv",
    "tooth_a": f"{GEOM}/tooth_a.wkt",
    "tooth_b": f"{GEOM}/tooth_b.wkt",
    "sector_a": f"{GEOM}/sector_a.wkt",
    "sector_b": f"{GEOM}/sector_b.wkt",
}
#: pair.json: tooth counts and backlash for every later stage
PAIR_JSON = GEOMETRY_OUTPUTS["pair"]
GEOMETRY_TARGETS = list(GEOMETRY_OUTPUTS.values()) + [f"{GEOM}/tooth_pair.png"]


# ==================================================================== tooth deviations
# rules/geometry.smk geometry_deviations writes the deviations of both gears per deviation
# set and realization; rules/fem.smk fem_turn the loaded mesh table over the hunting
# period from them (docs/model.md, sections 2.1 and 3.7). A deviation set ({devset}) is
# grade{G} (a draw within ISO 1328-1 class G, realizations 1..n) or measured (the tables
# of geometry.deviations.table, realization 1 only). With source none nothing is built.

DEV_DIR = f"{GEOM}/deviations"
#: the configured kind of deviations: "none", "iso1328" or "table"
DEV_RULES = ("geometry_deviations", "geometry_deviations_rest", "fem_turn", "fem_turn_rest")
DEV_SOURCE = dag_key("geometry.deviations.source", *DEV_RULES)
#: the configured ISO 1328-1 class (None unless DEV_SOURCE is iso1328)
DEV_GRADE = (
    int(dag_key("geometry.deviations.accuracy_grade", *DEV_RULES))
    if DEV_SOURCE == "iso1328"
    else None
)
#: DEV_REALIZATIONS: realizations of the configured deviations (0 with none, 1 for a
#: measured table); DEV_SET: the configured deviation set (grade{G}, measured or None)
if DEV_SOURCE == "iso1328":
    DEV_REALIZATIONS = int(config["geometry"]["deviations"]["realizations"])
    DEV_SET = f"grade{DEV_GRADE}"
else:
    DEV_REALIZATIONS = 1 if DEV_SOURCE == "table" else 0
    DEV_SET = "measured" if DEV_SOURCE == "table" else None
#: the measured tables named in the config (inputs of the measured set's job)
DEV_TABLES = [
    p
    for p in (
        dag_key(f"geometry.deviations.table.gear_{g}_csv", "geometry_deviations")
        for g in ("a", "b")
    )
    if p
]
DEV_TORQUE = num(dag_key("fem.nominal_torque_Nm", "fem_turn", "fem_turn_rest"))
#: The realizations of a set are built in two batches, each one job per stage (one process
#: pays the start-up, the model load and the set-up of the phases once): the first
#: min(realizations, dynamics.band.neighbour_realizations) of every set (all that the
#: neighbouring grades use), and the default set's others. A new realization count reruns
#: the default set's second batch only (or the first batches too when it is below
#: neighbour_realizations).
_NEIGHBOUR_R = int(config["dynamics"]["band"]["neighbour_realizations"])
if DEV_SET and DEV_REALIZATIONS > _NEIGHBOUR_R:
    # it bounds the first batch only when there are more realizations
    dag_key(
        "dynamics.band.neighbour_realizations",
        "geometry_deviations",
        "geometry_deviations_rest",
        "fem_turn",
        "fem_turn_rest",
        "dynamics_turn_steady",
        "dynamics_turn_steady_rest",
    )
DEV_FIRST = min(DEV_REALIZATIONS, _NEIGHBOUR_R) if DEV_SET else 0
#: the batches a new realization count changes: the second, and the first while it holds
#: them all
DEV_COUNTED = tuple(
    r for r in DEV_RULES if r.endswith("_rest") or DEV_REALIZATIONS <= _NEIGHBOUR_R
)
if DEV_SOURCE == "iso1328":
    dag_key("geometry.deviations.realizations", *DEV_COUNTED)
#: realization numbers of the two batches (the first also stands for a pattern when empty)
DEV_FIRST_KS = list(range(1, max(DEV_FIRST, 1) + 1))
DEV_REST_KS = list(range(DEV_FIRST + 1, DEV_REALIZATIONS + 1))
if DEV_SET:
    # a hunting period too long for memory stops the run here, naming the teeth
    try:
        turn_file.check_size(
            config["geometry"]["gear_a"]["teeth"],
            config["geometry"]["gear_b"]["teeth"],
            config["fem"]["positions_per_period"],
        )
    except ValueError as _err:
        raise SystemExit(f"config.yaml: {_err}")


def deviations_csv(devset, k):
    """The realized deviations of both gears: results/geometry/deviations/{devset}_r{k}.csv."""
    return f"{DEV_DIR}/{devset}_r{int(k)}.csv"


def turn_table(devset, k):
    """The loaded mesh table over the hunting period of realization ``k`` of ``devset`` at
    the nominal torque: results/fem/turn/{devset}/ltca_{T}Nm_r{k}.csv."""
    return f"{RESULTS}/fem/turn/{devset}/ltca_{DEV_TORQUE}Nm_r{int(k)}.csv"


def dev_inputs(wc):
    """The measured tables for the measured set (a grade's draw needs only the pair)."""
    return DEV_TABLES if wc.devset == "measured" else []


DEVIATION_TARGETS = (
    [deviations_csv(DEV_SET, k) for k in range(1, DEV_REALIZATIONS + 1)]
    + [turn_table(DEV_SET, k) for k in range(1, DEV_REALIZATIONS + 1)]
    if DEV_SET
    else []
)


wildcard_constraints:
    devset=r"grade([1-9]|1[01])|measured",
    realization=r"[1-9][0-9]*",


# ==================================================================== FE contact
# rules/fem.smk: condense -> sweep chunks per torque -> gather -> gauges -> summary, plus
# the force-approach law, the tip-relief calibration and the figures.

FEM_PAIR = PAIR_JSON  # (the fem rules' name of it)
FEM_TORQUES = [
    num(t)
    for t in dag_key(
        "fem.torques_Nm", "fem_sweep_chunk", "fem_gather", "fem_gauges", "fem_summary", "fem_figures"
    )
]
FEM_CHUNKS = int(dag_key("fem.position_chunks", "fem_sweep_chunk", "fem_gather"))
# the tip-relief calibration runs only when a target stiffness is set (null = off)
FEM_CALIBRATE = (
    dag_key(
        "fem.calibration.target_k_midrange_MN_per_m",
        "fem_calibrate",
        "fem_calibration_figure",
        "fem_summary",
    )
    is not None
)
FEM_CALIBRATION = [f"{RESULTS}/fem/calibration.json"] if FEM_CALIBRATE else []
FEM_FIGURES = ["fem_meshes", "fem_pressure", "fem_stiffness_te", "fem_load_share", "fem_gauges"]
FEM_TARGETS = [
    f"{RESULTS}/fem/summary.json",
    f"{RESULTS}/fem/force_approach.csv",
    f"{RESULTS}/fem/stiffness_reference.json",
    *FEM_CALIBRATION,
    *([f"{RESULTS}/fem/calibration.png"] if FEM_CALIBRATE else []),
    *expand(f"{RESULTS}/fem/ltca_{{torque}}Nm.csv", torque=FEM_TORQUES),
    *[f"{RESULTS}/fem/figures/{name}.png" for name in FEM_FIGURES],
]


wildcard_constraints:
    torque=r"[0-9]+(\.[0-9]+)?",
    chunk=r"[0-9]+",
    nchunks=r"[0-9]+",


# ==================================================================== dynamics: tables, cases
# rules/dynamics.smk: one survey per case (dynamics.cases, each a mesh model), one steady
# run per steady mesh frequency and case, the harmonic-balance curves, the sensitivity
# surveys, the Poincare runs and the comparison of the cases.

DYN_DIR = f"{RESULTS}/dynamics"
#: stamp of dynamics_warm (the integrator's numba cache is written)
DYN_WARM = f"{DYN_DIR}/numba_warm.json"
#: the mesh laws on the LTCA table (the nonlinear law is F(xi, a), the force-approach table)
DYN_LINEAR_LAWS = ("linear", "paper")
#: the parameters of the sensitivity surveys (analysis.sensitivity.<param>: their values)
SENS_PARAMS = ("mesh_damping_ratio", "te_amplitude_scale", "torque_Nm")


def dyn_table_rules(linear):
    """The rules with a job on a linear-law table (``linear``) or on the force-approach law.

    Computed from the current cases: a config key that changes one of these tables' paths
    reruns exactly them (rules without such a job are not listed).
    """
    uses = (lambda m: m in DYN_LINEAR_LAWS) if linear else (lambda m: m not in DYN_LINEAR_LAWS)
    dyn, analysis = config["dynamics"], config["analysis"]
    cases, model = dyn["cases"], dyn["mesh_model"]
    sens_cfg = analysis["sensitivity"]
    sens = [c for c in sens_cfg["cases"] if c != sens_cfg["mesh_model"]]
    rules = ["analysis_sensitivity_survey", "analysis_poincare_run"]  # both tables
    rules += ["dynamics_periodic"] if linear else []
    rules += ["dynamics_survey"] if any(map(uses, cases)) else []
    rules += ["dynamics_steady"] if uses(model) else []
    rules += ["dynamics_steady_case"] if any(map(uses, cases)) else []
    # the non-own sensitivity cases take the force-approach law too (preload sensitivity)
    rules += ["dynamics_sensitivity_case"] if (not linear and sens) or any(map(uses, sens)) else []
    pc = [c for c in cases if c != analysis["poincare"]["mesh_model"]]
    rules += ["dynamics_poincare_case_run"] if any(map(uses, pc)) else []
    return rules


def dyn_preload(cases, case_of=None, adjust=None):
    """``cfg_params`` arguments passing each job only its own preload.

    The paper law runs under dynamics.paper_preload, the other laws under dynamics.preload
    (dynamics/setup.py, case_preload). The command reads both keys; each job gets its own
    law's value in both (the other is unused there), so a new paper preload reruns the paper
    jobs only. ``cases``: the mesh models of the rule's jobs; ``case_of(wc)``: a job's.
    """
    cases = set(cases)
    if "paper" not in cases:
        return {"adjust": adjust, "paper_preload": cfg_key("dynamics.preload")}
    if cases == {"paper"}:
        return {"adjust": adjust, "preload": cfg_key("dynamics.paper_preload")}

    def one(wc, data):
        if adjust is not None:
            adjust(wc, data)
        if case_of(wc) == "paper":
            data["preload"] = data["paper_preload"]
        else:
            data["paper_preload"] = data["preload"]

    return {"adjust": one}


DYN_LTCA_RULES = dyn_table_rules(True)
DYN_FA_RULES = dyn_table_rules(False)
# dynamics.mesh_tables: tables from outside replace the FE stage's (which then does not run
# for the dynamics); force_approach null with an outside ltca table = no force-approach law.
DYN_OUTSIDE_FA = dag_key("dynamics.mesh_tables.force_approach", *DYN_FA_RULES)
DYN_OUTSIDE_LTCA = dag_key(
    "dynamics.mesh_tables.ltca", *DYN_LTCA_RULES, *(DYN_FA_RULES if not DYN_OUTSIDE_FA else [])
)
if DYN_OUTSIDE_LTCA:
    DYN_LTCA = DYN_OUTSIDE_LTCA
else:
    # the linear laws' FE table is at dynamics.torque_Nm: a new torque runs the FE there
    DYN_TORQUE = dag_key("dynamics.torque_Nm", "fem_sweep_chunk", "fem_gather", *DYN_LTCA_RULES)
    DYN_LTCA = f"{RESULTS}/fem/{ltca_file.name(DYN_TORQUE)}"
#: the force-approach table (none with an outside ltca table and no outside force-approach one)
DYN_FA = (
    DYN_OUTSIDE_FA if DYN_OUTSIDE_LTCA else (DYN_OUTSIDE_FA or f"{RESULTS}/fem/force_approach.csv")
)
DYN_RIG = dag_key(
    "dynamics.rig_file",
    "dynamics_warm",
    "dynamics_survey",
    "dynamics_steady",
    "dynamics_steady_case",
    "dynamics_periodic",
    "dynamics_modal",
    "dynamics_modal_frf",
    "analysis_sensitivity_survey",
    "dynamics_sensitivity_case",
    "analysis_poincare_run",
    "dynamics_poincare_case_run",
    "analysis_kv",
)
DYN_CASES = dag_key(
    "dynamics.cases",
    "dynamics_survey",
    "dynamics_steady_case",
    "dynamics_kv_figure",
    "dynamics_case_comparison",
    "dynamics_poincare_case_run",
    "dynamics_poincare_case_map",
    "analysis_kv",
    "analysis_frf",
    "analysis_waterfall",
    "report_summary",
)
# a case other than dynamics.mesh_model runs at every steady speed (steady_{case}_{f}Hz.json)
DYN_MODEL = dag_key(
    "dynamics.mesh_model", "dynamics_steady", "dynamics_steady_case", "dynamics_case_comparison"
)
# (analysis_gauges and the case comparison read the steady run nearest the endurance speed:
# only a new nearest speed reruns them, so they are not listed)
DYN_STEADY_FREQS = [
    num(f)
    for f in dag_key(
        "dynamics.steady.mesh_frequencies_Hz",
        "dynamics_steady",
        "dynamics_kv_figure",
        "analysis_kv",
        *(["dynamics_steady_case"] if any(c != DYN_MODEL for c in DYN_CASES) else []),
    )
]
#: the steady speed nearest the published endurance speed (6533 Hz mesh frequency)
DYN_ENDURANCE_FREQ = min(DYN_STEADY_FREQS, key=lambda f: abs(float(f) - 6533.3))
# the laws linear in the compression have a harmonic-balance curve (linear always: the
# report's; paper when it is a case)
DYN_PERIODIC_CASES = ["linear"] + [c for c in DYN_CASES if c == "paper"]
DYN_QUASI_STATIC_FREQ = num(
    dag_key("dynamics.quasi_static_Hz", "dynamics_steady_case", "dynamics_case_comparison")
)


wildcard_constraints:
    dyncase=r"linear|nonlinear|paper",
    dynfreq=r"[0-9]+(\.[0-9]+)?",


def dyn_tables(mesh_model):
    """Tables a mesh model needs (linear, paper: the LTCA table at torque_Nm; nonlinear: F(xi,a))."""
    return {"ltca": DYN_LTCA} if mesh_model in DYN_LINEAR_LAWS else {"fa": DYN_FA}


def dyn_table_args(input):
    """``--ltca`` / ``--force-approach`` arguments of the tables in a job's ``input``."""
    args = []
    if "ltca" in input.keys():
        args.append(optional("--ltca", [input.ltca]))
    if "fa" in input.keys():
        args.append(optional("--force-approach", [input.fa]))
    return " ".join(args)


def dyn_steady_json(case, f):
    """A case's steady run at ``f``: the mesh_model's is steady_{f}Hz.json (the report's)."""
    return f"{DYN_DIR}/{steady_file.name(f, None if case == DYN_MODEL else case)}"


def steady_h5(f):
    """The mesh model's steady time history at ``f`` (steady_{f}Hz.h5)."""
    return f"{DYN_DIR}/{steady_file.name(float(f), suffix='.h5')}"


# ==================================================================== dynamics: sensitivity
# One survey per value of each analysis.sensitivity parameter: the dynamics section with
# that parameter set, the sensitivity's ramp. A value equal to the dynamics section's own
# is the same survey for every parameter: it runs once, as baseline_0. The report's
# figures' case (analysis.sensitivity.mesh_model) is analysis_sensitivity_survey
# (sensitivity/kv_*.csv); the other cases of analysis.sensitivity.cases are
# dynamics_sensitivity_case (sensitivity/{case}/kv_*.csv), for the case comparison.

SENS_CASES = (
    list(dag_key("analysis.sensitivity.cases", "dynamics_sensitivity_case", "dynamics_case_comparison"))
    if dag_key("analysis.sensitivity.enabled", "dynamics_sensitivity_case", "dynamics_case_comparison")
    else []
)
SENS_OWN_CASE = dag_key(
    "analysis.sensitivity.mesh_model",
    *(["dynamics_sensitivity_case"] if SENS_CASES else []),
    *(["dynamics_case_comparison"] if SENS_CASES else []),
)
# a new value of a parameter is a new survey of every case (the comparison reads them)
SENS_VALUES = {
    p: dag_key(
        f"analysis.sensitivity.{p}",
        *(["dynamics_sensitivity_case"] if set(SENS_CASES) - {SENS_OWN_CASE} else []),
        *(["dynamics_case_comparison"] if SENS_CASES else []),
    )
    for p in SENS_PARAMS
}
# the parameters with a figure in the report
SENS_REPORT_RULES = ("analysis_sensitivity_survey", "analysis_sensitivity_figure", "report_summary")
SENS_FIGURE_PARAMS = (
    [p for p in SENS_PARAMS if dag_key(f"analysis.sensitivity.{p}", *SENS_REPORT_RULES)]
    if dag_key("analysis.sensitivity.enabled", *SENS_REPORT_RULES)
    else []
)
# a value equal to the dynamics section's own is the baseline survey
SENS_BASELINE = {
    p: dag_key(f"dynamics.{p}", "analysis_sensitivity_survey", "analysis_sensitivity_figure")
    for p in SENS_PARAMS
}


def sens_case_kv(case, param):
    """The K_V tables of a case's surveys over the values of ``param`` (baseline_0 for its own)."""
    base = config["dynamics"][param]
    own = case == SENS_OWN_CASE
    folder = f"{DYN_DIR}/sensitivity" + ("" if own else f"/{case}")
    out = []
    for v in SENS_VALUES[param]:
        if base is not None and float(v) == float(base):
            out.append(f"{folder}/kv_baseline_0.csv")
        else:
            out.append(f"{folder}/kv_{param}_{num(v)}.csv")
    return out


def sens_figure_kv(wc):
    """analysis_sensitivity_figure's inputs: the report case's K_V tables of ``wc.param``."""
    base = SENS_BASELINE[wc.param]
    return [
        f"{DYN_DIR}/sensitivity/kv_baseline_0.csv"
        if base is not None and float(v) == float(base)
        else f"{DYN_DIR}/sensitivity/kv_{wc.param}_{num(v)}.csv"
        for v in config["analysis"]["sensitivity"][wc.param]
    ]


def sens_survey_value(wc, data):
    """analysis_sensitivity_survey: the job's parameter value in its dynamics section."""
    if wc.param != "baseline":
        data[wc.param] = float(wc.value)


def sens_case_value(wc, data):
    """dynamics_sensitivity_case: the job's parameter value in its dynamics section."""
    if wc.sparam != "baseline":
        data[wc.sparam] = float(wc.svalue)


def sens_case_table_args(input):
    """The case's table, and the force-approach law for the other torques (preload sensitivity)."""
    return " ".join(
        [optional("--ltca", [input.ltca]) if "ltca" in input.keys() else ""]
        + [optional("--force-approach", dict.fromkeys(list(input.fa_all)))]
    )


# ==================================================================== dynamics: Poincare runs
# One steady run (dynamics poincare-run) and one map (report poincare) per mesh frequency,
# damping ratio and initial TE: the report's (analysis.poincare.mesh_model) in
# results/analysis/poincare/, every other case of dynamics.cases in .../poincare/{case}/.

POINCARE_DIR = f"{RESULTS}/analysis/poincare"
POINCARE_RULES = ("analysis_poincare_run", "analysis_poincare_map", "report_summary")
POINCARE_CASE_RULES = ("dynamics_poincare_case_run", "dynamics_poincare_case_map")
POINCARE_MODEL = dag_key(
    "analysis.poincare.mesh_model", "analysis_poincare_run", *POINCARE_CASE_RULES
)
POINCARE_CASES = [c for c in DYN_CASES if c != POINCARE_MODEL]
# the grid of maps, the same for the report's case and the others: its keys change the
# jobs of both
POINCARE_GRID_RULES = (*POINCARE_RULES, *POINCARE_CASE_RULES)
POINCARE_FREQS = (
    ["peak"] if dag_key("analysis.poincare.include_peak", *POINCARE_GRID_RULES) else []
) + [num(f) for f in dag_key("analysis.poincare.mesh_frequencies_Hz", *POINCARE_GRID_RULES)]
POINCARE_ZETAS = [
    num(z) for z in dag_key("analysis.poincare.mesh_damping_ratios", *POINCARE_GRID_RULES)
]
POINCARE_X0S = [num(x) for x in dag_key("analysis.poincare.initial_dte_um", *POINCARE_GRID_RULES)]
#: the report's maps, then the other cases'
POINCARE_MAPS = [
    f"{POINCARE_DIR}/poincare_{f}Hz_zeta{z}_x{x}um.png"
    for f in POINCARE_FREQS
    for z in POINCARE_ZETAS
    for x in POINCARE_X0S
]
POINCARE_CASE_MAPS = [
    f"{POINCARE_DIR}/{c}/poincare_{f}Hz_zeta{z}_x{x}um.png"
    for c in POINCARE_CASES
    for f in POINCARE_FREQS
    for z in POINCARE_ZETAS
    for x in POINCARE_X0S
]


def poincare_kv(wc):
    """The automatic peak needs the maps' case's survey K_V table; a fixed frequency nothing."""
    return [f"{DYN_DIR}/kv_{POINCARE_MODEL}.csv"] if wc.freq == "peak" else []


def poincare_case_kv(wc):
    """The automatic peak of another case is that case's survey's K_V peak."""
    return [f"{DYN_DIR}/kv_{wc.dyncase}.csv"] if wc.pfreq == "peak" else []


# ==================================================================== dynamics: case comparison


#: the default summary and the studies' (sensitivity and Poincare sections added), each with
#: its case comparison (the studies' with the cases' sensitivity surveys)
SUMMARY_COMPARISON = {"summary": "case_comparison", "summary_studies": "case_comparison_studies"}


def summary_studies(wc, paths):
    """``paths`` for the studies' summary, nothing for the default one."""
    return paths if wc.summary == "summary_studies" else []


def comparison_inputs(wc):
    """Each case's K_V table, steady runs (endurance, quasi-static) and, for the studies'
    comparison, the cases' sensitivity surveys."""
    d = {
        "kv": [f"{DYN_DIR}/kv_{c}.csv" for c in DYN_CASES],
        "endurance": [dyn_steady_json(c, DYN_ENDURANCE_FREQ) for c in DYN_CASES],
        "quasi": [f"{DYN_DIR}/steady_{c}_{DYN_QUASI_STATIC_FREQ}Hz.json" for c in DYN_CASES],
        "modal": f"{DYN_DIR}/modal.csv",
        "published": PUBLISHED_FILE,
    }
    if wc.comparison != "case_comparison_studies":
        return d
    for c in SENS_CASES:
        for param in SENS_PARAMS:
            if SENS_VALUES[param]:
                d[f"sens_{c}_{param}"] = sens_case_kv(c, param)
    return d


def comparison_sens_args(input):
    """``--sensitivity CASE PARAM VALUE=kv.csv ...`` for each case and parameter."""
    args = []
    for c in SENS_CASES:
        for param in SENS_PARAMS:
            key = f"sens_{c}_{param}"
            if key in input.keys():
                pairs = labelled([num(v) for v in SENS_VALUES[param]], input[key])
                args.append(f"--sensitivity {c} {param} {pairs}")
    return " ".join(args)


# each case's preload as a label: the paper law's is dynamics.paper_preload (only the keys
# of the cases compared are params)
COMPARISON_PRELOAD_ARGS = " ".join(
    f"{c}={{params.paper_preload}}" if c == "paper" else f"{c}={{params.preload}}"
    for c in DYN_CASES
)
COMPARISON_PRELOAD_PARAMS = {
    name: cfg_value("dynamics.cli:compare", f"dynamics.{name}")
    for name, used in (
        ("preload", any(c != "paper" for c in DYN_CASES)),
        ("paper_preload", "paper" in DYN_CASES),
    )
    if used
}

DYNAMICS_TARGETS = (
    expand(f"{DYN_DIR}/survey_{{c}}.h5", c=DYN_CASES)
    + expand(f"{DYN_DIR}/steady_{{f}}Hz.json", f=DYN_STEADY_FREQS)
    + [dyn_steady_json(c, f) for c in DYN_CASES for f in DYN_STEADY_FREQS]
    + [f"{DYN_DIR}/kv_survey.png"]
    + expand(f"{DYN_DIR}/kv_periodic_{{c}}.csv", c=DYN_PERIODIC_CASES)
    + [f"{DYN_DIR}/case_comparison.json"]
)


# ==================================================================== dynamics: modal analysis
# rules/modal.smk: the rig's modes (with the FE tables' stiffness range as extra cases),
# the Campbell diagram and the linear FRF.

MODAL_CSV = f"{DYN_DIR}/modal.csv"
MODAL_USES_FE = dag_key("dynamics.modal.use_fe_tables", "dynamics_modal", "dynamics_campbell")
# null (the default): every torque the FE stage tabulates.
MODAL_TORQUES = dag_key("dynamics.modal.fe_torques_Nm", "dynamics_modal") if MODAL_USES_FE else []
if MODAL_USES_FE and MODAL_TORQUES is None:
    MODAL_TORQUES = dag_key("fem.torques_Nm", "dynamics_modal")
MODAL_OUTSIDE_LTCA = (
    dag_key("dynamics.mesh_tables.ltca", "dynamics_modal") if MODAL_USES_FE else None
)


def modal_check_torques():
    """Stop if dynamics.modal.fe_torques_Nm names a torque the FE stage has no table of."""
    fem_torques = {num(t) for t in config["fem"]["torques_Nm"]}
    missing = [t for t in MODAL_TORQUES if num(t) not in fem_torques]
    if missing:
        raise SystemExit(
            f"config.yaml: dynamics.modal.fe_torques_Nm has {missing}, not in fem.torques_Nm = "
            f"{config['fem']['torques_Nm']}: the FE stage writes no ltca table for them "
            "(add them there, or set dynamics.modal.use_fe_tables: false)"
        )


if MODAL_USES_FE:
    modal_check_torques()


def modal_fe_tables(wildcards):
    """The FE mesh tables whose min/midrange/max stiffness become extra modal cases."""
    if not MODAL_USES_FE:
        return []
    if MODAL_OUTSIDE_LTCA:
        # a table from outside replaces the FE stage's for the whole dynamics stage
        return [MODAL_OUTSIDE_LTCA]
    return [f"{RESULTS}/fem/ltca_{num(t)}Nm.csv" for t in MODAL_TORQUES]


def modal_pair(wildcards):
    """With the FE tables on, the geometry exists anyway; else dynamics.modal.teeth is used."""
    return [PAIR_JSON] if MODAL_USES_FE else []


MODAL_TARGETS = [
    MODAL_CSV,
    f"{DYN_DIR}/mode_shapes.csv",
    f"{DYN_DIR}/modal_summary.json",
    f"{DYN_DIR}/modal_shapes.png",
    f"{DYN_DIR}/modal_stiffness_sweep.png",
    f"{DYN_DIR}/campbell_crossings.csv",
    f"{DYN_DIR}/modal_campbell.png",
    f"{DYN_DIR}/modal_frf.csv",
    f"{DYN_DIR}/modal_frf.png",
]


# ==================================================================== analysis and report
# rules/report.smk: figures in results/analysis/, the summary in results/summary.md.

ANALYSIS_DIR = f"{RESULTS}/analysis"
FEM_SUMMARY_JSON = f"{RESULTS}/fem/summary.json"


def endurance_steady_h5(wc=None):
    """Steady run closest to the published endurance speed (6533 Hz) for the gauge prediction."""
    return steady_h5(DYN_ENDURANCE_FREQ)


# the FE gauge table at that torque (a torque fem.torques_Nm lacks runs the FE there)
GAUGES_TORQUE = dag_key(
    "analysis.gauges.torque_Nm", "analysis_gauges", "fem_sweep_chunk", "fem_gather", "fem_gauges"
)
#: the measured records (speed, reference), when both are given
GAUGES_MEASURED = [
    dag_key(f"analysis.gauges.{k}", "analysis_gauges")
    for k in ("measured_speed_csv", "measured_reference_csv")
]
GAUGES_MEASURED_ARGS = (
    optional("--measured-speed", GAUGES_MEASURED[:1])
    + " "
    + optional("--measured-reference", GAUGES_MEASURED[1:])
    if all(GAUGES_MEASURED)
    else ""
)


def gauges_mem_mb(wc, input):
    """The job peaks at ~2x the records' CSV size above its base (README): declared with 2x."""
    return 1000 + int(4.0 * sum(os.path.getsize(f) for f in input.user) / 1e6)


def gauges_runtime(wc, input):
    """~1 s per MB of records (3.4 min for 209 MB on a loaded node), declared with 5x (min)."""
    return 5 + int(5.0 * sum(os.path.getsize(f) for f in input.user) / 1e6 / 60.0)


SUMMARY_PUBLISHED = PUBLISHED_FILE
# the FE table at the stiffness reference's (nominal) torque, if swept
SUMMARY_FE_LTCA = [
    f"{RESULTS}/fem/ltca_{num(t)}Nm.csv"
    for t in dag_key("fem.torques_Nm", "report_summary")
    if float(t) == float(dag_key("fem.nominal_torque_Nm", "report_summary"))
][:1]

# the report's first view (report/landing.rst includes it) and the K_V figure caption's
# tables (report/captions/analysis_kv.rst includes them), from the summary's sections
LANDING_HTML = f"{RESULTS}/report/summary_landing.html"
LANDING_CAPTION = f"{RESULTS}/report/summary_kv_caption.rst"

REPORT_TARGETS = (
    [
        f"{ANALYSIS_DIR}/kv/kv_survey.png",
        f"{ANALYSIS_DIR}/gauges/gauges.png",
        f"{RESULTS}/summary.md",
        LANDING_HTML,
    ]
    + expand(f"{ANALYSIS_DIR}/frf/stabilization_{{case}}.png", case=DYN_CASES)
    + expand(f"{ANALYSIS_DIR}/waterfall/waterfall_{{case}}.png", case=DYN_CASES)
)


# ==================================================================== design sweeps
# rules/sweeps.smk: every design of config `sweeps.designs` is expanded at parse time; each
# point's merged config is validated (schema, stage checks, FE-vs-geometry checks) before
# any job runs. Point ids come from the override values, so adding one value to a grid
# plans one new point job (and the collect job).

dag_key("sweeps.designs", "sweeps_point", "sweeps_collect")
try:
    SWEEPS = sweeps_design.plan(config)
except ConfigError as _err:
    raise SystemExit(f"config.yaml: {_err}")


wildcard_constraints:
    sweep_design=r"[A-Za-z0-9][A-Za-z0-9_-]*",
    sweep_point=r"[A-Za-z0-9][A-Za-z0-9._=-]*",


def sweep_point(wc):
    """The planned point of a job (its merged config and overrides)."""
    try:
        return SWEEPS[wc.sweep_design].points[wc.sweep_point]
    except KeyError:
        raise ValueError(f"no sweep point {wc.sweep_design}/{wc.sweep_point} in config.yaml")


def sweep_point_inputs(wc):
    """The point command's code, and the point's rig file when the design runs the dynamics."""
    point = sweep_point(wc)
    inputs = {"code": code("sweeps.cli:point")}
    if SWEEPS[wc.sweep_design].dynamics:
        inputs["rig"] = point.config["dynamics"]["rig_file"]
    return inputs


def sweep_point_params(wc):
    """The config sections the point job uses, as JSON."""
    return json.dumps(
        sweeps_design.job_sections(sweep_point(wc).config, SWEEPS[wc.sweep_design].dynamics)
    )


def sweep_runtime(wc):
    """Minutes: the sum of the declared runtimes of the stage rules the point runs.

    geometry_build 10, fem_condense 20, per torque fem_sweep_chunk 15 + gather 5 + gauges 5,
    fem_summary 5; with dynamics fem_force_approach 15 and dynamics_steady 20 per frequency.
    (A coarse 2-point test design takes ~15 s per point; the default FE settings dominate.)
    """
    point = sweep_point(wc)
    minutes = 10 + 20 + 25 * len(point.config["fem"]["torques_Nm"]) + 5
    if SWEEPS[wc.sweep_design].dynamics:
        minutes += 15 + 20 * len(point.config["dynamics"]["steady"]["mesh_frequencies_Hz"])
    return minutes


SWEEPS_TARGETS = [f"{RESULTS}/sweeps/{name}/summary.csv" for name in SWEEPS] + [
    f"{RESULTS}/sweeps/{name}/summary.png" for name in SWEEPS
]


# ==================================================================== manufactured gears: band
# rules/band.smk: with tooth deviations (geometry.deviations not none) the FE stage writes
# one mesh table over the hunting period per realization (results/fem/turn/{devset}/);
# the dynamics runs one steady run per realization and steady speed on it, a survey for
# the first dynamics.band.survey_realizations, and the report gathers K_V as a band.


BAND_RULES = (
    "dynamics_turn_survey",
    "analysis_band",
    "analysis_orders",
    "analysis_band_figure",
    "report_summary",
)
BAND_DIR = f"{DYN_DIR}/turn"
BAND_ANALYSIS = f"{ANALYSIS_DIR}/band"
BAND_ON = DEV_SOURCE != "none"
# the deviation set and its realizations shape these rules' jobs too
BAND_STEADY_RULES = ("dynamics_turn_steady", "dynamics_turn_steady_rest", "dynamics_turn_steady_more")
dag_key("geometry.deviations.source", *BAND_RULES, *BAND_STEADY_RULES)
if DEV_SOURCE == "iso1328":
    dag_key("geometry.deviations.accuracy_grade", *BAND_RULES, *BAND_STEADY_RULES)
    # the surveys follow the realizations only where they bound dynamics.band.survey_realizations
    _surveys_bound = DEV_REALIZATIONS <= int(config["dynamics"]["band"]["survey_realizations"])
    dag_key(
        "geometry.deviations.realizations",
        *(r for r in BAND_RULES if _surveys_bound or r != "dynamics_turn_survey"),
        *(r for r in BAND_STEADY_RULES if r != "dynamics_turn_steady" or DEV_REALIZATIONS <= _NEIGHBOUR_R),
    )
if BAND_ON and float(config["fem"]["nominal_torque_Nm"]) != float(config["dynamics"]["torque_Nm"]):
    raise SystemExit(
        f"config.yaml: the turn mesh tables of geometry.deviations are at fem.nominal_torque_Nm"
        f" = {config['fem']['nominal_torque_Nm']} N m, the dynamics runs at dynamics.torque_Nm"
        f" = {config['dynamics']['torque_Nm']} N m: set them equal (or geometry.deviations."
        "source: none)"
    )
#: the default deviation set, then the neighbouring grades (endurance speed only)
BAND_DEVSET = DEV_SET
BAND_NEIGHBOURS = (
    [
        f"grade{g}"
        for g in (DEV_GRADE - 1, DEV_GRADE + 1)
        if 1 <= g <= 11
        and dag_key(
            "dynamics.band.neighbour_grades",
            "geometry_deviations",
            "fem_turn",
            "dynamics_turn_steady",
            "analysis_band",
            "analysis_band_figure",
            "report_summary",
        )
    ]
    if DEV_SOURCE == "iso1328"
    else []
)
BAND_SURVEYS = (
    min(
        DEV_REALIZATIONS,
        int(dag_key("dynamics.band.survey_realizations", "dynamics_turn_survey", "analysis_band")),
    )
    if BAND_ON
    else 0
)
BAND_QS = num(
    dag_key("dynamics.quasi_static_Hz", "dynamics_turn_steady", "dynamics_turn_steady_rest", "analysis_band")
)
# the band's steady speeds (its turn runs, one order spectrum each) and the mesh model of
# its runs (a turn survey of that law, and its nominal survey for the band figure)
dag_key("dynamics.steady.mesh_frequencies_Hz", "dynamics_turn_steady_more", "analysis_orders")
#: the speeds of every set's turn runs (one job per batch runs both), and the default set's
#: further steady speeds (one job each, all its realizations)
BAND_BASE_FREQS = list(dict.fromkeys([DYN_ENDURANCE_FREQ, BAND_QS]))
BAND_EXTRA_FREQS = [f for f in DYN_STEADY_FREQS if f not in BAND_BASE_FREQS] if BAND_ON else []
dag_key("dynamics.mesh_model", "dynamics_survey", "dynamics_turn_survey")


def band_freqs(devset):
    """Steady speeds of a deviation set: all for the default one, the endurance speed for
    the neighbouring grades; and the quasi-static reference of the gauge K_V."""
    freqs = DYN_STEADY_FREQS if devset == BAND_DEVSET else [DYN_ENDURANCE_FREQ]
    return list(dict.fromkeys([*freqs, BAND_QS]))


def band_steady(devset, f, k, suffix=".json"):
    return f"{BAND_DIR}/{devset}/steady_{f}Hz_r{k}{suffix}"


def band_realizations(devset):
    """Realizations of a deviation set: all for the default one, the first
    dynamics.band.neighbour_realizations for a neighbouring grade."""
    if devset == BAND_DEVSET:
        return DEV_REALIZATIONS
    return min(
        DEV_REALIZATIONS,
        int(dag_key("dynamics.band.neighbour_realizations", *BAND_RULES, "dynamics_turn_steady")),
    )


def band_inputs(wc):
    """analysis_band: every realization's steady runs of the set, its surveys, the nominal."""
    ks = range(1, band_realizations(wc.devset) + 1)
    freqs = band_freqs(wc.devset)
    d = {
        "steady": [band_steady(wc.devset, f, k) for f in freqs for k in ks],
        "h5": [band_steady(wc.devset, f, k, ".h5") for f in freqs for k in ks],
        "tables": [turn_table(wc.devset, k) for k in ks],
        "nominal": [dyn_steady_json(DYN_MODEL, f) for f in freqs if f != BAND_QS],
        "fem_gauges": f"{RESULTS}/fem/{gauges_file.name(GAUGES_TORQUE)}",
        "ltca": DYN_LTCA,
        "pair": PAIR_JSON,
    }
    if wc.devset == BAND_DEVSET:
        d["surveys"] = [f"{BAND_DIR}/{wc.devset}/kv_{DYN_MODEL}_r{k}.csv" for k in range(1, BAND_SURVEYS + 1)]
        d["survey_nominal"] = f"{DYN_DIR}/kv_{DYN_MODEL}.csv"
    return d


BAND_DEVSETS = ([BAND_DEVSET] + BAND_NEIGHBOURS) if BAND_ON else []
# the K_V figure (analysis_kv, the landing page's) shades the survey band of the default
# deviation set (median and percentiles per window, report/band.py); ideal gears: none
KV_BAND = [f"{BAND_ANALYSIS}/{BAND_DEVSET}/kv_band_survey.csv"] if BAND_ON else []
dag_key("geometry.deviations.source", "analysis_kv")
if DEV_SOURCE == "iso1328":
    dag_key("geometry.deviations.accuracy_grade", "analysis_kv")
BAND_TARGETS = (
    [f"{BAND_ANALYSIS}/{d}/kv_band_steady.csv" for d in BAND_DEVSETS]
    + ([f"{BAND_ANALYSIS}/{BAND_DEVSET}/kv_band_survey.csv", f"{BAND_ANALYSIS}/kv_band.png"] if BAND_ON else [])
    + [f"{BAND_ANALYSIS}/{BAND_DEVSET}/orders_{f}Hz.png" for f in (DYN_STEADY_FREQS if BAND_ON else [])]
)
# ==================================================================== reproduction of the publication
# rules/reproduction.smk (report.reproduction.enabled, configs/paper.yaml): the table of every
# simulated result of the paper, from this folder's runs (the paper case) and, when it has
# run, the default workflow's folder; one extra Poincare run started far from equilibrium.

REPRO_RULES = ("report_reproduction", "reproduction_poincare_run", "reproduction_poincare_map")
REPRO_ENABLED = dag_key("report.reproduction.enabled", *REPRO_RULES)
if REPRO_ENABLED:
    from report import reproduction_checks as _repro_checks

    try:
        _repro_checks.check_config(config)
    except ConfigError as _err:
        raise SystemExit(f"config.yaml: {_err}")
REPRO_DIR = f"{RESULTS}/reproduction"
REPRO_ZETA = num(dag_key("report.reproduction.poincare_mesh_damping_ratio", *REPRO_RULES))
REPRO_MULTIPLE = num(dag_key("report.reproduction.poincare_initial_multiple", *REPRO_RULES))
REPRO_MAP = f"{REPRO_DIR}/poincare_peakHz_zeta{REPRO_ZETA}_eq{REPRO_MULTIPLE}"
# the default workflow's folder: its files are inputs when they exist (it is not run here)
REPRO_DEFAULT = dag_key("report.reproduction.default_results_dir", "report_reproduction")
REPRO_DEFAULT_CASE = dag_key("report.reproduction.default_case", "report_reproduction")


def repro_files(root, case, mesh_model, sens_model, poincare_model, sens_values, zetas):
    """The files of one results folder the reproduction table reads (may not exist)."""
    dyn = f"{root}/dynamics"
    steady = [f"{dyn}/{steady_file.name(float(f), None if case == mesh_model else case)}"
              for f in [DYN_ENDURANCE_FREQ]]  # fmt: skip
    files = [
        f"{root}/fem/summary.json",
        f"{dyn}/modal.csv",
        f"{dyn}/kv_{case}.csv",
        f"{dyn}/steady_{case}_{DYN_QUASI_STATIC_FREQ}Hz.json",
        *steady,
        f"{root}/analysis/frf/modes_{case}.csv",
        f"{root}/analysis/kv/iso6336.json",
    ]
    sens = f"{dyn}/sensitivity" + ("" if case == sens_model else f"/{case}")
    base = {p: config["dynamics"][p] for p in SENS_PARAMS}
    for p in SENS_PARAMS:
        for v in sens_values[p]:
            same = base[p] is not None and float(v) == float(base[p])
            files.append(f"{sens}/kv_baseline_0.csv" if same else f"{sens}/kv_{p}_{num(v)}.csv")
    pdir = f"{root}/analysis/poincare" + ("" if case == poincare_model else f"/{case}")
    for z in zetas:
        files += [f"{pdir}/poincare_peakHz_zeta{z}_x0um.{ext}" for ext in ("json", "csv")]
    return list(dict.fromkeys(files))


def repro_inputs(wc):
    """report_reproduction: this folder's files, and the default folder's that exist."""
    own = repro_files(RESULTS, "paper", DYN_MODEL, SENS_OWN_CASE, POINCARE_MODEL, SENS_VALUES,
                      POINCARE_ZETAS)  # fmt: skip
    inputs = {
        "own": own + [f"{REPRO_MAP}.json", f"{REPRO_MAP}.csv"],
        "pair": PAIR_JSON,
        "rig": DYN_RIG,
        "published": PUBLISHED_FILE,
    }
    if REPRO_DEFAULT:
        case = REPRO_DEFAULT_CASE
        files = repro_files(REPRO_DEFAULT, case, case, case, case, SENS_VALUES, POINCARE_ZETAS)
        inputs["default"] = [f for f in files if os.path.exists(f)]
    return inputs


REPRO_TARGETS = (
    [
        f"{RESULTS}/reproduction.md",
        f"{RESULTS}/reproduction.csv",
        f"{REPRO_DIR}/survey.png",
        f"{REPRO_DIR}/studies.png",
        f"{REPRO_MAP}.png",
    ]
    if REPRO_ENABLED
    else []
)


# ==================================================================== unknowns study
# rules/unknowns.smk: the sample points of analysis.unknowns (Morris trajectories, training
# and held-out Latin hypercubes; sweeps/unknowns.py), planned when the target is asked
# for (a config the study cannot run does not stop the other targets). One FE job per
# distinct set of geometry and FE values (points differing only in dynamics keys share it),
# one job per point for its outputs, then the analysis (report/unknowns_study.py). Its own
# target (`snakemake unknowns`), not part of `all`.

UNK_DIR = f"{RESULTS}/unknowns"
dag_key("analysis.unknowns", "unknowns_fe", "unknowns_point", "unknowns_study")
for _k in ("seed", "morris_trajectories", "morris_levels", "train_points", "holdout_points",
           "base"):
    dag_key(f"analysis.uncertainty.{_k}", "unknowns_fe", "unknowns_point", "unknowns_study")


@functools.cache
def unknowns_study():
    """The study's plan, built when one of its rules is asked for: a config the study
    cannot run (a measured output no steady speed gives, a range the stage checks refuse)
    stops `snakemake unknowns` before any job, naming the key, and leaves every other
    target alone."""
    try:
        study = unknowns_design.plan(config)
        unknowns_design.check_extremes(study, sweeps_design._check_point)
    except ConfigError as err:
        raise ValueError(f"config.yaml: {err}") from None
    return study


wildcard_constraints:
    unk_design=r"morris|train|holdout",
    unk_point=r"(morris|train|holdout)-[0-9a-f]{8}",
    unk_fe=r"fe-([0-9a-f]{8}|nominal)",


def unk_fe_json(fe_id):
    """The FE job's record of ``fe_id`` (its files sit beside it)."""
    return f"{UNK_DIR}/fe/{fe_id}/fe.json"


def unk_fe_params(wc):
    """The FE job's geometry and FE sections (the body's config), as JSON."""
    sec = sweeps_design.job_sections(unknowns_study().fe[wc.unk_fe], False)
    sec["geometry"] = {k: v for k, v in sec["geometry"].items() if k != "deviations"}
    return json.dumps(sec, sort_keys=True)


def unk_point(wc):
    """The study point of a job."""
    try:
        return unknowns_study().points[wc.unk_design][wc.unk_point]
    except KeyError:
        raise ValueError(f"no unknowns point {wc.unk_design}/{wc.unk_point} in config.yaml")


def unk_point_params(wc):
    """A point job's geometry, FE and dynamics sections and the analysis keys it reads."""
    c = unk_point(wc).config
    unc = c["analysis"]["uncertainty"]
    an = {"gauges": c["analysis"]["gauges"],
          "uncertainty": {k: unc[k] for k in ("modes", "deviation_realizations")}}
    return json.dumps({**sweeps_design.job_sections(c, True), "analysis": an}, sort_keys=True)


def unk_points(design):
    """Input function: point.json of every sample of a design, in sample order (a sample
    drawn twice is run once and listed twice)."""
    return lambda wc: [
        f"{UNK_DIR}/{design}/{pid}/point.json" for pid in unknowns_study().order[design]
    ]


def unk_nominal():
    """JSON: each unknown's value in the workflow (its ``nominal``, else the config's)."""
    unknowns_study()  # the keys checked first
    out = {}
    for item in config["analysis"]["unknowns"]:
        node = config
        for part in item["key"].split("."):
            node = node[part]
        out[item["key"]] = item.get("nominal", node)
    return json.dumps(out, sort_keys=True)


#: The study's section of the summaries, an input of report_summary once the study has
#: run (read when the workflow is parsed: the default target never runs the study).
UNK_SUMMARY_DONE = (
    [f"{UNK_DIR}/summary.md"] if os.path.exists(f"{UNK_DIR}/study.json") else []
)
UNKNOWNS_TARGETS = [
    f"{UNK_DIR}/study.json",
    f"{UNK_DIR}/sensitivity.png",
    f"{UNK_DIR}/identification.png",
]


# ==================================================================== final outputs
# The default target answers the report's questions (K_V curves, steady points, dangerous
# speeds, gauges, case comparison); the studies are one named target each (Snakefile):
# `sensitivity` (the sensitivity surveys of every case and their figures), `poincare` (the
# Poincare runs and maps of every case) and `studies` (both, with summary_studies.md).
SENSITIVITY_TARGETS = [f"{ANALYSIS_DIR}/sensitivity/{p}.png" for p in SENS_FIGURE_PARAMS] + [
    kv for c in SENS_CASES for p in SENS_PARAMS if SENS_VALUES[p] for kv in sens_case_kv(c, p)
]
POINCARE_TARGETS = POINCARE_MAPS + POINCARE_CASE_MAPS
STUDIES_TARGETS = (
    SENSITIVITY_TARGETS
    + POINCARE_TARGETS
    + [f"{RESULTS}/summary_studies.md", f"{DYN_DIR}/case_comparison_studies.json"]
)
ALL_TARGETS = (
    GEOMETRY_TARGETS
    + DEVIATION_TARGETS
    + FEM_TARGETS
    + DYNAMICS_TARGETS
    + MODAL_TARGETS
    + REPORT_TARGETS
    + SWEEPS_TARGETS
    + BAND_TARGETS
    + REPRO_TARGETS
)


# ==================================================================== scheduling
# Of the jobs that are ready, Snakemake starts those of highest priority first; it knows
# nothing of how long they take. A rule's priority is the longest chain of job times (s)
# from the start of its job to the end of the default workflow, measured on a cold run
# (benchmarks/cold_run.py prints the chain): the long chains (geometry -> FE -> the
# dynamics' FE table -> the surveys; the default deviation set's turn tables -> their
# steady runs and surveys) start first, the short leaves (figures, reports) fill the gaps,
# and the two cores stay busy to the end. A pair (main, other): the job on the dynamics'
# FE table or the default deviation set, and the other torques or sets. Priorities only
# order the jobs: they change no output and make nothing rerun.
PRIORITY = {
    "geometry_build": 54,
    "dynamics_warm": 52,
    "fem_condense": 45,
    "geometry_deviations_rest": 37,
    "geometry_deviations": (36, 15),
    "fem_turn_rest": 36,
    "fem_turn": (35, 14),
    "fem_sweep_chunk": (33, 17),
    "dynamics_turn_survey": 31,
    "dynamics_turn_steady_rest": 31,
    "fem_gather": (30, 15),
    "dynamics_survey": 29,
    "fem_force_approach": 28,
    "dynamics_turn_steady": (21, 11),
    "dynamics_steady": 15,
    "fem_gauges": (14, 9),
    "dynamics_modal": 13,
    "analysis_band": (13, 5),
    "dynamics_periodic": 9,
    "analysis_frf": 9,
    "fem_summary": 8,
    "geometry_figure": 7,
    "dynamics_steady_case": 7,
    "analysis_kv": 7,
    "analysis_gauges": 7,
    "fem_stiffness_reference": 6,
    "fem_figures": 4,
    "dynamics_case_comparison": 4,
    "dynamics_campbell": 4,
    "analysis_waterfall": 4,
    "analysis_orders": 4,
    "report_summary": 3,
    "dynamics_modal_frf": 3,
    "dynamics_kv_figure": 2,
    "analysis_band_figure": 2,
}


def priority(rule):
    """``priority:`` of ``rule`` from :data:`PRIORITY` (per torque or deviation set)."""
    p = PRIORITY[rule]
    if not isinstance(p, tuple):
        return p
    main, other = p

    def of_job(wildcards):
        if "devset" in wildcards.keys():
            return main if wildcards.devset == DEV_SET else other
        return main if os.path.basename(DYN_LTCA) == ltca_file.name(float(wildcards.torque)) else other

    return of_job
