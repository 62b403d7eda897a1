#!/usr/bin/env python3
"""Micro from macro: what the contact tables give as a specimen, on the bonded-bar tension scene.

For each water content, `mudcrack run bonded-bar-tension --set loading.water_content_pct=W` pulls a bonded
bar (40 x 10 x 10 mm, the paper's particle size, no gravity) apart, the grips at the preset's pseudo-rate
scaled with the wave speed, 12.5 mm/s x sqrt(E*(W) / E*(21.3 %)) (at a fixed rate the soft, wet bar is
loaded faster against its own wave transit and its load jumps to a rate plateau before any bond yields;
the "quasi-static" column says how much: the load at 1 % of the peak's travel over the peak load), and
this script reads:
  - the assembly's tensile strength (peak load / cross-section, summary.json loading.peak_stress_kpa) against
    the contact strength sigma_t0(W) of the bond table: the contact-to-specimen factor, measured;
  - the assembly's Young's modulus (initial slope of stress against strain, below 30 % of the peak) against
    the contact E*(W);
  - the fracture energy: the work of the load over the grip travel, per unit cross-section [J/m^2];
  - the contact strength that would give the macroscopic target sigma_t,macro(W) = 80 kPa exp(-4.6 LI),
    LI = (W - 26)/101 (docs/parameters.md §3.3), and its factor over the estimated table (the bar preset keeps the estimated tables).
Writes the table into docs/calibration.md (block "micro-from-macro") unless --no-write.

Run with Debian's /usr/bin/python3: /usr/bin/python3 tests/benchmark/micro_from_macro.py [--threads 1]
"""

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_runs as sr  # noqa: E402

WATER_CONTENTS = (21.3, 60, 100, 125, 150)
SETS = ("loading.max_displacement_mm=1.0",)


def macro_strength_kpa(w):
    return 80.0 * math.exp(-4.6 * (w - 26.0) / 101.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mudcrack", help="the mudcrack binary (default: build/bin/mudcrack)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--runs-dir", default=sr.scratch_dir("mudcrack-micro-from-macro"))
    ap.add_argument("--no-write", action="store_true", help="print the table only")
    a = ap.parse_args()
    binary = sr.find_mudcrack(a.mudcrack)
    case = sr.preset_case(binary, "bonded-bar-tension", SETS)
    bond = case["bond"]
    table = lambda name, w: float(np.interp(w, bond[name]["x"], bond[name]["y"]))  # noqa: E731
    g = case["geometry"]
    area = g["width_mm"] * g["height_mm"] * 1e-6
    length = g["length_mm"] * 1e-3

    rows = []
    rate0 = case["loading"]["rate_mm_per_s"]
    for w in WATER_CONTENTS:
        out = os.path.join(a.runs_dir, f"bar-w{w}")
        rate = rate0 * math.sqrt(table("young_modulus_kpa", w) / table("young_modulus_kpa", 21.3))
        sets = SETS + (f"loading.water_content_pct={w}", f"loading.rate_mm_per_s={rate:.6g}")
        sr.run_case(binary, "bonded-bar-tension", out, sets, threads=a.threads)
        run = sr.load_run(out)
        if not sr.ok(run):
            sys.exit(f"error: the bar at w = {w} % did not finish (see {out})")
        load = run["ts"]["load_n"]
        disp = run["ts"]["displacement_mm"] * 1e-3
        peak = int(np.argmax(load))
        early = (load > 0) & (load < 0.3 * load[peak]) & (np.arange(len(load)) < peak)
        stiffness = float(np.sum(disp[early] * load[early]) / np.sum(disp[early] ** 2))
        modulus_kpa = stiffness * length / area / 1e3
        work = float(np.sum(0.5 * (load[1:] + load[:-1]) * np.diff(disp)))
        early_load = float(np.interp(0.01 * disp[peak], disp[: peak + 1], load[: peak + 1]))
        strength = run["summary"]["loading"]["peak_stress_kpa"]
        contact = table("tensile_strength_kpa", w)
        ratio = strength / contact
        target = macro_strength_kpa(w)
        rows.append([f"{w:g}", sr.fmt(contact, 3), sr.fmt(strength, 3), sr.fmt(ratio, 3),
                     sr.fmt(table("young_modulus_kpa", w), 0), sr.fmt(modulus_kpa, 0),
                     sr.fmt(modulus_kpa / table("young_modulus_kpa", w), 2), sr.fmt(table("softening_um", w), 1),
                     sr.fmt(work / area, 3), sr.fmt(target, 3), sr.fmt(target / ratio, 3),
                     sr.fmt(target / ratio / contact, 2), sr.fmt(early_load / load[peak], 3)])
    header = ["w [%]", "contact σt0 [kPa]", "bar σt [kPa]", "bar / contact", "contact E* [kPa]", "bar E [kPa]",
              "bar / contact", "u0 [µm]", "G_f [J/m²]", "macro target σt [kPa]", "contact σt0 for it [kPa]",
              "× the estimated table", "quasi-static: load at 1 % travel / peak"]
    text = sr.md_table(header, rows)
    print(text)
    if not a.no_write:
        sr.replace_block(os.path.join(sr.REPO, "docs", "calibration.md"), "micro-from-macro", text)


if __name__ == "__main__":
    main()
