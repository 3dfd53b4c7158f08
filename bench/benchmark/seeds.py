#!/usr/bin/env python3
"""Seed statistics of the cavity benchmark (issue 5 item 1, issue 7 item 3), from finished runs.

  bench/benchmark/seeds.py [--near 40] [--bem CSV] [--sites] [--full RUN ...] [--hybrid RUN ...]

RUN: a run directory holding profile.csv (doline run mode dem or hybrid, method M1-M4), or a
directory with one such run below it (--output DIR of doline run). For each group:
  - per seed and for the mean profile: max |DEM - BEM| of Uy and Ux over |x| <= near, as a
    percentage of the BEM's peak |Uy| and peak |Ux| there (the BEM columns of the runs
    themselves, averaged: bemps = plane-strain equivalents of the measured E, nu; bem2d = the
    2-D pair; bemsec = the secant constants at the cavity's strain, runs of 0e4eb36 on), or of --bem (a bem-bench CSV: x, ux_bem, uy_bem) for the hybrid group;
  - the largest standard error of the mean profile (s / sqrt(n)) over the near field, in the
    same percentages: below it a difference of the mean is not resolved by n seeds;
  - Uy above the cavity (x = 0), mean and sample standard deviation;
  - the gains g = sum(dem bem) / sum(bem^2) of Uy and Ux over the near field (the least-squares
    factor by which the DEM profile is the BEM's: 1 for a DEM that answers as the continuum), per
    run against its own BEM columns, their mean +- standard error over the runs, the gains of the
    mean profile against the mean BEM, and what is left of the mean profile once the
    BEM is scaled by its gain (max |mean - g bem|): a misfit of amplitude (a modulus, a hole that
    closes more) leaves little, one of shape much.
With both groups: the hybrid mean profile against the full-DEM mean (issue 7 item 3), over
the near field and over every common sample, as percentages of the full-DEM runs' BEM peak
|Uy| (bemps) and of the full-DEM mean's own peak |Uy|, with the standard error of the
difference of the two means. Units: mm in the output; the CSVs are in m (x right, y up).
--sites: each full-DEM run's mean over its [void] sites (sites.csv: ux_mean, uy_mean, x relative
to the sites' axes) stands for its profile; the seeds are then averaged as above.
Standard library only (runs with any python3)."""
import argparse
import csv
import glob
import math
import os
import sys


def load(run, sites=False):
    name = "sites.csv" if sites else "profile.csv"
    f = os.path.join(run, name)
    if not os.path.isfile(f):
        hits = glob.glob(os.path.join(run, "*", name))
        if len(hits) != 1:
            sys.exit("%s: no %s (or more than one below it)" % (run, name))
        f = hits[0]
    with open(f) as fh:
        rows = {float(r["x"]): {k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)}
    if sites:  # the sites' mean is the run's DEM profile
        for r in rows.values():
            r["ux_dem"], r["uy_dem"] = r["ux_mean"], r["uy_mean"]
    return f, rows


def mean_of(profiles, xs, col):
    return {x: sum(p[x][col] for p in profiles) / len(profiles) for x in xs}


def se_of(profiles, xs, col, m):
    n = len(profiles)
    if n < 2:
        return {x: 0.0 for x in xs}
    return {x: math.sqrt(sum((p[x][col] - m[x]) ** 2 for p in profiles) / (n - 1) / n) for x in xs}


def worst(a, b, xs):
    return max(abs(a[x] - b[x]) for x in xs if math.isfinite(a[x] - b[x]))


def gain(dem, bem, xs):
    den = sum(bem[x] ** 2 for x in xs)
    return sum(dem[x] * bem[x] for x in xs) / den if den > 0 else float("nan")


def mean_sd(v):
    """Mean and sample standard deviation (0 for a single value)."""
    m = sum(v) / len(v)
    return m, (math.sqrt(sum((u - m) ** 2 for u in v) / (len(v) - 1)) if len(v) > 1 else 0.0)


