#!/usr/bin/env python3
"""A notebook's worth of mudcrack from Python: submit the `demo` preset to mudcrackd, follow it to its
end, and plot its water content w(t) (mean, top and bottom halves) and micro-cracks (soil–soil and
soil–mould bonds broken, and the breaks by mode) against time, into a PNG.

    PYTHONPATH=python:build/python /usr/bin/python3 python/examples/demo_plot.py --out demo.png \
        [--set stop.end_w_pct=140] [--server HOST:PORT] [--token TOKEN]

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
    ap.add_argument("--out", default="demo.png", help="PNG to write (default: demo.png)")
    ap.add_argument("--set", action="append", default=[], metavar="PATH=VALUE", help="override a case field (repeatable)")
    ap.add_argument("--server", help="mudcrackd HOST:PORT")
    ap.add_argument("--token", help="bearer token")
    args = ap.parse_args()
    sets = dict(s.split("=", 1) for s in args.set)

    client = mudcrack.Client(args.server, args.token)
    job = client.submit("demo", sets)
    print(f"submitted job {job.id} ({job.scene}, preset {job.preset})")
    for j in client.watch(job):
        p = j.progress
        print(f"\r{j.state.name:9} {p.fraction:6.1%}  t {p.time_h:.3f} h  w {p.w_mean_pct:6.2f} %  "
              f"micro-cracks {p.microcracks_soil_soil + p.microcracks_soil_boundary:5d}  blocks {p.blocks}",
              end="", flush=True)
    print()
    if j.state is not mudcrack.JobState.SUCCEEDED:
        print(f"job {job.id} ended {j.state.name}: {j.error}", file=sys.stderr)
        return 1

    r = client.results(job, max_breaks=100000)
    s, b = r.series, r.breaks
    fig, (ax_w, ax_c) = plt.subplots(2, 1, sharex=True, figsize=(7, 7))
    for col, label in (("w_mean_pct", "mean"), ("w_top_pct", "top half"), ("w_bottom_pct", "bottom half")):
        ax_w.plot(s["time_h"], s[col], label=label)
    ax_w.set_ylabel("water content w [%]")
    ax_w.legend()
    ax_w.set_title(f"mudcrack demo, job {job.id}: {r.summary['particles']} particles, "
                   f"{r.crack_history['max_blocks']} blocks at most")
    ax_c.plot(s["time_h"], s["microcracks_soil_soil"], label="soil–soil")
    ax_c.plot(s["time_h"], s["microcracks_soil_boundary"], label="soil–mould")
    for mode, style in (("tensile", ":"), ("shear", "-."), ("mixed", "--")):
        t = b.loc[b["mode"] == mode, "time_h"]
        if len(t):
            ax_c.step(t, range(1, len(t) + 1), where="post", linestyle=style, label=f"{mode} (all types)")
    first = r.crack_history["first_macro_crack"]
    if first is not None:
        ax_c.axvline(first["time_h"], color="grey", linewidth=0.8)
        ax_c.annotate(f"first macro-crack\nw {first['w_mean_pct']:.1f} %", (first["time_h"], 0),
                      xytext=(4, 10), textcoords="offset points", fontsize=8, color="grey")
    ax_c.set_xlabel("time [h]")
    ax_c.set_ylabel("micro-cracks [count]")
    ax_c.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}: {len(s)} samples, {r.breaks_total} micro-cracks "
          f"({r.cracks['tensile']} tensile, {r.cracks['shear']} shear, {r.cracks['mixed']} mixed)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
