"""The storm closed loop over fmpy's FMU2Slave: the plant every 0.1 s, the
controller every 0.5 s, in exactly dp-master's order, so that it gives the
master's bits (tests/python/test_examples.py checks it).

    python examples/fmpy_closed_loop.py [seconds] [out.csv] [controller]

`controller` is the controller FMU's model identifier: dp_controller (the
paper's, the default) or dp_controller_modern (the model-based one; the same
connections, plus the plant's sensor.pos_valid, a Boolean).

Per base tick m (t = m * 0.1 s): publish the outputs of the FMUs whose step
ended, record every 0.5 s, feed the inputs of the FMUs due, step them.
"""
import sys
import tomllib
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[1]
FMUS = {"plant": ROOT / "target/fmu/dp_plant.fmu", "controller": ROOT / "target/fmu/dp_controller.fmu"}


def fmus_with(controller):
    """The FMUs of the loop with the controller FMU `controller` (a model identifier)."""
    return dict(FMUS, controller=ROOT / f"target/fmu/{controller}.fmu")
RATIO = {"plant": 1, "controller": 5}


def start_values(instance, scenario=ROOT / "scenarios/storm.toml", fmus=FMUS):
    """The instance's values of the scenario in SI ("45 kt" by the model
    description's display-unit factors, as the master converts them)."""
    md = read_model_description(str(fmus[instance]))
    factor = {(u.name, d.name): d.factor for u in md.unitDefinitions for d in u.displayUnits}
    unit = {v.name: v.unit for v in md.modelVariables}
    values = next(i for i in tomllib.loads(scenario.read_text())["instance"] if i["name"] == instance)["values"]
    out = {}
    for k, v in values.items():
        if not isinstance(v, str):
            out[k] = v
            continue
        num, _, u = v.strip().partition(" ")
        out[k] = float(num) / factor[(unit[k], u.strip())] if u.strip() not in ("", unit[k]) else float(num)
    return out


def closed_loop(stop, record, seed=None, controller="dp_controller"):
    """Run `stop` seconds; rows of t and the `record` ("plant.x") every 0.5 s."""
    paths = fmus_with(controller)
    fmus = {}
    for name, path in paths.items():
        md = read_model_description(str(path))
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate()
        fmus[name] = (s, {v.name: v for v in md.modelVariables})
    # Connections by equal names, output -> input.
    conns = [(a, n, b) for a in fmus for b in fmus if a != b
             for n, v in fmus[b][1].items()
             if v.causality == "input" and n in fmus[a][1] and fmus[a][1][n].causality == "output"]
    ticks = int(round(stop / 0.1))
    for name, (s, var) in fmus.items():
        s.setupExperiment(startTime=0.0, stopTime=ticks * 1e8 / 1e9)
        for k, v in start_values(name, fmus=paths).items():
            v = seed if (seed is not None and k == "seed") else v
            if var[k].type == "Integer":
                s.setInteger([var[k].valueReference], [int(v)])
            else:
                s.setReal([var[k].valueReference], [float(v)])
        s.enterInitializationMode()
    cache = {}

    def publish(name):
        for a, n, b in conns:
            if a == name:
                v = fmus[a][1][n]
                get = fmus[a][0].getBoolean if v.type == "Boolean" else fmus[a][0].getReal
                cache[(a, n)] = get([v.valueReference])[0]

    def feed(name):
        for a, n, b in conns:
            if b == name:
                v = fmus[b][1][n]
                put = fmus[b][0].setBoolean if v.type == "Boolean" else fmus[b][0].setReal
                put([v.valueReference], [cache[(a, n)]])

    for _ in range(2):  # the initial exchange, repeated so that chains settle
        for name in fmus:
            publish(name)
        for name in fmus:
            feed(name)
    for name, (s, _) in fmus.items():
        s.exitInitializationMode()
        publish(name)
    rec = [(fmus[r.split(".", 1)[0]], r.split(".", 1)[1]) for r in record]
    rows = []
    for m in range(ticks + 1):
        t = m * 1e8 / 1e9
        due = [name for name in fmus if m % RATIO[name] == 0]
        if m > 0:
            for name in due:
                publish(name)
        if m % 5 == 0:
            rows.append([t] + [f[0].getReal([f[1][n].valueReference])[0] for f, n in rec])
        if m == ticks:
            break
        for name in due:
            feed(name)
        for name in due:
            fmus[name][0].doStep(currentCommunicationPoint=t, communicationStepSize=(m + RATIO[name]) * 1e8 / 1e9 - t)
    for s, _ in fmus.values():
        s.terminate()
        s.freeInstance()
    return np.array(rows)


if __name__ == "__main__":
    stop = float(sys.argv[1]) if len(sys.argv) > 1 else 600.0
    out = sys.argv[2] if len(sys.argv) > 2 else "closed_loop.csv"
    record = ["plant.ship.radial_error", "plant.ship.north", "plant.ship.east", "controller.cmd.pd_prop_1"]
    controller = sys.argv[3] if len(sys.argv) > 3 else "dp_controller"
    rows = closed_loop(stop, record, controller=controller)
    with open(out, "w") as f:
        f.write(",".join(f'"{n}"' for n in ["time"] + record) + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")
    print(f"wrote {out}: {len(rows)} rows; largest radial error {rows[:, 1].max():.3f} m")
