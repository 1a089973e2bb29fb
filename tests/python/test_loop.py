# A controller loop written in Python (apfc.Controller + apfc.Plant) equals the C++ sampled run
# (simulateSampled) sample for sample, on the analytic plant and on MuJoCo.
import numpy as np
import pytest

import apfc
from conftest import scenario_path


def python_loop(sc):
    """simulateSampled's loop (ideal encoders, no force sensor), written with the bindings."""
    ctrl = apfc.Controller.from_scenario(sc)
    plant = apfc.Plant.from_scenario(sc)
    ctrl.reset(sc.q0, sc.qd0)
    h = sc.control_period
    steps = round(sc.duration / h)
    every = max(1, round(sc.output_dt / h))
    log = {k: [] for k in ("t", "q", "dq", "lambda", "lambda_hat", "theta_hat", "tau")}
    for k in range(steps + 1):
        t = sc.t0 + k * h
        q, qd = plant.q, plant.qd
        theta_before = ctrl.theta_hat  # the log's theta_hat: the state before the update
        tau = ctrl.update(t, q, qd)
        if k % every == 0:
            for key, v in (("t", [t]), ("q", q), ("dq", qd), ("lambda", plant.contact_force(tau)),
                           ("lambda_hat", ctrl.lambda_hat), ("theta_hat", theta_before),
                           ("tau", tau)):
                log[key].append(np.array(v, copy=True))
        if k == steps:
            break
        plant.step(tau)
    return {k: np.array(v) for k, v in log.items()}


def assert_same_as_cpp(sc, mine):
    tr = apfc.run(sc, compare=False).trajectory
    n, r, l = sc.nq, sc.num_multipliers, sc.num_parameters
    cols = {"t": ["t"], "q": ["q_%d" % (i + 1) for i in range(n)],
            "dq": ["dq_%d" % (i + 1) for i in range(n)],
            "lambda": ["lambda_%d" % (i + 1) for i in range(r)],
            "lambda_hat": ["lambda_hat_%d" % (i + 1) for i in range(r)],
            "theta_hat": ["theta_hat_%d" % (i + 1) for i in range(l)],
            "tau": ["tau_%d" % (i + 1) for i in range(n)]}
    for key, names in cols.items():
        cpp = np.column_stack([tr[c] for c in names])
        assert mine[key].shape == cpp.shape, key
        np.testing.assert_array_equal(mine[key], cpp, err_msg=key)  # bit for bit


def test_python_loop_equals_cpp_sampled_run_analytic():
    sc = apfc.load_scenario(scenario_path("paper_2link.yaml"),
                            {"simulation.mode": "sampled", "simulation.duration": 2})
    mine = python_loop(sc)
    assert len(mine["t"]) == 2001
    assert_same_as_cpp(sc, mine)


def test_python_loop_equals_cpp_sampled_run_mujoco():
    sc = apfc.load_scenario(scenario_path("paper_2link_sensorless_mujoco.yaml"),
                            {"simulation.duration": 1})
    assert sc.plant == "mujoco"
    mine = python_loop(sc)
    assert np.all(mine["lambda"][100:] > 0)  # in contact with the table
    assert_same_as_cpp(sc, mine)


def test_sensor_law_reads_the_force_set_from_python():
    sc = apfc.load_scenario(scenario_path("paper_2link.yaml"),
                            {"controller.type": "adaptive_sensor", "simulation.mode": "sampled"})
    ctrl = apfc.Controller.from_scenario(sc)
    assert ctrl.uses_force
    ctrl.set_force([4.0])
    ctrl.update(0.0, sc.q0, sc.qd0)
    np.testing.assert_array_equal(ctrl.lambda_hat, [4.0])
    ctrl.force = np.array([7.5])
    ctrl.update(sc.control_period, sc.q0, sc.qd0)
    np.testing.assert_array_equal(ctrl.lambda_hat, [7.5])


def pushed_loop(push, overrides):
    """The sensorless law on MuJoCo with an unmodelled elbow push of `push` N m over [8, 9] s."""
    import math
    sc = apfc.load_scenario(scenario_path("paper_2link_sensorless_mujoco.yaml"),
                            dict({"simulation.duration": 10.0}, **overrides))
    ctrl = apfc.Controller.from_scenario(sc)
    plant = apfc.Plant.from_scenario(sc)
    ctrl.reset(sc.q0, sc.qd0)
    q, qd = plant.q, plant.qd
    worst = 0.0
    for k in range(round(sc.duration / sc.control_period)):
        t = sc.t0 + k * sc.control_period
        tau = ctrl.update(t, q, qd)
        d = push * math.sin(math.pi * (t - 8.0)) ** 2 if 8.0 <= t <= 9.0 else 0.0
        applied = tau + np.array([0.0, d])
        if t > 7.0:
            worst = max(worst, abs(plant.contact_force(applied)[0] - ctrl.lambda_d[0]))
        q, qd = plant.step(applied)
    return ctrl, worst


def test_unmodelled_push_drives_composite_adaptation_to_an_indefinite_inertia_and_says_so():
    # composite adaptation reads the push as a parameter error: theta_hat_2 (m2) falls from 0.99
    # through zero within 0.6 s. The controller stops with the cause named, never a NaN torque.
    with pytest.raises(RuntimeError, match="lost positive definiteness"):
        pushed_loop(0.5, {})
    # a box on theta_hat (here [0.2, 5] kg) keeps M_hat definite: the run ends, the force held
    ctrl, worst = pushed_loop(0.5, {"controller.theta_min": [0.2, 0.2],
                                    "controller.theta_max": [5.0, 5.0]})
    assert ctrl.status == "ok"
    assert np.all(ctrl.theta_hat >= 0.2)
    assert worst < 0.5 * ctrl.lambda_d[0], worst
