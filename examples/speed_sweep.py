"""A speed sweep of the perlite screw conveyor in Python, plotted with matplotlib.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/speed_sweep.py [--end 0.6] [--out speed_sweep.png]

Each speed is a copy of one case with screw.rpm set (the VFD's target shaft speed), run in this
process; the mean shaft torque and mass flow over the steady window come from each run's summary,
the torque trace from its series.  The defaults (0.6 s simulated, 3 speeds) take a few minutes on
two cores; the full study is docs/perlite_sweep.md (augur sweep).
"""
import argparse
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import augur

here = os.path.dirname(os.path.abspath(__file__))
p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("--scenario", default=os.path.join(here, "..", "scenarios", "perlite_screw.yaml"))
p.add_argument("--rpm", type=float, nargs="+", default=[30, 50, 70])
p.add_argument("--end", type=float, default=0.6, help="simulated time of each run (s)")
p.add_argument("--threads", type=int, default=1)
p.add_argument("--out", default="speed_sweep.png")
a = p.parse_args()

base = augur.Case(a.scenario)
base["time.steady_from_s"] = a.end / 2
rows = []
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
for rpm in a.rpm:
    c = base.copy()
    c["screw.rpm"] = rpm
    r = c.run(end_s=a.end, threads=a.threads, quiet=True)
    m = r.summary["machine"]
    rows.append((rpm, m["shaft_speed_rpm"], m["shaft_torque_Nm"], m["mass_flow_kg_s"]))
    ax1.plot(r.series["time_s"], r.series["coupling_torque_Nm"], label="%g rpm" % rpm)
    print("%5.1f rpm: shaft %.2f rpm, torque %.3f N m, mass flow %.4f kg/s (%s)" % (rpm, *rows[-1][1:], r.status))
ax1.set_xlabel("time (s)")
ax1.set_ylabel("shaft torque (N m)")
ax1.legend()
speed = [x[1] for x in rows]
power = [x[2] * x[1] * math.pi / 30 for x in rows]
ax2.plot(speed, [x[3] for x in rows], "o-", label="mass flow (kg/s)")
ax2.plot(speed, [w / 10 for w in power], "s--", label="shaft power / 10 (W)")
ax2.set_xlabel("shaft speed (rev/min)")
ax2.legend()
fig.suptitle("%s: %g s per speed" % (base.name, a.end))
fig.tight_layout()
fig.savefig(a.out, dpi=120)
print("wrote", a.out)
