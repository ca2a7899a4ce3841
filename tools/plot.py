#!/usr/bin/python3
"""Standard figures of the ancfdae scenarios from their JSON/CSV output (matplotlib).

  plot.py clamped_beam OUT.png RUN.json [RUN.json ...]   tip deflection vs elements (Fig. 1),
                                                          one curve per taper, beam theory as a line
  plot.py pendulum OUT.png RUN.csv [RUN.csv ...]         chord angle, tip path, total energy vs time,
                                                          one curve per run (label = file stem)
  plot.py modal OUT.png RUN.json [RUN.json ...]          ours x s against the paper's Table 1
  plot.py slider_crank OUT.png RUN.csv [RUN.csv ...]     slider position and rod midspan deflection
                                                          against the crank angle, one curve per run
"""
import csv
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def clamped_beam(out, files):
    fig, ax = plt.subplots(figsize=(6, 4))
    reference = None
    for f in files:
        d = json.loads(pathlib.Path(f).read_text())
        runs = [r for r in d["runs"] if r["status"] == "converged"]
        n = [r["elements"] for r in runs]
        v = [r["tip_displacement"][1] for r in runs]
        label = f"taper {d['input']['taper']} ({d['input'].get('formulation', 'continuum')})"
        ax.plot(n, v, "o-", label=label)
        reference = d["reference"]
    if reference and reference["model"] != "none":
        ax.axhline(reference["tip_displacement"][1], color="k", ls="--", label=f"beam theory ({reference['model']})")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("number of elements")
    ax.set_ylabel("tip deflection u_y [m]")
    ax.set_title("Clamped tapered beam under an end moment (paper Fig. 1)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def pendulum(out, files):
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for f in files:
        rows = list(csv.DictReader(open(f)))
        t = [float(r["t"]) for r in rows]
        label = pathlib.Path(f).stem
        axes[0].plot(t, [float(r["angle"]) for r in rows], label=label)
        axes[1].plot([float(r["tip_x"]) for r in rows], [float(r["tip_y"]) for r in rows], label=label)
        e0 = float(rows[0]["total_energy"])
        axes[2].plot(t, [float(r["total_energy"]) - e0 for r in rows], label=label)
    axes[0].set(xlabel="t [s]", ylabel="chord angle below horizontal [rad]", title="angle")
    axes[1].set(xlabel="tip x [m]", ylabel="tip y [m]", title="tip path")
    axes[1].set_aspect("equal")
    axes[2].set(xlabel="t [s]", ylabel="E(t) - E(0) [J]", title="total energy")
    for a in axes:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def modal(out, files):
    fig, ax = plt.subplots(figsize=(7, 4))
    for f in files:
        d = json.loads(pathlib.Path(f).read_text())
        rows = d.get("paper_comparison", {}).get("rows", [])
        labels = [f"{r['mode']}\n{r['elements']} el" for r in rows]
        x = range(len(rows))
        ax.plot(x, [r["paper"] for r in rows], "ks", mfc="none", ms=9, label="paper Table 1" if f == files[0] else None)
        ax.plot(x, [r["scaled"] for r in rows], "o", label=f"ours x s, taper {d['input']['taper']}")
        ax.set_xticks(list(x))
        ax.set_xticklabels(labels, fontsize=7, rotation=60)
    ax.set_yscale("log")
    ax.set_ylabel("frequency (paper's unit)")
    ax.set_title("Simply supported tapered beam: paper Table 1")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def slider_crank(out, files):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    for f in files:
        rows = list(csv.DictReader(open(f)))
        turns = [float(r["crank_angle"]) / (2 * 3.141592653589793) for r in rows]
        label = pathlib.Path(f).stem
        top.plot(turns, [float(r["slider_x"]) for r in rows], label=label)
        bottom.plot(turns, [1e3 * float(r["midspan_deflection"]) for r in rows], label=label)
    top.set_ylabel("slider x [m]")
    top.set_title("Flexible slider-crank, crank at 150 rad/s")
    bottom.set_ylabel("rod midspan deflection [mm]")
    bottom.set_xlabel("crank turns")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main(argv):
    kinds = {"clamped_beam": clamped_beam, "pendulum": pendulum, "modal": modal, "slider_crank": slider_crank}
    if len(argv) < 4 or argv[1] not in kinds:
        print(__doc__, file=sys.stderr)
        return 2
    kinds[argv[1]](argv[2], argv[3:])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
