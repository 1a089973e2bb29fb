"""The sensorless controller in a loop of your own: MuJoCo's compliant table as the plant, the
controller at 1 kHz from Python, and a user-written disturbance between the two (a push on the
elbow for one second). Plots MuJoCo's measured contact force and the controller's estimate.

usage: custom_loop.py [DURATION_S]      (default: the scenario's 20 s; writes custom_loop.png)
"""
import math
import pathlib
import sys

import numpy as np

import apfc

SCENARIOS = pathlib.Path(__file__).resolve().parents[2] / "scenarios"


def disturbance(t):
    """A -1 N m push on the elbow from t = 8 s to 9 s, smoothed in and out (joint torques)."""
    if not 8.0 <= t <= 9.0:
        return np.zeros(2)
    return np.array([0.0, -1.0 * math.sin(math.pi * (t - 8.0)) ** 2])


def main():
    overrides = {"simulation.duration": float(sys.argv[1])} if len(sys.argv) > 1 else {}
    sc = apfc.load_scenario(SCENARIOS / "paper_2link_sensorless_mujoco.yaml", overrides)
    ctrl = apfc.Controller.from_scenario(sc)  # 1 kHz: simulation.control_rate
    plant = apfc.Plant.from_scenario(sc)      # MuJoCo, 10 steps of 0.1 ms per sample
    assert plant.name.startswith("mujoco") and abs(ctrl.period - 1e-3) < 1e-15
    ctrl.reset(sc.q0, sc.qd0)
    steps = round(sc.duration / ctrl.period)
    t_log, force, estimate, desired = [], [], [], []
    q, qd = plant.q, plant.qd
    for k in range(steps):
        t = sc.t0 + k * ctrl.period
        tau = ctrl.update(t, q, qd)               # the controller's torque for this sample
        applied = tau + disturbance(t)            # what the arm really gets
        t_log.append(t)
        force.append(plant.contact_force(applied)[0])
        estimate.append(ctrl.lambda_hat[0])
        desired.append(ctrl.lambda_d[0])
        q, qd = plant.step(applied)
    t_log, force, estimate = np.array(t_log), np.array(force), np.array(estimate)
    push = (t_log >= 8.0) & (t_log <= 9.0)
    calm = t_log > 0.5 * sc.duration
    if push.any():
        print("during the push: max |lambda - lambda_hat| %.3f N" %
              np.abs(force - estimate)[push].max())
    print("second half, away from the push: max |lambda - lambda_hat| %.3f N, mean lambda %.3f N"
          % (np.abs(force - estimate)[calm & ~push].max(), force[calm & ~push].mean()))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t_log, force, lw=0.6, label="lambda (MuJoCo contact force)")
    ax.plot(t_log, estimate, lw=0.6, label="lambda_hat (sensorless estimate)")
    ax.plot(t_log, desired, "k--", lw=0.8, label="lambda_d")
    ax.axvspan(8.0, 9.0, color="0.9", label="disturbance")
    ax.set_ylim(0.0, 2.5 * max(desired))  # the start-up transient leaves the frame
    ax.set_xlabel("t [s]")
    ax.set_ylabel("[N]")
    ax.legend(loc="lower right")
    ax.set_title("Sensorless law on MuJoCo at 1 kHz from Python")
    fig.tight_layout()
    fig.savefig("custom_loop.png", dpi=120)
    print("custom_loop.png written")


if __name__ == "__main__":
    main()
