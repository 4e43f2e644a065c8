"""Per-step cost of a trivial FMU (the export layer's oscillator holding
its state, one sub-step: the step does nothing but the FMI bookkeeping) in
fmpy (a Python loop over FMU2Slave.doStep) and in libcosim (libcosimpy, two
oscillators, fixed-step), for `cargo bench -p dp-tests --bench storm`, which
runs the master with the same FMU and settings.

    python tests/bench/overhead.py target/fmu/oscillator.fmu 100000

Prints one JSON line: microseconds per FMU step in each.
"""
import json
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

fmu, n = sys.argv[1], int(sys.argv[2])
h = 0.01

md = read_model_description(fmu)
d = extract(fmu)
s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="o")
s.instantiate()
s.setupExperiment(startTime=0.0)
vr = {v.name: v.valueReference for v in md.modelVariables}
s.setInteger([vr["substeps"]], [1])
s.setBoolean([vr["frozen"]], [True])
s.enterInitializationMode()
s.exitInitializationMode()
t0 = time.perf_counter()
for k in range(n):
    s.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
fmpy_us = (time.perf_counter() - t0) / n * 1e6
s.terminate()
s.freeInstance()

from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402

log_output_level(CosimLogLevel.ERROR)
ex = CosimExecution.from_step_size(step_size=int(h * 1e9))
for i in range(2):
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=fmu, instance_name=f"o{i}"))
    ex.integer_initial_value(idx, vr["substeps"], 1)
    ex.boolean_initial_value(idx, vr["frozen"], True)
t0 = time.perf_counter()
ex.step(n)
cosim_us = (time.perf_counter() - t0) / (2 * n) * 1e6
print(json.dumps({"fmpy_us_per_step": fmpy_us, "libcosim_us_per_fmu_step": cosim_us}))
