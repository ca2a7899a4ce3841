#!/usr/bin/python3
"""Figures from the CSV and JSON output of ancfdae (matplotlib).

Any CSV that `ancfdae run` or a scenario writes, columns chosen by name:

  plot.py columns OUT.png --y NAME[,NAME...] [--x NAME] FILE.csv [FILE.csv ...]

  --y   columns to plot, one panel each; a probe's name stands for all its columns
        (tip -> tip_x, tip_y, tip_z); several files are overlaid (label: the file's folder
        and name)
  --x   the x axis (default: the first column, t or load_factor)
  Units in the axis labels come from the probe types of the model file that the run's
  summary.json (next to the CSV) names, else from the column names.

The standard figures of the scenarios:

  plot.py clamped_beam OUT.png RUN.json [RUN.json ...]   tip deflection vs elements (Fig. 1),
                                                          one curve per taper, beam theory as a line
  plot.py pendulum OUT.png RUN.csv [RUN.csv ...]         chord angle, tip path, total energy vs time,
                                                          one curve per run (label = file stem)
  plot.py modal OUT.png RUN.json [RUN.json ...]          ours x s against the paper's Table 1
  plot.py slider_crank OUT.png RUN.csv [RUN.csv ...]     slider position and rod midspan deflection
                                                          against the crank angle, one curve per run
  plot.py bent_cantilever OUT.png RUN.json [RUN.json ...]  tip position against the load, one curve
                                                          per mesh and formulation, published points
  plot.py spin_up OUT.png RUN.csv [RUN.csv ...]          hub angle, tip transverse and axial
                                                          displacement against time, one curve per run

Exit 2 with one line on stderr for a missing file or an unknown column.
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


def bent_cantilever(out, files):
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    published = {}
    for f in files:
        d = json.loads(pathlib.Path(f).read_text())
        formulation = d["input"]["formulation"]
        for n in sorted({r["elements"] for r in d["runs"]}):
            runs = sorted((r for r in d["runs"] if r["elements"] == n and r["status"] == "converged"),
                          key=lambda r: r["load"])
            for k, a in enumerate(axes):
                a.plot([r["load"] for r in runs], [r["tip_position"][k] for r in runs], "o-",
                       label=f"{n} el, {formulation}")
        for p in d["published"]:
            published[p["source"]] = p
    for p, marker in zip(published.values(), "sD^v"):
        for k, a in enumerate(axes):
            a.plot([p["load"]], [p["tip_position"][k]], marker, color="k", mfc="none", ms=9, label=p["source"])
    for k, a in enumerate(axes):
        a.set(xlabel="tip force P [lb]", ylabel=f"tip {'xyz'[k]} [in]", title=f"tip {'xyz'[k]}")
        a.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("45-degree bend (Bathe and Bolourchi) under an out-of-plane tip force")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def spin_up(out, files):
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for f in files:
        rows = list(csv.DictReader(open(f)))
        t = [float(r["t"]) for r in rows]
        label = pathlib.Path(f).stem
        axes[0].plot(t, [float(r["hub_angle"]) for r in rows], label=label)
        axes[1].plot(t, [float(r["tip_transverse"]) for r in rows], label=label)
        axes[2].plot(t, [1e3 * float(r["tip_axial"]) for r in rows], label=label)
    axes[0].set_ylabel("hub angle [rad]")
    axes[0].set_title("Spin-up of a flexible beam (w_s = 4 rad/s, T_s = 15 s)")
    axes[1].set_ylabel("tip transverse [m]")
    axes[2].set_ylabel("tip axial [mm]")
    axes[2].set_xlabel("t [s]")
    for a in axes:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


# Units of a probe type's columns (docs/model-format.md, probes), by column suffix where the type
# alone does not decide.
PROBE_UNITS = {
    "position": "m", "displacement": "m", "velocity": "m/s", "rotation": "rad", "angle": "rad",
    "energy": "J", "multipliers": "N or N m",
    "reaction": {"fx": "N", "fy": "N", "fz": "N", "mx": "N m", "my": "N m", "mz": "N m"},
    "driver": {"torque": "N m", "force": "N"},
}
# Units of the columns the scenarios and the runner write, by name or suffix.
COLUMN_UNITS = {
    "t": "s", "load_factor": "-", "hub_angle": "rad", "crank_angle": "rad", "rod_angle": "rad",
    "angle": "rad", "tip_axial": "m", "tip_transverse": "m", "slider_x": "m", "slider_v": "m/s",
    "midspan_deflection": "m", "kinetic": "J", "elastic": "J", "potential": "J", "total_energy": "J",
    "driver_torque": "N m", "phi_max": "m", "load": "lb", "elements": "-",
}
SUFFIX_UNITS = {"_rad": "rad", "_torque": "N m", "_force": "N", "_kinetic": "J", "_potential": "J",
                "_elastic": "J", "_total": "J", "_fx": "N", "_fy": "N", "_fz": "N", "_mx": "N m",
                "_my": "N m", "_mz": "N m"}


def probe_types(csv_path):
    """Probe name -> type from the model file that the summary next to csv_path names."""
    summary = pathlib.Path(csv_path).with_name("summary.json")
    try:
        model = pathlib.Path(json.loads(summary.read_text())["model"])
        if not model.is_absolute() and not model.exists():
            model = summary.parent / model
        probes = json.loads(model.read_text()).get("outputs", {}).get("probes", [])
    except (OSError, KeyError, ValueError, TypeError):
        return {}
    return {p.get("name", p["type"]): p["type"] for p in probes if "type" in p}


def probe_of(column, types):
    """The probe whose column this is: the longest probe name followed by "_" (block_velocity_x
    belongs to block_velocity, not block), else the part before the last "_"."""
    names = [n for n in types if column.startswith(n + "_")]
    if names:
        return max(names, key=len)
    return column.rsplit("_", 1)[0] if "_" in column else None


def unit_of(column, types):
    probe = probe_of(column, types)
    if probe in types and types[probe] in PROBE_UNITS:
        unit = PROBE_UNITS[types[probe]]
        return unit.get(column[len(probe) + 1:], "") if isinstance(unit, dict) else unit
    if column in COLUMN_UNITS:
        return COLUMN_UNITS[column]
    for suffix, unit in SUFFIX_UNITS.items():
        if column.endswith(suffix):
            return unit
    return ""


def label_of(column, types):
    unit = unit_of(column, types)
    return f"{column} [{unit}]" if unit else column


def number(cell):
    """A CSV cell as a number; an empty one (no value) as NaN."""
    return float(cell) if cell.strip() else float("nan")


def read_columns(path):
    """Header and columns as text; the plotted columns are converted with number()."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty")
    header = rows[0]
    return header, {name: [r[i] for r in rows[1:] if len(r) == len(header)] for i, name in enumerate(header)}


