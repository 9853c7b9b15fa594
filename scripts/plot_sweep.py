#!/usr/bin/python3
"""Plots of an `augur sweep` folder: mass flow and power against shaft speed.

usage: /usr/bin/python3 scripts/plot_sweep.py DIR

Reads DIR/sweep.json (written with DIR/sweep.csv by augur sweep) and writes
DIR/mass_flow_vs_speed.png and DIR/power_vs_speed.png (screw shaft, material and
electrical power): the measured mean shaft speed on the x axis, one line per value
of the other varied key (the paper's
Figs. 12-13 for --vary screw.rpm=... --vary screw.pitch_m=...).  Cases that did not
complete are left out.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(d):
    with open(os.path.join(d, "sweep.json")) as f:
        sweep = json.load(f)
    keys = [v["key"] for v in sweep["varied"]]
    speed_key = next((k for k in keys if k == "screw.rpm" or k.endswith("rpm")), keys[0])
    other = [k for k in keys if k != speed_key]
    rows = [r for r in sweep["cases"] if r["status"] == "completed" and r.get("shaft_speed_rpm") is not None]

    def label(r):
        return ", ".join("%s = %g" % (k, r[k]) for k in other) or sweep["scenario"]

    groups = {}
    for r in rows:
        groups.setdefault(label(r), []).append(r)
    plots = [("mass_flow_vs_speed.png", "mass flow (kg/h)", [("mass_flow_kg_s", 3600.0, "")]),
             ("power_vs_speed.png", "power (W)", [("shaft_power_W", 1.0, "screw shaft"),
                                                 ("material_power_W", 1.0, "into the material"),
                                                 ("electrical_power_W", 1.0, "electrical")])]
    styles = {"": "o-", "screw shaft": "o-", "into the material": "^:", "electrical": "s--"}
    for name, ylabel, series in plots:
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for i, (g, rs) in enumerate(sorted(groups.items())):
            rs = sorted(rs, key=lambda r: r["shaft_speed_rpm"])
            for col, scale, what in series:
                pts = [(r["shaft_speed_rpm"], r[col] * scale) for r in rs if r.get(col) is not None]
                if not pts:
                    continue
                x, y = zip(*pts)
                ax.plot(x, y, styles[what], color="C%d" % i, label=(g + (" (" + what + ")" if what else "")))
        ax.set_xlabel("shaft speed (rpm)")
        ax.set_ylabel(ylabel)
        ax.set_title(os.path.basename(sweep["scenario"]))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(d, name), dpi=110)
        plt.close(fig)
        print("wrote", os.path.join(d, name))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
