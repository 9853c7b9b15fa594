#!/usr/bin/python3
"""Plot the time series of an Augur run: DIR/series.csv -> DIR/plots.png.

usage: /usr/bin/python3 scripts/plot_run.py RUN_DIR [-o OUT.png]

Panels (each only when its columns exist): energies, potential energy, contact
counts, particle count, mass ledger (mass present = inserted - discharged - lost
when no mass_present_kg column), discharged mass and mass flow per outlet
("outlet.<name>.*", the load cell's reading beside the raw flow), the screw's hold-up
and fill level, one force and one torque panel per wall ("<wall>.force_*",
"<wall>.torque_*"), and the remaining columns grouped by unit.  Units come from the `unit`
attributes in run.h5 when h5py can read it, else from the name suffix.
"""
import argparse
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402

SUFFIX_UNITS = {"J": "J", "N": "N", "N_m": "N m", "Nm": "N m", "kg": "kg", "kg_s": "kg/s", "m": "m",
                "m_s": "m/s", "s": "s", "W": "W", "rad_s": "rad/s", "Pa": "Pa"}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"{path}: empty")
    names = rows[0]
    cols = {n: [] for n in names}
    for r in rows[1:]:
        if len(r) != len(names):
            continue  # a partly written last line
        for n, v in zip(names, r):
            cols[n].append(float(v))
    return names, cols


def read_units(run_dir, names):
    units = {}
    try:
        import h5py
        with h5py.File(os.path.join(run_dir, "run.h5"), "r") as f:
            for n in names:
                if n in f.get("series", {}):
                    u = f["series"][n].attrs.get("unit", "")
                    units[n] = u.decode() if isinstance(u, bytes) else str(u)
    except Exception:
        pass
    for n in names:  # fall back on the SI suffix of the name
        if n not in units:
            units[n] = next((u for s, u in sorted(SUFFIX_UNITS.items(), key=lambda kv: -len(kv[0]))
                             if n.endswith("_" + s)), "")
    return units


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("-o", "--output", help="image path (default RUN_DIR/plots.png)")
    a = ap.parse_args()
    names, cols = read_csv(os.path.join(a.run_dir, "series.csv"))
    units = read_units(a.run_dir, names)
    xname = "time_s" if "time_s" in cols else names[0]
    x = cols[xname]

    panels = []  # (title, [(label, values)], unit)
    used = {xname, "step"}

    def take(title, sel, unit=None):
        sel = [n for n in sel if n not in used]
        if sel:
            used.update(sel)
            panels.append((title, [(n, cols[n]) for n in sel], unit if unit is not None else units[sel[0]]))

    take("Energy", [n for n in names if "energy" in n and "potential" not in n])
    take("Potential energy", [n for n in names if "potential_energy" in n])
    take("Contacts", [n for n in names if n.endswith("contacts")], "1")
    take("Particles", [n for n in names if n in ("particles", "particle_count")], "1")
    ledger = [n for n in names if n.startswith("mass_") and n.endswith("_kg")]
    if ledger:
        curves = [(n, cols[n]) for n in ledger]
        need = ("mass_inserted_kg", "mass_discharged_kg", "mass_lost_kg")
        if all(n in cols for n in need) and "mass_present_kg" not in cols:
            present = [i - d - l for i, d, l in zip(*(cols[n] for n in need))]
            curves.append(("present (inserted - discharged - lost)", present))
        used.update(ledger)
        panels.append(("Mass ledger", curves, "kg"))
    outlets = list(dict.fromkeys(m.group(1) for n in names if (m := re.match(r"^(outlet\.[^.]+)\.", n))))
    for o in outlets:
        take(f"{o} discharged", [n for n in names if n.startswith(o + ".") and n.endswith("_kg")])
        take(f"{o} mass flow", [n for n in names if n.startswith(o + ".") and n.endswith("_kg_s")])
    take("Screw hold-up", [n for n in names if n == "holdup_kg"])
    take("Screw fill level", [n for n in names if n == "fill_level"], "1")
    walls = []
    for n in names:
        m = re.match(r"^(.+)\.(force|torque)", n)
        if m and (m.group(1), m.group(2)) not in walls:
            walls.append((m.group(1), m.group(2)))
    for w, kind in walls:
        take(f"{w} {kind}", [n for n in names if n.startswith(f"{w}.{kind}")])
    for u in dict.fromkeys(units[n] for n in names if n not in used):
        sel = [n for n in names if n not in used and units[n] == u]
        take(sel[0] if len(sel) == 1 else f"other [{u or '-'}]", sel)

    if not panels:
        sys.exit("no columns to plot")
    ncol = 2 if len(panels) > 1 else 1
    nrow = math.ceil(len(panels) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(6.5 * ncol, 3.2 * nrow), sharex=True, squeeze=False)
    xunit = units.get(xname, "")
    for ax, (title, curves, unit) in zip(axes.flat, panels):
        for label, y in curves:
            ax.plot(x[:len(y)], y, label=label, lw=1.2)
        ax.set_title(title)
        ax.set_ylabel(f"{title.split(' [')[0].lower()} [{unit or '-'}]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel(f"{xname} [{xunit or '-'}]")
    for ax in axes.flat[len(panels) - ncol:len(panels)]:
        ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_xlabel(f"{xname} [{xunit or '-'}]")
    fig.suptitle(os.path.basename(os.path.abspath(a.run_dir)))
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.35 / fig.get_figheight()))  # room for the title
    out = a.output or os.path.join(a.run_dir, "plots.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