def group(name, runs, near, pair, bem_csv, sites=False):
    loaded = [load(r, sites) for r in runs]
    profiles = [p for _, p in loaded]
    # samples every run has (the sites' means are NAN where a site's samples leave the box)
    xs = sorted(x for x in set.intersection(*(set(p) for p in profiles))
                if all(math.isfinite(p[x]["uy_dem"]) and math.isfinite(p[x]["ux_dem"]) for p in profiles))
    nf = [x for x in xs if abs(x) <= near + 1e-9]
    if bem_csv:
        with open(bem_csv) as fh:
            ext = {float(r["x"]): r for r in csv.DictReader(fh)}
        bux = {x: float(ext[x]["ux_bem"]) for x in xs}
        buy = {x: float(ext[x]["uy_bem"]) for x in xs}
        label = os.path.basename(bem_csv)
    else:
        bux, buy = mean_of(profiles, xs, "ux_" + pair), mean_of(profiles, xs, "uy_" + pair)
        label = pair
    py = max(abs(buy[x]) for x in nf)
    px = max(abs(bux[x]) for x in nf)
    print("%s: %d runs, near field |x| <= %g m, BEM %s: peak |Uy| %.4f mm, peak |Ux| %.4f mm"
          % (name, len(runs), near, label, 1e3 * py, 1e3 * px))
    gys, gxs = [], []
    for f, p in loaded:
        uy = {x: p[x]["uy_dem"] for x in xs}
        ux = {x: p[x]["ux_dem"] for x in xs}
        # each run's gain against its own BEM columns (its own measured constants), or --bem
        oby = buy if bem_csv else {x: p[x]["uy_" + pair] for x in xs}
        obx = bux if bem_csv else {x: p[x]["ux_" + pair] for x in xs}
        gys.append(gain(uy, oby, nf))
        gxs.append(gain(ux, obx, nf))
        print("  %-60s |dUy| %5.1f %%  |dUx| %5.1f %%  Uy(0) %.4f mm  gain Uy %.3f Ux %.3f"
              % (os.path.dirname(f)[-60:], 100 * worst(uy, buy, nf) / py, 100 * worst(ux, bux, nf) / px,
                 1e3 * p[0.0]["uy_dem"] if 0.0 in p else float("nan"), gys[-1], gxs[-1]))
    my, mx = mean_of(profiles, xs, "uy_dem"), mean_of(profiles, xs, "ux_dem")
    sy, sx = se_of(profiles, xs, "uy_dem", my), se_of(profiles, xs, "ux_dem", mx)
    m0, sd0 = mean_sd([p[0.0]["uy_dem"] for p in profiles if 0.0 in p])
    print("  mean profile: |dUy| %.1f %%, |dUx| %.1f %% (largest standard error %.1f %% / %.1f %%); "
          "Uy(0) %.4f +- %.4f mm (sd)"
          % (100 * worst(my, buy, nf) / py, 100 * worst(mx, bux, nf) / px, 100 * max(sy[x] for x in nf) / py,
             100 * max(sx[x] for x in nf) / px, 1e3 * m0, 1e3 * sd0))
    (gy, ey), (gx, ex) = mean_sd(gys), mean_sd(gxs)
    ey, ex = ey / math.sqrt(len(gys)), ex / math.sqrt(len(gxs))  # standard errors
    gmy, gmx = gain(my, buy, nf), gain(mx, bux, nf)
    print("  gains over the runs: Uy %.3f +- %.3f, Ux %.3f +- %.3f (s.e.); of the mean profile Uy %.3f, Ux %.3f, "
          "leaving max |mean - g bem| %.1f %% / %.1f %% of the BEM peaks"
          % (gy, ey, gx, ex, gmy, gmx, 100 * worst(my, {x: gmy * buy[x] for x in xs}, nf) / py,
             100 * worst(mx, {x: gmx * bux[x] for x in xs}, nf) / px))
    return {"xs": xs, "my": my, "mx": mx, "sy": sy, "sx": sx, "py": py, "px": px}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--near", type=float, default=40.0, help="near field half width, m (issue 5: 40)")
    ap.add_argument("--pair", default="bemps", choices=["bemps", "bem2d", "bemsec"], help="the runs' BEM columns (bemsec: the secant constants at the cavity's strain)")
    ap.add_argument("--bem", help="bem-bench CSV as the hybrid group's BEM (default: the runs' own columns)")
    ap.add_argument("--full", nargs="*", default=[], help="full-DEM runs (mode dem)")
    ap.add_argument("--hybrid", nargs="*", default=[], help="hybrid runs")
    ap.add_argument("--sites", action="store_true", help="full-DEM runs: the mean over their [void] sites (sites.csv)")
    a = ap.parse_args()
    if not a.full and not a.hybrid:
        ap.error("give --full and/or --hybrid runs")
    full = group("full DEM" + (" (mean over sites)" if a.sites else ""), a.full, a.near, a.pair, None, a.sites) if a.full else None
    hyb = group("hybrid", a.hybrid, a.near, a.pair, a.bem) if a.hybrid else None
    if full and hyb:
        xs = sorted(set(full["xs"]) & set(hyb["xs"]))
        own = max(abs(full["my"][x]) for x in xs if abs(x) <= a.near + 1e-9)
        for title, sel in (("near field |x| <= %g m" % a.near, [x for x in xs if abs(x) <= a.near + 1e-9]),
                           ("every common sample (%g to %g m)" % (xs[0], xs[-1]), xs)):
            dy = max(abs(hyb["my"][x] - full["my"][x]) for x in sel)
            dx = max(abs(hyb["mx"][x] - full["mx"][x]) for x in sel)
            se = max(math.hypot(hyb["sy"][x], full["sy"][x]) for x in sel)
            print("hybrid mean vs full-DEM mean, %s: max |dUy| %.4f mm = %.1f %% of the full-DEM BEM peak |Uy| "
                  "(%.1f %% of the full-DEM mean's own peak %.4f mm), max |dUx| %.4f mm = %.1f %% of that peak; "
                  "standard error of the difference up to %.1f %%"
                  % (title, 1e3 * dy, 100 * dy / full["py"], 100 * dy / own, 1e3 * own, 1e3 * dx,
                     100 * dx / full["py"], 100 * se / full["py"]))


if __name__ == "__main__":
    main()
