"""The same FMUs give the same answers in fmpy, libcosim and the Rust master,
and a foreign (pythonfmu-built) FMU gives the same answers in the master as
in fmpy."""
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from conftest import ROOT, SCENARIOS, fmu_path, master, max_rel_diff, read_csv, storm_start_values

STORM_OUTPUTS = ["ship.north", "ship.east", "ship.heading", "ship.radial_error", "sensor.pos_x",
                 "sensor.pos_y", "sensor.heading", "power.total", "pitch.bow_1", "pitch.prop_1",
                 "load.drift_y", "wind.speed"]
CTRL_OUTPUTS = ["cmd.pd_prop_1", "cmd.pd_bow_1", "cmd.pd_stern_1", "demand.fx", "demand.fy", "demand.mz"]


@pytest.fixture(scope="module")
def foreign_fmu(tmp_path_factory):
    d = tmp_path_factory.mktemp("foreign")
    src = ROOT / "tests" / "python" / "foreign" / "ForeignIntegrator.py"
    subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(src), "-d", str(d)], check=True, capture_output=True)
    return d / "ForeignIntegrator.fmu"


def test_foreign_fmu_in_the_master_equals_fmpy(foreign_fmu, tmp_path):
    t = np.arange(0, 10.0001, 0.1)
    u = np.sin(t) + 0.3 * np.cos(3 * t)
    inp = tmp_path / "u.csv"
    with open(inp, "w") as f:
        f.write('"time","u"\n')
        for a, b in zip(t, u):
            f.write(f"{float(a)!r},{float(b)!r}\n")
    signals = np.array(list(zip(t, u)), dtype=[("time", np.float64), ("u", np.float64)])
    ref = simulate_fmu(str(foreign_fmu), stop_time=10.0, output_interval=0.1, input=signals,
                       start_values={"k": 0.7}, output=["y", "n"])
    out = tmp_path / "m.csv"
    master("simulate", foreign_fmu, "--stop-time", 10, "--step-size", 0.1, "--input", inp,
           "--start-value", "k=0.7", "--output-variables", "y,n", "--output", out)
    names, data = read_csv(out)
    assert names == ["time", "y", "n"]
    assert len(data) == len(ref) == 101
    assert max_rel_diff(data[:, 1], ref["y"]) <= 1e-12
    assert np.array_equal(data[:, 2], ref["n"])
    assert np.allclose(data[:, 0], ref["time"], rtol=0, atol=1e-12)


@pytest.fixture(scope="module")
def pitch_csv(tmp_path_factory):
    """Pitch commands recorded from the closed loop in the storm (600 s)."""
    d = tmp_path_factory.mktemp("pitch")
    sc = d / "rec.toml"
    sc.write_text((SCENARIOS / "storm.toml").read_text()
                  .replace("statistics_from = 600.0", "statistics_from = 0.0").replace("stop = 3600.0", "stop = 600.0")
                  .replace('fmu = "../target/', f'fmu = "{ROOT}/target/')
                  .replace("interval = 0.5", "interval = 0.1\nvariables = [" + ", ".join(
                      f'"controller.cmd.pd_{u}"' for u in ["prop_1", "prop_2", "bow_1", "bow_2", "bow_3", "stern_1", "stern_2"]) + "]"))
    master("run", sc, "--out", d / "rec")
    names, data = read_csv(d / "rec" / "results.csv")
    p = d / "pitch.csv"
    with open(p, "w") as f:
        f.write(",".join(f'"{n.replace("controller.", "")}"' for n in names) + "\n")
        for row in data:
            f.write(",".join(repr(float(x)) for x in row) + "\n")
    return p