def columns(out, args):
    x, ys, files = None, None, []
    i = 0
    while i < len(args):
        if args[i] in ("--x", "--y"):
            if i + 1 >= len(args):
                raise ValueError(f"{args[i]}: needs a column name")
            if args[i] == "--x":
                x = args[i + 1]
            else:
                ys = [y for y in args[i + 1].split(",") if y]
            i += 2
        else:
            files.append(args[i])
            i += 1
    if not ys:
        raise ValueError("--y: give the columns to plot (names or probe names)")
    if not files:
        raise ValueError("give at least one CSV file")
    data = []
    for f in files:
        header, cols = read_columns(f)
        types = probe_types(f)
        xc = x or header[0]
        if xc not in cols:
            raise ValueError(f"--x {xc}: no such column in {f} (columns: {', '.join(header)})")
        panels = []
        for y in ys:
            chosen = [y] if y in cols else [c for c in header if probe_of(c, types) == y]
            if not chosen:
                raise ValueError(f"--y {y}: no such column or probe in {f} (columns: {', '.join(header)})")
            panels.append(chosen)
        data.append((f, xc, cols, panels, types))
    fig, axes = plt.subplots(len(ys), 1, figsize=(7, 2.6 * len(ys) + 0.6), sharex=True, squeeze=False)
    for f, xc, cols, panels, types in data:
        p = pathlib.Path(f)
        tag = f"{p.parent.name}/{p.stem}" if len(files) > 1 else ""
        try:
            x_values = [number(v) for v in cols[xc]]
        except ValueError:
            raise ValueError(f"--x {xc}: not a numeric column in {f}")
        for k, (ax, chosen) in enumerate(zip(axes[:, 0], panels)):
            for c in chosen:
                try:
                    values = [number(v) for v in cols[c]]
                except ValueError:
                    raise ValueError(f"--y {c}: not a numeric column in {f}")
                ax.plot(x_values, values, label=f"{c} {tag}".strip())
            units = {unit_of(c, types) for c in chosen}
            ax.set_ylabel(label_of(chosen[0], types) if len(chosen) == 1 else
                          f"{ys[k]} [{', '.join(sorted(u for u in units if u))}]")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        axes[-1, 0].set_xlabel(label_of(xc, types))
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main(argv):
    kinds = {"clamped_beam": clamped_beam, "pendulum": pendulum, "modal": modal, "slider_crank": slider_crank,
             "bent_cantilever": bent_cantilever, "spin_up": spin_up, "columns": columns}
    if len(argv) < 4 or argv[1] not in kinds:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        kinds[argv[1]](argv[2], argv[3:])
    except (OSError, ValueError, KeyError) as e:
        message = f"no column {e}" if isinstance(e, KeyError) else str(e)
        print(f"plot.py: error: {message}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
