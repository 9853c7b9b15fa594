#!/usr/bin/env python3
"""Angle of repose of a poured heap, fitted all around (issue 10 item 1).

  /usr/bin/python3 docs/validation/repose_heap.py fit RUN_DIR [RUN_DIR ...]
      prints each run's angle: the mean over 16 azimuth sectors of the slope
      of the heap's surface (the highest sphere top per radial bin of one
      mean diameter), fitted by least squares over 0.25-0.85 of the base radius,
      with the spread over the sectors.
  /usr/bin/python3 docs/validation/repose_heap.py sweep [--augur PATH] [--out DIR] [--jobs N]
      runs scenarios/lab/repose_heap.yaml over the rolling laws, mu_r = 0.1
      and 0.3 and mu = 0.2 ... 0.8 with `augur sweep`, fits every case, and
      writes DIR/repose.csv and docs/validation/repose_heap.png.

The base disc's radius is read from the run's summary (walls) or given by --base-radius.
"""
import argparse, csv, json, math, os, subprocess, sys
import h5py
import numpy as np

BASE_RADIUS_M = 0.060   # assets/lab/heap_base_disc_r60mm.stl
SECTORS = 16
FUNNEL_M = 0.070        # the bottom of the inlet region: a heap whose top reaches it was not free


def last_snapshot(run_dir):
    with h5py.File(os.path.join(run_dir, "run.h5"), "r") as f:
        names = sorted(f["particles"].keys())
        s = f["particles"][names[-1]]
        return s["position_m"][:], s["radius_m"][:]


def final_kinetic_energy(run_dir):
    with open(os.path.join(run_dir, "series.csv")) as fh:
        rows = list(csv.DictReader(fh))
    return float(rows[-1]["kinetic_energy_J"])


def fit_angle(run_dir, base_radius_m=BASE_RADIUS_M):
    """(mean angle deg, std over sectors deg, particles on the base, heap height m)"""
    x, r = last_snapshot(run_dir)
    on = (x[:, 2] > -1e-3) & (np.hypot(x[:, 0], x[:, 1]) < base_radius_m + 2 * r.max())
    x, r = x[on], r[on]
    rad = np.hypot(x[:, 0], x[:, 1])
    az = np.arctan2(x[:, 1], x[:, 0])
    top = x[:, 2] + r
    d = 2 * r.mean()
    lo, hi = 0.25 * base_radius_m, 0.85 * base_radius_m
    edges = np.arange(lo, hi + 1e-12, d)
    angles = []
    for s in range(SECTORS):
        a0 = -math.pi + 2 * math.pi * s / SECTORS
        sel = (az >= a0) & (az < a0 + 2 * math.pi / SECTORS)
        rs, zs = [], []
        for b0, b1 in zip(edges[:-1], edges[1:]):
            m = sel & (rad >= b0) & (rad < b1)
            if m.any():
                rs.append(0.5 * (b0 + b1))
                zs.append(top[m].max())
        if len(rs) < 4:
            continue
        slope = np.polyfit(rs, zs, 1)[0]
        angles.append(math.degrees(math.atan(-slope)))
    angles = np.array(angles)
    return angles.mean(), angles.std(ddof=1), int(on.sum()), float(top.max())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("fit")
    f.add_argument("runs", nargs="+")
    f.add_argument("--base-radius", type=float, default=BASE_RADIUS_M)
    s = sub.add_parser("sweep")
    s.add_argument("--augur", default="build/release/app/augur")
    s.add_argument("--out", default="runs/repose_heap")
    s.add_argument("--jobs", type=int, default=1)
    s.add_argument("--laws", default="cdt,edem_rvd,edem_standard,epsd")
    s.add_argument("--mu", default="0.2,0.4,0.6,0.8")
    s.add_argument("--mu-r", default="0.1,0.3")
    s.add_argument("--plot", default="docs/validation/repose_heap.png")
    a = ap.parse_args()
    if a.cmd == "fit":
        for run in a.runs:
            m, sd, n, h = fit_angle(run, a.base_radius)
            print(f"{run}: angle {m:.2f} deg +- {sd:.2f} (16 sectors), {n} spheres on the base, top {1e3*h:.1f} mm")
        return
    rows = []
    for law in a.laws.split(","):
        out = os.path.join(a.out, law)
        cmd = [a.augur, "sweep", "scenarios/lab/repose_heap.yaml", "--out", out, "--jobs", str(a.jobs), "--no-plots",
               "--reuse", "--set", f"contact.rolling={law}",
               "--vary", f"interactions.default.rolling_friction={a.mu_r}",
               "--vary", f"interactions.default.friction={a.mu}"]
        print(" ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)
        with open(os.path.join(out, "sweep.csv")) as fh:
            for row in csv.DictReader(fh):
                case = os.path.join(out, row["case"])
                m, sd, n, h = fit_angle(case)
                rows.append(dict(law=law, mu_r=float(row["interactions.default.rolling_friction"]),
                                 mu=float(row["interactions.default.friction"]), angle_deg=m, spread_deg=sd,
                                 spheres_on_base=n, top_m=h, reached_funnel=int(h > FUNNEL_M - 0.005),
                                 kinetic_energy_J=final_kinetic_energy(case), status=row["status"]))
                print(f"  {law} mu_r {rows[-1]['mu_r']} mu {rows[-1]['mu']}: {m:.2f} +- {sd:.2f} deg, top "
                      f"{1e3 * h:.1f} mm, kinetic energy {rows[-1]['kinetic_energy_J']:.1e} J", flush=True)
    with open(os.path.join(a.out, "repose.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    mu_rs = sorted({r["mu_r"] for r in rows})
    for ax, mr in zip(axes, mu_rs):
        for law in a.laws.split(","):
            pts = sorted((r["mu"], r["angle_deg"], r["spread_deg"], r["reached_funnel"]) for r in rows
                         if r["law"] == law and r["mu_r"] == mr)
            line = ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], marker="o",
                               capsize=3, label=law)
            blocked = [p for p in pts if p[3]]
            if blocked:  # open markers: the heap grew up to the funnel
                ax.plot([p[0] for p in blocked], [p[1] for p in blocked], "o", ms=11, mfc="none",
                        color=line[0].get_color())
        ax.text(0.02, 0.97, "circled: heap grew up to the funnel", transform=ax.transAxes, va="top", fontsize=8)
        ax.set_title(f"mu_r = {mr}")
        ax.set_xlabel("particle-particle and particle-base friction mu")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("angle of repose (deg), 16-sector mean +- spread")
    axes[0].legend()
    fig.suptitle("Heap poured onto a 60 mm disc (scenarios/lab/repose_heap.yaml), one seed")
    fig.tight_layout()
    fig.savefig(a.plot, dpi=120)
    print("wrote", os.path.join(a.out, "repose.csv"), "and", a.plot)


if __name__ == "__main__":
    main()
