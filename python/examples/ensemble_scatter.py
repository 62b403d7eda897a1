#!/usr/bin/env python3
"""The scatter between identical samples, from Python: submit an ensemble of a preset (the same case at
N packing seeds) to mudcrackd as one study, follow it to its end, print each metric's mean and sample
standard deviation over the seeds, write the per-seed table as CSV, and plot one metric per seed with its
mean and ±1 sd into a PNG.

    PYTHONPATH=python:build/python /usr/bin/python3 python/examples/ensemble_scatter.py --members 4 \
        --out scatter.png [--csv scatter.csv] [--metric first_macro_crack_w_mean_pct] \
        [--preset demo] [--set stop.end_w_pct=140] [--server HOST:PORT] [--token TOKEN]

Server and token as the CLI finds them (MUDCRACK_SERVER / MUDCRACK_TOKEN or ~/.config/mudcrack/config)
unless given. Needs Debian's python3-grpcio, python3-pandas and python3-matplotlib.
"""
from __future__ import annotations

import argparse
import sys

import matplotlib

matplotlib.use("Agg")  # a file, no display needed
import matplotlib.pyplot as plt  # noqa: E402

import mudcrack  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--preset", default="demo", help="the base case: a preset or a case file (default: demo)")
    ap.add_argument("--members", type=int, default=4, help="packing seeds (default: 4)")
    ap.add_argument("--first-seed", type=int, default=1, help="the first seed (default: 1)")
    ap.add_argument("--metric", default="first_macro_crack_w_mean_pct", help="the metric to plot (a column of the results)")
    ap.add_argument("--out", default="scatter.png", help="PNG to write (default: scatter.png)")
    ap.add_argument("--csv", help="also write the per-seed table (then mean, stddev, min, max, n) as CSV here")
    ap.add_argument("--set", action="append", default=[], metavar="PATH=VALUE", help="override a case field (repeatable)")
    ap.add_argument("--server", help="mudcrackd HOST:PORT")
    ap.add_argument("--token", help="bearer token")
    args = ap.parse_args()
    sets = dict(s.split("=", 1) for s in args.set)

    client = mudcrack.Client(args.server, args.token)
    study = client.submit_study(args.preset, sets, ensemble=args.members, first_seed=args.first_seed)
    print(f"submitted study {study.id}: {study.children_total} children (jobs "
          f"{study.children[0].job.id} … {study.children[-1].job.id})")
    for s in client.watch_study(study):
        print(f"{s.state.name:9} {s.children_done}/{s.children_total} done, {s.children_running} running, "
              f"{s.children_failed} failed", flush=True)
    if s.state is not mudcrack.JobState.SUCCEEDED:
        print(f"study {study.id} ended {s.state.name}", file=sys.stderr)
        return 1

    r = client.study_results(study)
    if args.metric not in r.metrics:
        print(f"--metric {args.metric}: not a column of the results (one of {', '.join(r.metrics)})", file=sys.stderr)
        return 2
    print(r.stats.to_string(float_format=lambda v: f"{v:.4g}"))
    if args.csv:
        print(f"wrote {r.save_csv(args.csv)}")

    t = r.table
    seeds = t["label"].str.removeprefix("seed=").astype(int)
    st = r.stats.loc[args.metric]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(seeds, t[args.metric], "o", label="each seed")
    ax.axhline(st["mean"], color="k", linestyle="--", linewidth=1, label=f"mean {st['mean']:.4g}")
    if st["n"] > 1:
        ax.axhspan(st["mean"] - st["stddev"], st["mean"] + st["stddev"], color="grey", alpha=0.2,
                   label=f"± 1 sd ({st['stddev']:.3g})")
    ax.set_xticks(list(seeds))
    ax.set_xlabel("packing seed")
    ax.set_ylabel(args.metric)
    ax.set_title(f"{args.preset}: {args.members} packings (study {study.id})")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}: {args.metric} = {st['mean']:.4g} ± {st['stddev']:.3g} over {st['n']} seeds")
    return 0


if __name__ == "__main__":
    sys.exit(main())
