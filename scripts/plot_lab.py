#!/usr/bin/python3
"""Plots of an `augur lab` folder.

usage: /usr/bin/python3 scripts/plot_lab.py DIR

Reads DIR/lab.json and writes DIR/lab.png:
  bulk density  the first seed's last state seen from the side (radial distance against
                height), the vessel's wall and rim, struck-off spheres filled and the ones
                above the rim hollow; beside it the bulk density of every seed
  repose        the first seed's heap surface in every sector (the highest sphere top per
                radial bin) with its fitted line; beside it the angle per sector and seed
  shear         phi_z = F_S / F_N against the plate's displacement for every seed, its peak and
                the reading at lab.shear.at_displacement_m; beside it F_S and F_N
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def bulk_density(d, lab, ax, ax2):
    v = lab["vessel"]
    fill = rows(os.path.join(d, "fill.csv"))
    seed = fill[0]["seed"] if fill else None
    pts = [r for r in fill if r["seed"] == seed]
    for struck, style in ((1, dict(c="tab:blue")), (0, dict(facecolors="none", edgecolors="tab:gray"))):
        sel = [r for r in pts if int(r["struck_off"]) == struck]
        # the sphere's marker at its true size: s in points^2 from the radius in data units
        ax.scatter([float(r["radial_m"]) * 1e3 for r in sel], [float(r["height_m"]) * 1e3 for r in sel], s=12, **style,
                   label="struck off (weighed)" if struck else "above the rim or outside")
    R, H = v["radius_m"] * 1e3, v["height_m"] * 1e3
    ax.axvline(R, c="k", lw=1.5)
    ax.axhline(H, c="tab:red", lw=1, ls="--", label="rim: the strike-off")
    ax.set_xlim(0, R * 1.05)
    ax.set_xlabel("distance from the axis (mm)")
    ax.set_ylabel("height above the base (mm)")
    rho = lab["bulk_density_kg_m3"]
    ax.set_title(f"seed {seed}: the bed at rest")
    ax.legend(loc="upper right", fontsize=7)
    runs = lab["runs"]
    ax2.plot([r["seed"] for r in runs], [r["bulk_density_kg_m3"] for r in runs], "o", label="strike-off")
    ax2.plot([r["seed"] for r in runs], [r["bulk_density_by_volume_kg_m3"] for r in runs], "s", mfc="none",
             label="by volume (caps below the rim)")
    ax2.axhline(rho["mean"], c="tab:blue", lw=1)
    if rho["standard_error"] is not None:
        ax2.axhspan(rho["mean"] - rho["standard_error"], rho["mean"] + rho["standard_error"], color="tab:blue", alpha=0.15)
    ax2.set_xlabel("seed")
    ax2.set_ylabel("bulk density (kg/m$^3$)")
    err = f" ± {rho['standard_error']:.2f}" if rho["standard_error"] is not None else ""
    ax2.set_title(f"bulk density {rho['mean']:.2f}{err} kg/m$^3$ ({rho['seeds']} seeds)")
    ax2.legend(fontsize=7)


def repose(d, lab, ax, ax2):
    prof = rows(os.path.join(d, "profile.csv"))
    seed = prof[0]["seed"] if prof else None
    sectors = sorted({int(r["sector"]) for r in prof if r["seed"] == seed})
    cmap = plt.get_cmap("viridis")
    for k in sectors:
        pts = [r for r in prof if r["seed"] == seed and int(r["sector"]) == k]
        c = cmap(k / max(1, len(sectors) - 1))
        ax.plot([float(r["r_m"]) * 1e3 for r in pts], [float(r["top_m"]) * 1e3 for r in pts], ".", c=c, ms=4)
        fit = [(float(r["r_m"]) * 1e3, float(r["fit_top_m"]) * 1e3) for r in pts if r["fit_top_m"] not in ("", "nan")]
        if fit:
            ax.plot([p[0] for p in fit], [p[1] for p in fit], "-", c=c, lw=0.8)
    ax.set_xlabel("distance from the heap's axis (mm)")
    ax.set_ylabel("surface height above the base (mm)")
    ax.set_aspect("equal")
    ax.set_title(f"seed {seed}: the surface of {len(sectors)} sectors, fitted")
    for r in lab["runs"]:
        az = [0.5 * (s["azimuth_from_rad"] + s["azimuth_to_rad"]) * 180 / math.pi for s in r["sectors"] if s["fitted"]]
        an = [s["angle_deg"] for s in r["sectors"] if s["fitted"]]
        ax2.plot(az, an, "o-", ms=3, lw=0.7, label=f"seed {r['seed']}: {r['angle_deg']:.2f}°")
    a = lab["angle_deg"]
    err = f" ± {a['standard_error']:.2f}" if a["standard_error"] is not None else ""
    ax2.axhline(a["mean"], c="k", lw=1)
    ax2.set_xlabel("azimuth (deg)")
    ax2.set_ylabel("angle of repose (deg)")
    ax2.set_title(f"angle {a['mean']:.2f}{err}° ({a['seeds']} seeds)")
    ax2.legend(fontsize=7)


def shear(d, lab, ax, ax2):
    curve = rows(os.path.join(d, "shear.csv"))
    box = lab["box"]
    for r in lab["runs"]:
        pts = [c for c in curve if int(c["seed"]) == r["seed"]]
        u = [float(c["displacement_m"]) * 1e3 for c in pts]
        line, = ax.plot(u, [float(c["phi"]) for c in pts], lw=1, label=f"seed {r['seed']}")
        ax.plot([r["peak_at_m"] * 1e3], [r["peak_phi"]], "^", c=line.get_color())
        ax.plot([box["at_displacement_m"] * 1e3], [r["phi_at"]], "o", c=line.get_color())
        ax2.plot(u, [float(c["shear_force_N"]) for c in pts], lw=0.8, c=line.get_color())
        ax2.plot(u, [float(c["normal_force_N"]) for c in pts], lw=0.8, ls="--", c=line.get_color())
    ax.axvline(box["at_displacement_m"] * 1e3, c="gray", lw=0.8, ls=":")
    p, a = lab["peak_phi"], lab["phi_at"]
    err = lambda s: f" ± {s['standard_error']:.3f}" if s["standard_error"] is not None else ""
    ax.set_title(f"phi_z: peak {p['mean']:.3f}{err(p)}, at {box['at_displacement_m'] * 1e3:.0f} mm {a['mean']:.3f}{err(a)}")
    ax.set_xlabel("plate displacement (mm)")
    ax.set_ylabel("outer friction F_S / F_N")
    ax.legend(fontsize=7)
    ax2.set_xlabel("plate displacement (mm)")
    ax2.set_ylabel("force on the plate (N): F_S solid, F_N dashed")
    ax2.set_title(f"load {box['load_N']:.0f} N on {box['area_m2'] * 1e6:.0f} mm$^2$; "
                  f"mean normal stress {lab['normal_stress_Pa']['mean'] / 1e3:.0f} kPa")


def main(d):
    with open(os.path.join(d, "lab.json")) as f:
        lab = json.load(f)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    {"bulk_density": bulk_density, "repose": repose, "shear": shear}[lab["test"]](d, lab, ax, ax2)
    fig.suptitle(f"augur lab {lab['test'].replace('_', '-')}: {lab['scenario']}", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "lab.png"), dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
