"""Reproduces the paper's three cases through fmpy: CSVs, Figures 4-10, a results table; exit 1 if a claim fails.

Usage: ims-reproduce [--out results] [--master gauss-seidel|jacobi|both] [--docs DIR] [--fmu-dir DIR]
       (from a checkout: .venv/bin/python tools/reproduce.py ...)

Runs Case 1 (C1, C2), Case 2 (C1, C3) and Case 3 (C1, C3) with the FMUs of --fmu-dir (default target/fmu;
build them with `cargo run --release -p fmu-build`) and the controller's default parameters, and writes
  <out>/csv/case{n}_C{m}_{master}.csv   one per run,
  <out>/figures/<master>/fig*.png       Figures 4-10 for each master,
  <out>/results.md                      the results table as Markdown,
and with --docs DIR compact (palette) copies of the figures: DIR/<master>/fig*.png (as in docs/figures).
"""

import argparse
import pathlib
import sys
import textwrap
import time

from . import MASTERS, run
from . import metrics as M
from .cosim import FMU_DIR
from .figures import compact_copy, make_figures


def run_all(master, csv_dir, log=print, fmu_dir=FMU_DIR):
    runs = {}
    for case, modes in M.RUNS.items():
        for mode in modes:
            path = csv_dir / f"case{case}_C{mode}_{master}.csv"
            t0 = time.perf_counter()
            runs[case, mode] = d = run(case, mode=mode, master=master, csv_path=path, fmu_dir=fmu_dir)
            fault = int(d["fault"].max())
            log(
                f"  case {case}  C{mode}  {master:<12s} {len(d['t']):5d} samples  "
                f"{time.perf_counter() - t0:6.2f} s{'  FAULT=' + str(fault) if fault else ''}  -> {path}"
            )
    return runs


def table_rows(results):
    """Rows (case, claim, runs, target, {master: claim}) aligned over the masters."""
    masters = list(results)
    rows = []
    for i, c in enumerate(results[masters[0]]):
        rows.append((c.case, c.name, c.runs, c.target, {m: results[m][i] for m in masters}))
    return masters, rows


TABLE_WIDTH = 120


def fit_table(header, rows, width=TABLE_WIDTH, sep="  "):
    """Lines of a plain-text table no wider than `width`: the widest columns are narrowed and their cells
    wrapped onto several lines (words are not broken unless a single word is wider than its column)."""
    cols = len(header)
    widths = [max(len(str(r[c])) for r in [header] + rows) for c in range(cols)]
    while sum(widths) + len(sep) * (cols - 1) > width and max(widths) > 8:
        widths[widths.index(max(widths))] -= 1
    lines = []
    for k, row in enumerate([header] + rows):
        cells = [textwrap.wrap(str(v), w, break_on_hyphens=False) or [""] for v, w in zip(row, widths)]
        for i in range(max(len(c) for c in cells)):
            lines.append(sep.join(f"{(c[i] if i < len(c) else ''):{w}s}" for c, w in zip(cells, widths)).rstrip())
        if k == 0:
            lines.append("-" * (sum(widths) + len(sep) * (cols - 1)))
    return lines


def print_table(results):
    masters, rows = table_rows(results)
    body = [
        [case, name, runs, target, *(f"{per[m].fmt_value()} {per[m].verdict}" for m in masters)]
        for case, name, runs, target, per in rows
    ]
    for line in fit_table(["case", "claim", "runs", "target", *masters], body):
        print(line)


def markdown_table(results):
    masters, rows = table_rows(results)
    out = [
        "| Case | Claim | Run(s) | Target | " + " | ".join(f"{m}" for m in masters) + " |",
        "|---|---|---|---|" + "---|" * len(masters),
    ]
    for case, name, runs, target, per in rows:
        cells = " | ".join(
            f"{per[m].fmt_value()} **{per[m].verdict}**" if per[m].passed is not None else f"{per[m].fmt_value()}"
            for m in masters
        )
        esc = name.replace("|", "\\|")
        out.append(f"| {case} | {esc} | {runs} | {target} | {cells} |")
    return "\n".join(out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="results", help="output directory (default: results)")
    ap.add_argument(
        "--master", default="both", choices=list(MASTERS) + ["both"], help="co-simulation master (default: both)"
    )
    ap.add_argument(
        "--docs",
        default=None,
        metavar="DIR",
        help="also write compact copies of the figures to DIR/<master>/ (e.g. docs/figures)",
    )
    ap.add_argument("--fmu-dir", default=str(FMU_DIR), help="directory of the packaged FMUs (default target/fmu)")
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out)
    masters = list(MASTERS) if args.master == "both" else [args.master]
    csv_dir = out / "csv"
    results, figures = {}, []
    t_start = time.perf_counter()
    for master in masters:
        print(f"[{master}] running the three cases")
        runs = run_all(master, csv_dir, fmu_dir=pathlib.Path(args.fmu_dir))
        results[master] = M.claims(runs)
        figs = make_figures(runs, out / "figures" / master, f" ({master})")
        figures += figs
        if args.docs:
            figures += [compact_copy(f, pathlib.Path(args.docs) / master / f.name) for f in figs]
    print(f"\nall runs and figures in {time.perf_counter() - t_start:.1f} s\n")
    print_table(results)
    md = [
        "# Reproduction of the paper's three cases",
        "",
        "Generated by `ims-reproduce` (`tools/reproduce.py`); claims and targets are defined in "
        "`tools/ims_cosim/metrics.py`. "
        "TV = total variation (sum of |differences| of the samples) of a chamber pressure over the 0.7 s after a "
        "velocity jump. Pressure margin: C1's pressures must stay at least 0.1 MPa away from the cavitation floor "
        "(0.02 MPa) and from the supply (20 MPa).",
        "",
        markdown_table(results),
    ]
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.md").write_text("\n".join(md))
    print("\nfigures:")
    for f in figures:
        print(f"  {f}")
    print("CSVs:")
    for f in sorted(csv_dir.glob("case*_C*_*.csv")):
        print(f"  {f}")
    print(f"table: {out / 'results.md'}")
    failed = [(m, c) for m in results for c in results[m] if c.passed is False]
    if failed:
        print(f"\n{len(failed)} claim(s) FAILED:")
        for m, c in failed:
            print(f"  [{m}] case {c.case} {c.runs}: {c.name} = {c.fmt_value()} (target {c.target})")
        return 1
    n = sum(c.passed is not None for m in results for c in results[m])
    print(f"\nall {n} claims PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
