"""The command line of sweeps: `ancfdae sweep MODEL.json --param PATH=V1,V2,... --out DIR` (the
ancfdae executable runs `python3 -m ancfdae sweep ...`). Exit 0 when every case succeeded, 3 when
some failed (sweep.csv says which), 2 on bad input (one line naming the option), 130 when
interrupted (the cases done are kept; running the same command again runs the others)."""
import argparse
import os
import sys

from . import BadInput, Model
from .sweeps import parse_values, sweep

EXIT_SUCCESS, EXIT_BAD_INPUT, EXIT_FAILED = 0, 2, 3


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise BadInput(message)


def _parser():
    p = _Parser(prog="ancfdae sweep", description=(
        "Run a model once per case of JSON-path parameter values, in parallel on dask.distributed "
        "(docs/sweeps.md); writes DIR/sweep.csv, one row per case, and one folder per case."))
    p.add_argument("model", metavar="MODEL.json", help="model file")
    p.add_argument("--param", action="append", required=True, metavar="PATH=V1,V2,...",
                   help="a JSON path and its values (JSON or words, comma-separated), such as "
                        "'materials[0].E=1e8,2e8,4e8'; repeatable")
    p.add_argument("--zip", action="store_true",
                   help="take the parameters' values side by side (all lists of one length) instead of every combination")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="output folder: sweep.csv and one folder per case; cases already run to success are not run again")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a dask scheduler to run the cases on, such as tcp://host:8786 (default: a local cluster)")
    p.add_argument("--workers", type=int, metavar="N", help="[-] worker processes of the local cluster (default: the cores)")
    p.add_argument("--retries", type=int, default=1, metavar="K",
                   help="[-] times a case whose worker died is run again (default 1)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def _parameters(settings):
    parameters = {}
    for text in settings:
        path, eq, values = text.partition("=")
        if not eq or not path:
            raise BadInput(f"--param {text}: expected PATH=V1,V2,..., such as materials[0].E=1e8,2e8")
        if path in parameters:
            raise BadInput(f"--param {text}: {path} is given twice")
        parameters[path] = parse_values(values)
    return parameters


def main(argv):
    try:
        args = _parser().parse_args(argv)
        if args.workers is not None and args.workers < 1:
            raise BadInput(f"--workers {args.workers}: must be >= 1")
        if args.retries < 0:
            raise BadInput(f"--retries {args.retries}: must be >= 0")
        if args.workers is not None and args.scheduler:
            raise BadInput("--workers: sets the local cluster's workers; a cluster (--scheduler) has its own")
        model = Model.from_json(args.model)
        parameters = _parameters(args.param)
        client = None
        if args.scheduler:
            from distributed import Client
            try:
                client = Client(args.scheduler, timeout=20)
            except (OSError, TimeoutError) as e:
                raise BadInput(f"--scheduler {args.scheduler}: cannot connect ({e})") from None
        try:
            table = sweep(model, parameters, mode="zip" if args.zip else "grid", client=client, retries=args.retries,
                          progress=not args.quiet and sys.stderr.isatty(), out=args.out, workers=args.workers)
        finally:
            if client is not None:
                client.close()
    except BadInput as e:
        print(f"ancfdae: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("ancfdae: sweep interrupted; the cases done are kept, the same command runs the others",
              file=sys.stderr)
        return 130
    failed = table[table["status"] != "success"]
    print(f"ancfdae: sweep of {len(table)} cases: {len(table) - len(failed)} succeeded, {len(failed)} failed; "
          f"{os.path.join(args.out, 'sweep.csv')}")
    for _, row in failed.iterrows():
        values = ", ".join(f"{p} = {row[p]}" for p in parameters)
        print(f"  case {row['case']} ({values}): {row['status']}: {row['reason']}")
    return EXIT_SUCCESS if failed.empty else EXIT_FAILED


if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] != "sweep":
        print("usage: python3 -m ancfdae sweep MODEL.json --param PATH=V1,V2,... --out DIR [options]", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)
    sys.exit(main(sys.argv[2:]))
