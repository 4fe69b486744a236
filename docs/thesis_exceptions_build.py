"""Builds tests/data/thesis_exceptions.json: the cells of the scenario 2-4 tables where tmf
deviates from the thesis for a documented reason (docs/static_comparison.md), from the cell
comparisons of docs/static_compare.py. Usage:

    python3 docs/static_compare.py --scenario 4 out/s4_all.json --json out/cmp_s4.json
    python3 docs/static_compare.py --scenario 4 out/t1000_s4.json --json out/cmp1000_s4.json
    ...
    python3 docs/thesis_exceptions_build.py out/cmp_s{2,3,4}.json --small out/cmp1000_s{2,3,4}.json

Each deviating cell is matched against FAMILIES (first match wins); a match becomes part of an
entry per (family, table, row) whose `columns` are the deviating columns of the full runs and of
the small (test-sized) runs. An entry none of whose cells deviates at the test's sample count is
marked `weak` (tests/static_comparison.rs then does not require it to deviate). Cells no family
explains are printed and left out: the test then fails on them.
"""
import argparse
import json
import re
from collections import defaultdict

# (id, scenarios, table numbers, rows, reason, evidence). Tables/rows as regular expressions.
FAMILIES = [
    ("sphere-sampling", {3, 4}, r"B\.(21|22|35|36)", r"(?!QP).*",
     "Relative errors average |e_j| / |T_j| and are dominated by components close to 0; their "
     "distribution differs between tmf's uniform random directions (each component uniform on "
     "[-r, r]) and the thesis' icosahedron vertices (denser near the corners, exact zeros that "
     "give its Inf entries). For PI2 on scenario 4 at 3.33 Hz the icosahedron gives 4.95 % and "
     "2,000,000 uniform directions 5.15 % (standard errors 0.03 and 0.01).",
     "docs/relative_error_tail.py"),
    ("milp3-tolerance-reading", {2, 3, 4}, r"B\.(11|12|19|20|26|31|32|39)", r"MILP3",
     "MILP3's tolerance of eq. 2.19 is read as 'up to 0.1 less in magnitude' (section 2.5.1): "
     "tmf (and the HiGHS reference of tests/python/milp_reference.py) keeps the band between 0 "
     "and T_j, so a component commanded 0 stays 0 and no component changes sign. The thesis' "
     "numbers need a band that reaches past 0: HiGHS on the thesis' own formulation gives, for "
     "pure torques, 0.000 N of force error with tmf's reading and 0.213 N with +-0.1 on "
     "zero-commanded components (thesis 0.221 N), and in scenario 2 an overactuated torque of "
     "0.000 with tmf's reading and 0.011 N m with the band [T - 0.1, T] uncapped (thesis 0.012).",
     "docs/milp3_zero_components.py --scenario 4; --scenario 2 --column 0"),
    ("qp-optimal-face", {2, 3, 4}, r".*", r"QP[12]",
     "The QP of eq. 2.41 has an optimal face, not a point, on ref24 (24 thrusters, rank 6): which "
     "point a solver returns decides which thrusts fall below u_dead, and so every error, count "
     "and thrust after assignment. The thesis' quadprog (interior-point-convex, like clarabel) "
     "returns the centre of the face, every thruster the face allows on; tmf's active-set kernel "
     "(src/solver/qp.rs) returns a vertex-like point (at most 6 free thrusters between the "
     "bounds), so far fewer thrusters are assigned, each with more thrust. tmf also handles the "
     "dead zone differently: instead of cutting assignments below u_dead it switches those "
     "thrusters off and re-solves the QP (sign-preserving, src/alloc/qp.rs), which changes the "
     "errors after assignment. Exact solutions on scenario 4 (cut, no re-solve): the centre of the "
     "face gives a pure torque no force error at all, with or without eq. 2.42, a vertex (HiGHS) "
     "0.015-0.02 N; the thesis shows up to 0.27 N.",
     "docs/qp_sign_constraints.py; README, QP paragraph under the method table"),
    ("lp-vertex-choice", {2, 3, 4}, r".*", r"LP[123]",
     "LP1 (eq. 2.12) is degenerate on ref24: its optimal face has many vertices of equal fuel, "
     "and the dead-zone cut after it makes the errors, counts and thrusts after assignment "
     "depend on the vertex the simplex returns. HiGHS' dual simplex with the thrusters "
     "permuted and HiGHS' interior point with crossover spread over ranges as wide as the "
     "differences between tmf (bounded dual simplex) and the thesis (MATLAB dual simplex).",
     "docs/lp_vertex_choice.py"),
    ("milp-ties", {2, 3, 4}, r".*", r"MILP[123]",
     "The MILP objective k1 u + k2 y (+ the dead-zone penalty) ties between assignments with "
     "different wrench errors and counts: MILP2 leaves [0, u_disc] unpenalised (eq. 2.33) and "
     "its band thrust, cut after assignment, ranges over 0.008-0.07 N within the optimal set "
     "(HiGHS, scenario 4, 1.11 Hz); MILP3's tolerance can be used in many ways at equal cost "
     "(its force error ranges over 0.18-0.30 N within the optimal set on scenario 1). Which "
     "optimum a solver keeps is arbitrary.",
     "docs/milp2_band_ties.py, docs/milp3_zero_components.py --tie-range"),
    ("noise-level", {2, 3, 4}, r".*", r".*",
     "Between 3 and 4.5 standard errors with no pattern across columns or tables: about 2-3 "
     "such cells per scenario are expected from sampling noise alone (0.27 % of ~800 cells at "
     "3 standard errors); the test's 4.5-standard-error threshold does not flag them.",
     "docs/static_comparison.md, 'The rule'"),
]
NOISE_SIGMAS = 4.5


