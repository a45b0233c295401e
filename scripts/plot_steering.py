#!/usr/bin/env python3
"""Lateral force against slip angle: scm's steering sweep against Ishigami et al.'s model.

Runs datasets/scenes/wheel-steering-sweep.json three ways (as shipped, with sidewall
bulldozing and deposition; sidewall bulldozing off, the shear's part alone; sidewall
bulldozing on with deposition off, the soil beside the wheel left at the undisturbed surface)
and computes Ishigami, Miwa, Nagatani and Yoshida's steering model for the same wheel and soil
(Wong-Reece normal stress, the shear split along the heading and the axle, Hegedus' sidewall
term; the same reference as tests/test_steering.cpp). Writes OUT/steering.csv and a plot.

  /usr/bin/python3 scripts/plot_steering.py --out out/steering --plot docs/img/steering-lateral.png
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scm_runs import ROOT, load_scene, run_scene  # noqa: E402


def hegedus(soil, h):
    """Hegedus' bulldozing per unit width of a blade of depth h [m]: D1 (c h + D2 gamma h^2 / 2) [N/m]."""
    phi = math.radians(soil["phi"])
    xc = math.pi / 4 - phi / 2
    cot = 1 / math.tan(xc)
    d1 = cot + math.tan(xc + phi)
    d2 = cot + cot * cot * math.tan(phi)
    return d1 * (soil["c"] * h + d2 * soil["unit_weight"] * h * h / 2)


def ishigami(soil, W, r, b, slip, beta):
    """(lateral shear part, sidewall term) [N] of Ishigami et al.'s model at slip angle beta [rad]."""
    n, K = soil["n"], soil["K"]
    kb = soil["kc"] / b + soil["kphi"]
    tan_phi = math.tan(math.radians(soil["phi"]))
    steps = 2000

    def integrals(tf):
        tm = (0.4 + 0.15 * slip) * tf
        fz = fy = 0.0
        for k in range(steps):
            th, dth = (k + 0.5) * tf / steps, tf / steps
            arg = math.cos(th) - math.cos(tf) if th >= tm else math.cos(tf - th / tm * (tf - tm)) - math.cos(tf)
            sigma = kb * r ** n * max(arg, 0.0) ** n
            strength = soil["c"] + sigma * tan_phi
            jx = r * ((tf - th) - (1 - slip) * (math.sin(tf) - math.sin(th)) * math.cos(beta))
            jy = r * (1 - slip) * (tf - th) * math.tan(beta)
            taux = strength * (1 - math.exp(-max(jx, 0.0) / K))
            tauy = strength * (1 - math.exp(-abs(jy) / K)) * (-1 if beta < 0 else 1)
            fz += r * b * (sigma * math.cos(th) + taux * math.sin(th)) * dth
            fy += r * b * tauy * dth
        return fz, fy

    lo, hi = 1e-4, 1.2
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if integrals(mid)[0] < W:
            lo = mid
        else:
            hi = mid
    tf = 0.5 * (lo + hi)
    fy = integrals(tf)[1]
    side = 0.0
    for k in range(steps):
        th = (k + 0.5) * tf / steps
        h = r * (math.cos(th) - math.cos(tf))
        side += hegedus(soil, h) * (r - h * math.cos(th)) * tf / steps
    if beta == 0:
        side = 0.0
    return fy, math.copysign(side, beta)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scm", default=os.path.join(ROOT, "build", "scm"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "steering"))
    ap.add_argument("--plot", help="PNG to write (needs matplotlib)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    base = load_scene("wheel-steering-sweep")
    import json
    soil = json.load(open(base["soil"]))
    rig = base["rig"]
    W = rig["mass"] * 9.81
    runs = {}
    for tag, options in (("shipped", {}), ("shear_only", {"sidewall_bulldozing": False}),
                         ("no_deposition", {"deposition": False})):
        scene = json.loads(json.dumps(base))
        scene["options"].update(options)
        summary, _, _ = run_scene(args.scm, scene, args.out, tag, "plot_steering.py")
        runs[tag] = summary["steer_sweep"]
    rows = []
    for k, point in enumerate(runs["shipped"]):
        beta = point["slip_angle"]
        shear, side = ishigami(soil, W, rig["radius"], rig["width"], rig["slip"], beta)
        rows.append({"slip_angle_deg": math.degrees(beta),
                     "scm_lateral_N": point["lateral_force"], "scm_sidewall_N": point["sidewall_force"],
                     "scm_shear_only_N": runs["shear_only"][k]["lateral_force"],
                     "scm_no_deposition_N": runs["no_deposition"][k]["lateral_force"],
                     "scm_no_deposition_sidewall_N": runs["no_deposition"][k]["sidewall_force"],
                     "ishigami_shear_N": shear, "ishigami_sidewall_N": side, "ishigami_total_N": shear + side})
    path = os.path.join(args.out, "steering.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("| slip angle [deg] | scm [N] | its side walls [N] | scm, shear only [N] | scm, no deposition [N] | "
          "Ishigami shear [N] | Ishigami total [N] |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %.0f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |" % (
            r["slip_angle_deg"], r["scm_lateral_N"], r["scm_sidewall_N"], r["scm_shear_only_N"],
            r["scm_no_deposition_N"], r["ishigami_shear_N"], r["ishigami_total_N"]))
    print("wrote", path)
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        x = [r["slip_angle_deg"] for r in rows]
        fig, ax = plt.subplots(figsize=(7, 4.5))
        ax.plot(x, [r["scm_lateral_N"] for r in rows], "o-", label="scm, side walls + deposition (shipped)")
        ax.plot(x, [r["scm_no_deposition_N"] for r in rows], "s-", label="scm, side walls, no deposition")
        ax.plot(x, [r["scm_shear_only_N"] for r in rows], "^-", label="scm, shear only")
        ax.plot(x, [r["ishigami_total_N"] for r in rows], "k--", label="Ishigami et al., shear + sidewall")
        ax.plot(x, [r["ishigami_shear_N"] for r in rows], "k:", label="Ishigami et al., shear only")
        ax.set_xlabel("slip angle [deg]")
        ax.set_ylabel("lateral force [N]")
        ax.set_title("Wheel r 0.15 m, b 0.1 m, 100 N, slip 0.2, dry sand, 5 mm")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print("wrote", args.plot)


if __name__ == "__main__":
    main()
