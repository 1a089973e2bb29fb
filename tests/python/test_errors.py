# Errors: ValueError with the CLI's one-line message for bad input, RuntimeError with the cause for
# a numerical failure, and a bad call never aborts the interpreter.
import os

import numpy as np
import pytest

import apfc
from conftest import SOURCE_DIR, scenario_path


def cli_message(done):
    """The CLI's error line without its 'apfc: ' prefix."""
    assert done.returncode != 0
    lines = [l for l in done.stderr.splitlines() if l.startswith("apfc: ")]
    return lines[-1][len("apfc: "):]


def test_bad_key_has_the_cli_message(cli, tmp_path):
    text = open(scenario_path("paper_2link.yaml")).read()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("controller:", "controller:\n  K_vv: 3", 1))
    with pytest.raises(ValueError) as err:
        apfc.load_scenario(str(bad))
    msg = str(err.value)
    assert msg == cli_message(cli("run", str(bad), "--out", str(tmp_path / "o")))
    assert msg.startswith(str(bad) + ":") and "K_vv" in msg and "\n" not in msg
    assert not (tmp_path / "o" / "trajectory.csv").exists()


def test_bad_override_has_the_cli_message(cli, tmp_path):
    path = scenario_path("paper_2link.yaml")
    with pytest.raises(ValueError) as err:
        apfc.load_scenario(path, {"controller.K_f": "fast"})
    done = cli("run", path, "--out", str(tmp_path), "--set", "controller.K_f=fast")
    assert str(err.value) == cli_message(done)
    assert "controller.K_f" in str(err.value)
    with pytest.raises(ValueError, match="simulation.duration"):
        apfc.load_scenario(path, {"simulation.duration": -1})
    with pytest.raises(ValueError, match="cannot|No such|not found|open"):
        apfc.load_scenario(str(tmp_path / "missing.yaml"))


def test_numerical_failure_is_a_runtime_error_with_the_cause(cli, tmp_path):
    path = scenario_path("paper_2link.yaml")
    sets = {"simulation.integrator": "dopri5", "simulation.max_steps": 50}
    with pytest.raises(RuntimeError) as err:
        apfc.run(apfc.load_scenario(path, sets))
    done = cli("run", path, "--out", str(tmp_path), "--quiet",
               *sum((["--set", "%s=%s" % kv] for kv in sets.items()), []))
    assert done.returncode == 3
    # the CLI adds what it did about the files
    assert cli_message(done).startswith(str(err.value) + "; no results written")
    assert "maximum number of steps" in str(err.value)
    res = apfc.run(apfc.load_scenario(path, sets), check=False)
    assert not res.ok and res.summary["status"] != "ok" and res.message


def test_bad_calls_raise_instead_of_aborting():
    sc = apfc.load_scenario(scenario_path("paper_2link.yaml"))
    ctrl = apfc.Controller.from_scenario(sc)
    with pytest.raises(ValueError, match="q: expected 2 values, got 3"):
        ctrl.update(0.0, np.zeros(3), np.zeros(2))
    with pytest.raises(ValueError, match="qd: expected 2 values"):
        ctrl.update(0.0, np.zeros(2), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="expected an array of numbers"):
        ctrl.reset(["a", "b"], None)
    with pytest.raises(TypeError):
        ctrl.update("now", sc.q0, sc.qd0)
    with pytest.raises(RuntimeError, match="NaN"):
        ctrl.update(0.0, np.array([np.nan, 0.0]), np.zeros(2))
    assert ctrl.status != "ok"
    ctrl.reset()
    assert ctrl.update(0.0, sc.q0, sc.qd0).shape == (2,) and ctrl.status == "ok"
    m = sc.model
    with pytest.raises(ValueError, match="theta: expected 2 values, got 1"):
        m.mass(sc.q0, theta=[1.0])
    plant = apfc.Plant.from_scenario(sc)
    with pytest.raises(ValueError, match="tau: expected 2 values"):
        plant.step(np.zeros(5))
    with pytest.raises(ValueError, match="dt"):
        plant.step(np.zeros(2), dt=-1.0)
    with pytest.raises(ValueError):
        apfc.Model.from_urdf(os.path.join(SOURCE_DIR, "models", "nope.urdf"))
    with pytest.raises(ValueError, match="parameterization"):
        apfc.Model.from_urdf(os.path.join(SOURCE_DIR, "models", "planar3.urdf"),
                             parameterization="minimal")
    with pytest.raises(ValueError, match="link .nowhere.: no such link"):
        apfc.Model.from_urdf(os.path.join(SOURCE_DIR, "models", "planar3.urdf"), tip="nowhere")


def test_message_quoting_malformed_utf8_still_reaches_python(tmp_path):
    # the loader quotes the bad value, bytes and all; Python gets it with U+FFFD for the bytes that
    # are not UTF-8 (an undecodable message used to arrive as an empty ValueError)
    text = open(scenario_path("paper_2link.yaml"), "rb").read()
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(text.replace(b"  Gamma1: 10", b"  Gamma1: z\xff\xfe2", 1))
    with pytest.raises(ValueError) as err:
        apfc.load_scenario(str(bad))
    msg = str(err.value)
    assert msg.startswith(str(bad) + ":") and "controller.Gamma1" in msg, msg
    assert "z\ufffd\ufffd2" in msg, msg
