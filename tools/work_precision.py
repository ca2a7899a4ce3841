#!/usr/bin/python3
"""Work-precision study of the integrators on the flexible pendulum (issue #8).

Case (issue #4's flexible pendulum): `pendulum --E 2.1e8 --elements 8 --t-end 1`, everything else
the scenario's defaults, except --output-dt 0.02 s so that every step size of the built-in
stepper divides the output interval (with the default 0.01 s, dt = 4e-3 s would be cut to
4, 4, 2 ms per interval). IDA interpolates to the output times; only its initial step guess
depends on the first one (measured against 0.01 s: 6e-8 m at rtol 1e-3, identical tips at 1e-6
and 1e-9).

Error: Euclidean norm of the tip position at t_end [m] against a reference IDA run (max order
2, rtol 1e-11). The reference is checked against IDA max order 5 at the same rtol (an independent
error estimate: the dotted line of the plot), IDA at rtol 1e-10, IDA max order 5 at the tightest
sweep tolerance, generalized-alpha at the smallest dt, and the Richardson extrapolation
of the two smallest generalized-alpha steps (second order: r = r_h/2 + (r_h/2 - r_h)/3).
Time: the executable's own integration time (JSON stats.wall_seconds; the wall time of the
process if absent), median of --repeats runs. The repeats are interleaved (one pass over all
settings, then the next), so a burst of load on a shared machine spreads over the settings.

  work_precision.py [--pendulum PATH] [--repeats N] [--no-hht] [--csv FILE] [--markdown FILE]
                    [--plot FILE]

Writes the CSV (one row per setting), a markdown table and a log-log plot of error [m] versus
time [s], one line per method; prints the table and the reference check.
"""
import argparse
import csv
import json
import math
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
CASE = ["--E", "2.1e8", "--elements", "8", "--t-end", "1", "--output-dt", "0.02"]
IDA_RTOLS = ["1e-3", "1e-4", "1e-5", "1e-6", "1e-7", "1e-8", "1e-9"]
ALPHA_DTS = ["4e-3", "2e-3", "1e-3", "5e-4", "2.5e-4", "1.25e-4"]
REFERENCE_RTOL = "1e-11"
CHECK_RTOL = "1e-10"


def settings(with_hht):
    """(method, setting label, pendulum arguments) for every point of the sweep."""
    runs = []
    for order in ("2", "5"):
        for rtol in IDA_RTOLS:
            runs.append((f"IDA, max order {order}", f"rtol {rtol}",
                         ["--integrator", "ida", "--max-order", order, "--rtol", rtol]))
    schemes = [("generalized-α, ρ∞ = 0.8", ["--integrator", "generalized-alpha"])]
    if with_hht:
        schemes.append(("HHT, α = −0.1", ["--integrator", "hht"]))
    for method, args in schemes:
        for dt in ALPHA_DTS:
            runs.append((method, f"dt {dt} s", args + ["--dt", dt]))
    return runs


