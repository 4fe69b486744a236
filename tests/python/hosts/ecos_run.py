"""Runs an FMU under Ecos (pip `ecospy`) and prints the outputs as JSON: run in its own process
by test_fmu_importers.py, with the `tbb` library directory on LD_LIBRARY_PATH.

Usage: ecos_run.py FMU JSON_SPEC, where the spec has "parameters" (name -> value, set as the
initial parameter set), "step", "steps" and "reals" / "integers" (names to read at the end)."""

import json
import sys

from ecospy import EcosSimulation, EcosSimulationStructure

fmu, spec = sys.argv[1], json.loads(sys.argv[2])
structure = EcosSimulationStructure()
structure.add_model("tmf", fmu)
structure.add_parameter_set("initial", {f"tmf::{k}": v for k, v in spec["parameters"].items()})
out = {}
with EcosSimulation(structure=structure, step_size=spec["step"]) as sim:
    sim.init(parameter_set="initial")
    sim.step(spec["steps"])
    out["time"] = sim.get_time()
    out["reals"] = {name: sim.get_real(f"tmf::{name}") for name in spec["reals"]}
    out["integers"] = {name: sim.get_integer(f"tmf::{name}") for name in spec["integers"]}
    sim.terminate()
print("RESULT " + json.dumps(out))
