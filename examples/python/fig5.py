"""Fig. 5 of the paper: the normal contact force and its desired value (writes fig5.png)."""
import pathlib
import matplotlib; matplotlib.use("Agg")
import matplotlib.pyplot as plt
import apfc

scenarios = pathlib.Path(__file__).resolve().parents[2] / "scenarios"
tr = apfc.run(apfc.load_scenario(scenarios / "paper_2link.yaml")).trajectory
plt.plot(tr["t"], tr["lambda_1"], lw=0.6, label="lambda (true contact force)")
plt.plot(tr["t"], tr["lambda_d_1"], "k--", label="lambda_d (desired)")
plt.xlabel("t [s]"); plt.ylabel("[N]"); plt.legend(); plt.title("Fig. 5: normal contact force")
plt.savefig("fig5.png", dpi=120)
print("fig5.png: mean lambda over the last 10 s %.3f N" % tr["lambda_1"][tr["t"] > 10].mean())