def plant_in_fmpy_and_master(pitch, tmp_path, start_values):
    names, data = read_csv(pitch)
    signals = np.array([tuple(r) for r in data], dtype=[(n, np.float64) for n in names])
    ref = simulate_fmu(fmu_path("dp_plant"), stop_time=600.0, output_interval=0.1, input=signals,
                       start_values=start_values, output=STORM_OUTPUTS)
    out = tmp_path / "plant.csv"
    args = ["simulate", fmu_path("dp_plant"), "--stop-time", 600, "--step-size", 0.1, "--input", pitch,
            "--output-variables", ",".join(STORM_OUTPUTS), "--output", out]
    for k, v in storm_start_values().items():
        args += ["--start-value", f"{k}={v}"]
    master(*args)
    mnames, mdata = read_csv(out)
    assert mnames[1:] == STORM_OUTPUTS
    return ref, mdata


def test_plant_alone_in_fmpy_equals_the_master(pitch_csv, tmp_path):
    ref, mdata = plant_in_fmpy_and_master(pitch_csv, tmp_path, storm_start_values())
    assert len(ref) == len(mdata) == 6001
    worst = max(max_rel_diff(mdata[:, k + 1], ref[n]) for k, n in enumerate(STORM_OUTPUTS))
    print(f"plant driven by recorded pitch commands, fmpy vs master: largest relative difference {worst:.2e}")
    assert worst <= 1e-12
    # Not vacuous: another seed in fmpy makes the comparison fail.
    other = dict(storm_start_values(), seed=2)
    ref2, _ = plant_in_fmpy_and_master(pitch_csv, tmp_path, other)
    assert max(max_rel_diff(mdata[:, k + 1], ref2[n]) for k, n in enumerate(STORM_OUTPUTS)) > 1e-3


# The scenario of each controller FMU: the storm, and the same storm with the
# modern controller swapped in (the file differs only in the fmu line).
STORM_OF = {"dp_controller": "storm.toml", "dp_controller_modern": "storm-modern.toml"}


def python_master_loop(stop, seed=None, controller="dp_controller"):
    """The storm's closed loop over fmpy's FMU2Slave in dp-master's order:
    the project's example (examples/fmpy_closed_loop.py), recording the
    plant's and the controller's outputs of the comparison."""
    sys.path.insert(0, str(ROOT / "examples"))
    from fmpy_closed_loop import closed_loop
    return closed_loop(stop, [f"plant.{n}" for n in STORM_OUTPUTS] + [f"controller.{n}" for n in CTRL_OUTPUTS], seed=seed,
                       controller=controller)


def rust_master_storm(tmp_path, stop, system=None, controller="dp_controller"):
    sc = tmp_path / "loop.toml"
    text = (SCENARIOS / STORM_OF[controller]).read_text().replace("statistics_from = 600.0", "statistics_from = 0.0").replace("stop = 3600.0", f"stop = {stop}").replace('fmu = "../target/', f'fmu = "{ROOT}/target/')
    variables = [f'"plant.{n}"' for n in STORM_OUTPUTS] + [f'"controller.{n}"' for n in CTRL_OUTPUTS]
    text = text.replace("interval = 0.5", "interval = 0.5\nvariables = [" + ", ".join(variables) + "]")
    if system is not None:
        head = f'stop = {stop}\nsystem = "{system}"\n'
        text = head + "[record]\ninterval = 0.5\nvariables = [" + ", ".join(variables) + "]\n"
    sc.write_text(text)
    master("run", sc, "--out", tmp_path / "out")
    return read_csv(tmp_path / "out" / "results.csv")[1]


@pytest.mark.parametrize("controller", ["dp_controller", "dp_controller_modern"])
def test_closed_loop_in_a_python_master_over_fmpy_equals_the_rust_master(controller, tmp_path):
    stop = 3600.0 if controller == "dp_controller" else 1200.0
    py = python_master_loop(stop, controller=controller)
    rs = rust_master_storm(tmp_path, stop, controller=controller)
    assert py.shape == rs.shape == (int(stop / 0.5) + 1, 1 + len(STORM_OUTPUTS) + len(CTRL_OUTPUTS))
    worst = max_rel_diff(rs[:, 1:], py[:, 1:])
    print(f"{stop:.0f} s of the storm with {controller}, Python loop over FMU2Slave vs dp-master: largest relative difference {worst:.2e}")
    assert worst <= 1e-12
    # Not vacuous: a different seed diverges.
    py2 = python_master_loop(120.0, seed=2, controller=controller)
    assert max_rel_diff(rs[: len(py2), 1:], py2[:, 1:]) > 1e-3


