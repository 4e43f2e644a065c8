"""fmpy validates and simulates each FMU of the project."""
import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import fmu_path


@pytest.mark.parametrize("name", ["dp_plant", "dp_controller", "dp_controller_modern", "oscillator"])
def test_fmpy_validate_reports_no_problems(name):
    problems = validate_fmu(fmu_path(name))
    assert problems == [], problems


def test_fmpy_simulates_the_oscillator_like_the_closed_form():
    r = simulate_fmu(fmu_path("oscillator"), stop_time=10.0, output_interval=0.01, output=["x"])
    z, wn = 0.05, 1.0
    wd = wn * np.sqrt(1 - z * z)
    t = r["time"]
    exact = np.exp(-z * wn * t) * (np.cos(wd * t) + z * wn / wd * np.sin(wd * t))
    # RK4 with 4 sub-steps of 2.5 ms: global error far below 1e-8.
    assert np.max(np.abs(r["x"] - exact)) < 1e-8


def test_fmpy_simulates_the_plant():
    r = simulate_fmu(fmu_path("dp_plant"), stop_time=120.0, output_interval=0.5,
                     output=["ship.north", "ship.east", "sensor.pos_x", "power.total", "wave.elevation"])
    assert len(r) == 241
    # The uncontrolled ship drifts in the storm; the sea moves.
    assert np.hypot(r["ship.north"][-1], r["ship.east"][-1]) > 10.0
    assert np.std(r["wave.elevation"]) > 0.5
    assert np.all(np.isfinite(r["power.total"]))


def test_fmpy_simulates_the_controller():
    r = simulate_fmu(fmu_path("dp_controller"), stop_time=60.0, output_interval=0.5,
                     start_values={"sensor.pos_y": 3.0}, output=["demand.fy", "cmd.pd_bow_1"])
    # Ship 3 m to starboard of the transponder (= well-head): push to port.
    assert r["demand.fy"][-1] < 0.0
    assert r["cmd.pd_bow_1"][-1] < 0.0


def test_fmpy_with_its_defaults_shows_the_controllers_warning(capfd):
    # fmpy's defaults: debug logging off. Stepping every 4 s against the
    # controller's 0.5 s sample degrades its timing; the warning reaches
    # fmpy's logger all the same (loggingOn switches debug logging only).
    simulate_fmu(fmu_path("dp_controller"), stop_time=20.0, output_interval=4.0)
    out = capfd.readouterr()
    assert "timing is degraded" in out.out + out.err
