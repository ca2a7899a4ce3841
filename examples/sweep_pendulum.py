"""A sweep of the tapered pendulum (examples/pendulum.json) over Young's modulus, on all cores:
how the tip's deflection at the end of the swing depends on the beam's stiffness.

    PYTHONPATH=build/python /usr/bin/python3 examples/sweep_pendulum.py --out sweep
    PYTHONPATH=build/python /usr/bin/python3 examples/sweep_pendulum.py --scheduler tcp://host:8786

writes sweep/sweep.csv (one row per case) and sweep/case_NNNN/ (each case's model, summary,
CSV and HDF5 trajectory), and plots the tip's last position against E into sweep/tip.png.
"""
import argparse
import os

import ancfdae


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="sweep", help="output folder (default sweep)")
    p.add_argument("--t-end", type=float, default=2.0, help="[s] end of each run (default 2)")
    p.add_argument("--workers", type=int, help="worker processes of the local cluster (default: the cores)")
    p.add_argument("--scheduler", help="a dask scheduler, such as tcp://host:8786 (default: a local cluster)")
    args = p.parse_args()

    here = os.path.dirname(os.path.abspath(__file__))
    model = ancfdae.Model.from_json(os.path.join(here, "pendulum.json")).with_overrides({"analysis.t_end": args.t_end})
    moduli = [1e8 * 2 ** k for k in range(8)]  # [Pa] 1e8 ... 1.28e10
    client = None
    if args.scheduler:
        from distributed import Client
        client = Client(args.scheduler)
    table = ancfdae.sweep(model, {"materials[0].E": moduli}, client=client, workers=args.workers, out=args.out)
    print(table[["case", "materials[0].E", "status", "tip_x", "tip_y", "wall_seconds"]].to_string(index=False))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.semilogx(table["materials[0].E"], table["tip_y"], "o-")
    ax.set_xlabel("E [Pa]")
    ax.set_ylabel(f"tip y at t = {args.t_end:g} s [m]")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "tip.png"), dpi=120)
    return 0 if (table["status"] == "success").all() else 3


if __name__ == "__main__":
    raise SystemExit(main())