def run(exe, args, timeout):
    """One pendulum run: (tip [m] or None, steps, Newton iterations, time [s], status)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "run.json"
        start = time.perf_counter()
        try:
            p = subprocess.run([exe, *CASE, *args, "--quiet", "--json", str(out)], capture_output=True, text=True,
                               timeout=timeout)
        except subprocess.TimeoutExpired:
            return None, None, None, time.perf_counter() - start, f"timeout after {timeout} s"
        elapsed = time.perf_counter() - start
        if not out.exists():
            return None, None, None, elapsed, f"exit {p.returncode}: {p.stderr.strip()}"
        d = json.loads(out.read_text())
    stats = d["stats"]
    seconds = stats.get("wall_seconds", elapsed)
    tip = d["final"]["tip_position"] if d["status"] == "success" else None
    status = d["status"] if d["status"] == "success" else f"{d['status']}: {d.get('message', '')}"
    return tip, stats["steps"], stats["newton_iterations"], seconds, status


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def fmt(x, digits=2):
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}e}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--pendulum", default=str(ROOT / "build/scenarios/pendulum"),
                    help="pendulum executable (default build/scenarios/pendulum)")
    ap.add_argument("--repeats", type=int, default=3, help="[-] runs per setting; the median time is reported (default 3)")
    ap.add_argument("--no-hht", action="store_true", help="leave out the HHT sweep (default: included)")
    ap.add_argument("--timeout", type=float, default=600.0, help="[s] limit per run (default 600)")
    ap.add_argument("--csv", default=str(ROOT / "docs/work-precision.csv"), help="CSV output (default docs/work-precision.csv)")
    ap.add_argument("--markdown", default=str(ROOT / "docs/work-precision.md"),
                    help="markdown table output (default docs/work-precision.md)")
    ap.add_argument("--plot", default=str(ROOT / "docs/figures/work_precision.png"),
                    help="plot output (default docs/figures/work_precision.png)")
    opt = ap.parse_args()
    exe = pathlib.Path(opt.pendulum)
    if not exe.is_file():
        sys.exit(f"--pendulum {opt.pendulum}: no such executable (build it first: cmake --build build)")
    if opt.repeats < 1:
        sys.exit(f"--repeats = {opt.repeats}: must be >= 1")

    # Reference and its check runs (one run each: only the tip is used).
    def reference_run(label, args):
        tip, steps, newton, seconds, status = run(exe, args, opt.timeout)
        if tip is None:
            sys.exit(f"{label} failed: {status}")
        print(f"{label}: tip {tip}, {steps} steps, {seconds:.2f} s", file=sys.stderr)
        return tip, steps, seconds

    ref, ref_steps, ref_seconds = reference_run(f"reference IDA rtol {REFERENCE_RTOL}",
                                                ["--integrator", "ida", "--max-order", "2", "--rtol", REFERENCE_RTOL])
    check, _, _ = reference_run(f"check IDA rtol {CHECK_RTOL}",
                                ["--integrator", "ida", "--max-order", "2", "--rtol", CHECK_RTOL])
    check_o5, _, _ = reference_run(f"check IDA max order 5, rtol {REFERENCE_RTOL}",
                                   ["--integrator", "ida", "--max-order", "5", "--rtol", REFERENCE_RTOL])

    # The sweep: interleaved repeats, with the machine's load average before and after.
    load_before = os.getloadavg()[1]
    runs = settings(not opt.no_hht)
    results = [{"tips": [], "times": [], "steps": None, "newton": None, "status": "success"} for _ in runs]
    for k in range(opt.repeats):
        for (method, label, args), r in zip(runs, results):
            if r["status"] != "success":
                continue
            tip, steps, newton, seconds, status = run(exe, args, opt.timeout)
            print(f"pass {k + 1}/{opt.repeats}: {method}, {label}: {seconds:.3f} s, {status}", file=sys.stderr)
            r["status"] = status
            if tip is None:
                continue
            r["tips"].append(tip)
            r["times"].append(seconds)
            r["steps"], r["newton"] = steps, newton

    load_after = os.getloadavg()[1]

    # Rows: error against the reference, median time; a run must repeat its tip exactly.
    rows = []
    for (method, label, _), r in zip(runs, results):
        ok = r["status"] == "success" and r["tips"]
        if ok and any(t != r["tips"][0] for t in r["tips"]):
            print(f"warning: {method}, {label}: tips differ between repeats", file=sys.stderr)
        rows.append({
            "method": method,
            "setting": label,
            "tip_x": r["tips"][0][0] if ok else math.nan,
            "tip_y": r["tips"][0][1] if ok else math.nan,
            "tip_z": r["tips"][0][2] if ok else math.nan,
            "error_m": distance(r["tips"][0], ref) if ok else math.nan,
            "time_median_s": statistics.median(r["times"]) if ok else math.nan,
            "time_min_s": min(r["times"]) if ok else math.nan,
            "time_max_s": max(r["times"]) if ok else math.nan,
            "repeats": len(r["times"]),
            "steps": r["steps"],
            "newton_iterations": r["newton"],
            "status": r["status"],
        })

    # Reference check.
    def tip_of(method, label):
        row = next(x for x in rows if x["method"] == method and x["setting"] == label)
        return None if math.isnan(row["tip_x"]) else [row["tip_x"], row["tip_y"], row["tip_z"]]

    ga = "generalized-α, ρ∞ = 0.8"
    coarse, fine = tip_of(ga, f"dt {ALPHA_DTS[-2]} s"), tip_of(ga, f"dt {ALPHA_DTS[-1]} s")
    o5 = tip_of("IDA, max order 5", f"rtol {IDA_RTOLS[-1]}")
    checks = [(f"IDA max order 5, rtol {REFERENCE_RTOL}", distance(check_o5, ref)),
              (f"IDA max order 2, rtol {CHECK_RTOL}", distance(check, ref))]
    if o5:
        checks.append((f"IDA max order 5, rtol {IDA_RTOLS[-1]}", distance(o5, ref)))
    if fine:
        checks.append((f"generalized-α, dt {ALPHA_DTS[-1]} s", distance(fine, ref)))
    if coarse and fine:
        richardson = [f + (f - c) / 3.0 for c, f in zip(coarse, fine)]
        checks.append((f"generalized-α, Richardson from dt {ALPHA_DTS[-2]} and {ALPHA_DTS[-1]} s",
                       distance(richardson, ref)))

    # CSV.
    pathlib.Path(opt.csv).parent.mkdir(parents=True, exist_ok=True)
    with open(opt.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for row in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})

    # Markdown.
    md = [f"Case: `pendulum {' '.join(CASE)}`; tip error at t = 1 s against IDA (max order 2) at rtol "
          f"{REFERENCE_RTOL} (tip ({ref[0]:.10f}, {ref[1]:.10f}) m, {ref_steps} steps, {ref_seconds:.1f} s); "
          f"time: integration time, median of {opt.repeats} interleaved runs (min–max in brackets); "
          f"5-minute load average {load_before:.1f} before and {load_after:.1f} after the sweep "
          f"on {os.cpu_count()} cores.",
          "",
          "| method | setting | tip error [m] | time [s] | steps | Newton iterations |",
          "|---|---|---|---|---|---|"]
    for row in rows:
        if row["status"] == "success":
            t = f"{row['time_median_s']:.3f} ({row['time_min_s']:.3f}–{row['time_max_s']:.3f})"
            md.append(f"| {row['method']} | {row['setting']} | {fmt(row['error_m'])} | {t} | {row['steps']} | "
                      f"{row['newton_iterations']} |")
        else:
            md.append(f"| {row['method']} | {row['setting']} | {row['status']} | | | |")
    md += ["", "Reference check (distance of the tip from the reference's):", "",
           "| run | distance [m] |", "|---|---|"]
    md += [f"| {label} | {fmt(d)} |" for label, d in checks]
    text = "\n".join(md) + "\n"
    pathlib.Path(opt.markdown).write_text(text)
    print(text)

    # Plot: error versus time, one line per method, each point labelled with its setting.
    fig, ax = plt.subplots(figsize=(7.5, 5))
    markers = {"IDA, max order 2": "o-", "IDA, max order 5": "s-", ga: "^-", "HHT, α = −0.1": "v--"}
    for method in dict.fromkeys(r["method"] for r in rows):
        pts = [r for r in rows if r["method"] == method and r["status"] == "success"]
        ax.plot([r["time_median_s"] for r in pts], [r["error_m"] for r in pts], markers.get(method, "o-"),
                label=method, ms=5)
        if method != "HHT, α = −0.1":
            for r in pts:
                ax.annotate(r["setting"].replace("rtol ", "").replace("dt ", "").replace(" s", ""),
                            (r["time_median_s"], r["error_m"]), fontsize=6, xytext=(3, 3),
                            textcoords="offset points")
    ax.axhline(checks[0][1], color="0.5", ls=":", lw=1,
               label=f"reference uncertainty: order 5 vs 2 at rtol {REFERENCE_RTOL}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"integration time [s] (median of {opt.repeats})")
    ax.set_ylabel("tip position error at t = 1 s [m]")
    ax.set_title("Work–precision: flexible pendulum (E = 2.1e8 Pa, 8 elements)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    pathlib.Path(opt.plot).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(opt.plot, dpi=120)
    print(f"wrote {opt.csv}, {opt.markdown}, {opt.plot}", file=sys.stderr)


if __name__ == "__main__":
    main()