def family_of(scenario, table, label, sigmas):
    for fid, scenarios, tables, rows, reason, evidence in FAMILIES:
        if fid == "noise-level" and sigmas >= NOISE_SIGMAS:
            continue
        if scenario in scenarios and re.fullmatch(tables, table) and re.fullmatch(rows, label):
            return fid, reason, evidence
    return None


def scenario_of(records):
    tables = json.load(open("tests/data/thesis_tables.json"))["tables"]
    return tables[records[0]["table"]]["scenario"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("full", nargs="+")
    parser.add_argument("--small", nargs="*", default=[])
    parser.add_argument("--out", default="tests/data/thesis_exceptions.json")
    args = parser.parse_args()
    entries = {}
    small_deviating = defaultdict(set)
    small_rows = set()
    for path in args.small:
        records = json.load(open(path))
        if not records:
            continue
        scenario = scenario_of(records)
        for r in records:
            small_rows.add((scenario, r["label"]))
            if r["status"] == "deviates":
                small_deviating[(scenario, r["table"], r["label"])].add(r["column"])
    unexplained = []
    for path in args.full + args.small:
        records = json.load(open(path))
        if not records:
            continue
        scenario = scenario_of(records)
        for r in records:
            if r["status"] != "deviates":
                continue
            match = family_of(scenario, r["table"], r["label"], r["sigmas"])
            if match is None:
                unexplained.append((scenario, r["table"], r["label"], r["column"], r["tmf"],
                                    r["thesis"]))
                continue
            fid, reason, evidence = match
            key = (fid, scenario, r["table"], r["label"])
            entry = entries.setdefault(key, {
                "id": f"{fid}/s{scenario}/{r['table']}/{r['label']}", "family": fid,
                "scenario": scenario, "table": r["table"], "rows": [r["label"]],
                "columns": [], "reason": reason, "evidence": evidence})
            if r["column"] not in entry["columns"]:
                entry["columns"].append(r["column"])
    for (fid, scenario, table, label), entry in entries.items():
        entry["columns"].sort()
        tested = (scenario, label) in small_rows
        entry["weak"] = not tested or not (
            small_deviating[(scenario, table, label)] & set(entry["columns"]))
    document = {
        "about": "Cells of the thesis' scenario 2-4 tables (tests/data/thesis_tables.json) where "
                 "tmf deviates for a documented reason; columns 0-7 = (1.11, 3.33, 6.67, 13.33 Hz) "
                 "x (333 Hz, 33.3 kHz). Built by docs/thesis_exceptions_build.py; see "
                 "docs/static_comparison.md.",
        "exceptions": sorted(entries.values(), key=lambda e: e["id"]),
    }
    with open(args.out, "w") as out:
        json.dump(document, out, indent=1)
        out.write("\n")
    print(f"{len(entries)} entries, {sum(len(e['columns']) for e in entries.values())} cells -> "
          f"{args.out}")
    for u in sorted(set(unexplained)):
        print("unexplained:", u)


if __name__ == "__main__":
    main()
