"""Runs a campaign of closed-loop co-simulations from a TOML spec; writes DIR/runs.parquet (one row per run).

Usage: ims-campaign SPEC.toml --out DIR [--workers N] [--scheduler ADDRESS [--tls-ca-file F --tls-cert F
                    --tls-key F]] [--runner native|fmpy] [--fmu-dir DIR] [--batch N]
       (from a checkout: .venv/bin/python tools/campaign.py ...)

The spec (docs/campaigns.md, examples in campaigns/): [experiment] case, master, step, stop, runs, seed,
window; [plant], [controller], [sensor] entries as fixed values, { uniform = [low, high] },
{ normal = [mean, std] } or { values = [...] } (a grid); a `metrics` list. The runs go to a Dask
LocalCluster of N worker processes (default: one per core) or, with --scheduler, to that Dask cluster (tcp://
or tls:// with the --tls-* certificates); the FMUs travel with the tasks, the workers need only the wheel.
A failed run is a row with status "error" and its message; the campaign goes on. Exit 2 on a bad spec.
"""

import argparse
import os
import sys

from . import campaign as C
from . import spec as S
from .backends import RUNNERS


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("spec", help="campaign spec (TOML)")
    ap.add_argument("--out", required=True, help="output directory (runs.parquet, campaign.json)")
    ap.add_argument(
        "--workers",
        type=int,
        default=None,
        help=f"worker processes of the local Dask cluster (default: {os.cpu_count()}, the cores)",
    )
    ap.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="address of a running Dask scheduler, e.g. tcp://10.0.0.5:8786 or tls://10.0.0.5:8786 "
        "(default: a local cluster)",
    )
    ap.add_argument(
        "--tls-ca-file",
        default=None,
        metavar="FILE",
        help="with a tls:// scheduler: the CA certificate that signed the cluster's certificates",
    )
    ap.add_argument(
        "--tls-cert", default=None, metavar="FILE", help="with a tls:// scheduler: this client's certificate"
    )
    ap.add_argument("--tls-key", default=None, metavar="FILE", help="with a tls:// scheduler: its private key")
    ap.add_argument(
        "--runner",
        default="native",
        choices=RUNNERS,
        help="native: the ims-runner binary (default); fmpy: the ims_cosim harness",
    )
    ap.add_argument("--fmu-dir", default=str(C.FMU_DIR), help="directory of the packaged FMUs (default: target/fmu)")
    ap.add_argument("--batch", type=int, default=None, help="runs per Dask task (default: automatic, <= 50)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        ap.error("--workers must be >= 1")
    if args.batch is not None and args.batch < 1:
        ap.error("--batch must be >= 1")
    tls = (args.tls_ca_file, args.tls_cert, args.tls_key)
    if any(tls) and not args.scheduler:
        ap.error("--tls-* options need --scheduler tls://HOST:PORT")
    try:
        sec = C.security(*tls)
    except ValueError as e:
        ap.error(str(e))
    try:
        spec = S.load(args.spec, args.fmu_dir)
    except (S.SpecError, OSError) as e:
        print(f"campaign: bad spec {args.spec}: {e}", file=sys.stderr)
        return 2
    table = C.execute(
        spec,
        args.out,
        runner=args.runner,
        workers=args.workers,
        scheduler=args.scheduler,
        fmu_dir=args.fmu_dir,
        batch_size=args.batch,
        progress=not args.no_progress,
        sec=sec,
    )
    for line in C.summary(table, spec.metrics):
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
