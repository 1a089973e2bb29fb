# apfc.Model: from_urdf agrees with `apfc model` to 1e-12, and the two-link arm with the paper's
# closed forms (eq. 60) and its own kinematics.
import json
import os

import numpy as np
import pytest

import apfc
from conftest import SOURCE_DIR, scenario_path

TOL = 1e-12


def close(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    assert np.max(np.abs(a - b), initial=0.0) <= TOL * max(1.0, np.max(np.abs(b), initial=0.0))


@pytest.mark.parametrize("urdf,n", [("planar3.urdf", 3), ("iiwa14.urdf", 7)])
def test_from_urdf_agrees_with_apfc_model(cli, urdf, n):
    path = os.path.join(SOURCE_DIR, "models", urdf)
    rng = np.random.default_rng(13)
    q, qd, qdd = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
    g = (0.3, -0.2, -9.81)

    def arg(v):
        return ",".join(repr(float(x)) for x in v)

    done = cli("model", "--urdf", path, "--q", arg(q), "--qd", arg(qd), "--qdd", arg(qdd),
               "--gravity", arg(g))
    assert done.returncode == 0, done.stderr
    ref = json.loads(done.stdout)
    m = apfc.Model.from_urdf(path, gravity=g)
    assert m.nq == n and m.parameter_names == ref["parameter_names"]
    close(m.parameters, ref["parameters"])
    close(m.mass(q), ref["M"])
    close(m.coriolis(q, qd), ref["C"])
    close(m.coriolis(q, qd) @ qd, ref["Cqd"])
    close(m.gravity(q), ref["G"])
    close(m.rnea(q, qd, qdd), ref["tau_rnea"])
    close(m.jacobian(q), ref["J_tip"])
    close(m.regressor(q, qd, qd, qdd), ref["regressor"])
    # theta passed explicitly is the same as the nominal one; Y theta is the inverse dynamics
    close(m.mass(q, m.parameters), ref["M"])
    close(m.regressor(q, qd, qd, qdd) @ m.parameters, ref["tau_rnea"])


def test_base_parameterization_reproduces_the_dynamics():
    path = os.path.join(SOURCE_DIR, "models", "planar3.urdf")
    full = apfc.Model.from_urdf(path)
    base = apfc.Model.from_urdf(path, parameterization="base")
    assert base.num_parameters < full.num_parameters
    q, qd, qdd = np.array([0.3, -0.4, 0.5]), np.array([0.1, 0.2, -0.3]), np.ones(3)
    np.testing.assert_allclose(base.rnea(q, qd, qdd), full.rnea(q, qd, qdd), atol=1e-10)
    np.testing.assert_allclose(base.regressor(q, qd, qd, qdd) @ base.parameters,
                               full.rnea(q, qd, qdd), atol=1e-10)


def test_two_link_closed_forms():
    m = apfc.Model.two_link(m1=1.2, m2=0.8, g=9.81)
    assert m.parameter_names == ["m1", "m2"]
    np.testing.assert_array_equal(m.parameters, [1.2, 0.8])
    q, qd = np.array([0.3, -0.7]), np.array([0.4, 0.9])
    m1, m2, l1, lc1, lc2 = 1.2, 0.8, 1.0, 0.5, 0.5
    I1, I2 = m1 / 12, m2 / 12
    c2 = np.cos(q[1])
    M11 = m1 * lc1**2 + I1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + I2
    M12 = m2 * l1 * lc2 * c2 + m2 * lc2**2 + I2
    np.testing.assert_allclose(m.mass(q), [[M11, M12], [M12, m2 * lc2**2 + I2]], rtol=1e-14)
    G = 9.81 * np.array([m1 * lc1 * np.cos(q[0]) + m2 * (l1 * np.cos(q[0]) + lc2 * np.cos(q.sum())),
                         m2 * lc2 * np.cos(q.sum())])
    np.testing.assert_allclose(m.gravity(q), G, rtol=1e-14)
    # doubling the masses doubles every term (theta enters linearly)
    np.testing.assert_allclose(m.rnea(q, qd, qd, theta=2 * m.parameters), 2 * m.rnea(q, qd, qd))
    # the Jacobian's linear rows are the derivative of the tip position
    J, h = m.jacobian(q), 1e-6
    for j in range(2):
        dq = np.zeros(2)
        dq[j] = h
        fd = (m.tip_position(q + dq) - m.tip_position(q - dq)) / (2 * h)
        np.testing.assert_allclose(J[:3, j], fd, atol=1e-8)


def test_scenario_model_is_the_true_robot():
    sc = apfc.load_scenario(scenario_path("paper_2link.yaml"))
    m = sc.model
    assert m.parameter_names == ["m1", "m2"]
    np.testing.assert_array_equal(m.parameters, [1.0, 1.0])
    ref = apfc.Model.two_link()
    q = np.array([0.1, -0.5])
    np.testing.assert_allclose(m.mass(q), ref.mass(q), rtol=1e-14)