def libcosim_storm(ex, stop):
    """Run a libcosim execution of the storm system; the recorded outputs every 0.5 s."""
    from libcosimpy.CosimObserver import CosimObserver
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    ip = ex.slave_index_from_instance_name("plant")
    ic = ex.slave_index_from_instance_name("controller")
    vr_p = {v.name.decode() if isinstance(v.name, bytes) else v.name: v.reference for v in ex.slave_variables(ip)}
    vr_c = {v.name.decode() if isinstance(v.name, bytes) else v.name: v.reference for v in ex.slave_variables(ic)}
    rp = [vr_p[n] for n in STORM_OUTPUTS]
    rc = [vr_c[n] for n in CTRL_OUTPUTS]
    rows = []
    n = int(round(stop / 0.1))
    for m in range(0, n + 1, 5):
        if m > 0:
            assert ex.step(5)
        rows.append([m / 10] + list(obs.last_real_values(ip, rp)) + list(obs.last_real_values(ic, rc)))
    return np.array(rows)


def test_libcosim_runs_the_ssp_like_the_rust_master(tmp_path):
    from libcosimpy.CosimExecution import CosimExecution
    sc = tmp_path / "storm.toml"
    sc.write_text((SCENARIOS / "storm.toml").read_text().replace('fmu = "../target/', f'fmu = "{ROOT}/target/'))
    ssp = tmp_path / "storm.ssp"
    master("export-ssp", sc, ssp)
    stop = 3600.0
    rs = rust_master_storm(tmp_path, stop, system=ssp)
    lc = libcosim_storm(CosimExecution.from_ssp_file(str(ssp)), stop)
    assert lc.shape == rs.shape
    # Row 0 is before the first step in libcosim (initial values), as in the master.
    worst = max_rel_diff(rs[1:, 1:], lc[1:, 1:])
    print(f"one hour of the storm from SSP, libcosim vs dp-master (Jacobi): largest relative difference {worst:.2e}")
    assert worst <= 1e-9


@pytest.mark.parametrize("which", ["exported", "shipped", "exported-modern"])
def test_libcosim_runs_the_osp_system_structure_like_the_rust_master(which, tmp_path):
    """OspSystemStructure.xml: the one `dp-master export-osp` writes (every
    connection explicit) and the shipped scenarios/osp one (connected by the
    OspModelDescription variable groups beside the FMUs) run in libcosim as
    in the master."""
    from libcosimpy.CosimExecution import CosimExecution
    stop = 600.0
    controller = "dp_controller_modern" if which.endswith("modern") else "dp_controller"
    if which.startswith("exported"):
        sc = tmp_path / "storm.toml"
        sc.write_text((SCENARIOS / STORM_OF[controller]).read_text().replace('fmu = "../target/', f'fmu = "{ROOT}/target/'))
        osp = tmp_path / "OspSystemStructure.xml"
        master("export-osp", sc, osp)
    else:
        osp = SCENARIOS / "osp" / "OspSystemStructure.xml"
    rs = rust_master_storm(tmp_path, stop, system=osp, controller=controller)
    lc = libcosim_storm(CosimExecution.from_osp_config_file(str(osp)), stop)
    assert lc.shape == rs.shape == (1201, 1 + len(STORM_OUTPUTS) + len(CTRL_OUTPUTS))
    worst = max_rel_diff(rs[1:, 1:], lc[1:, 1:])
    print(f"600 s of the storm from OspSystemStructure.xml ({which}), libcosim vs dp-master: largest relative difference {worst:.2e}")
    assert worst <= 1e-9
    # Not vacuous: the controller moves the pitch (the loop is closed).
    i = 1 + len(STORM_OUTPUTS)
    assert np.ptp(lc[1:, i]) > 0.01
