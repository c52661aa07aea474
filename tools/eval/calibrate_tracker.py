#!/usr/bin/env python3
"""Fits the feature tracker's per-frame sigma model (tracker.* in config/etde.yaml,
core/include/etde/feature_tracker.h) to the frames of a training suite.

    build/bin/etde-eval tracker_training --frames-csv train.csv -j 2
    tools/eval/calibrate_tracker.py train.csv

For each kind (elbow, tee) and parameter (theta, radius, distance, length), over the approach
frames classified right whose per-frame estimate of the parameter is known, at least
--min-distance (0.5 m) before the feature (nearer, from S_E - 0.5 m on, the per-frame
estimates degrade in a way a + b d + c x does not follow; the tracker is scored at 1.0 m):
  e     the signed error (theta in degrees; radius and length relative to the estimate, as the
        model is: sigma_R = R (a + b d); distance in metres);
  d     the frame's distance to the feature: its measured dx when known, else the true one;
  x     the visible extent beyond the far point, 1 m / (e + 0.05 m), e = etde_far_m - (dx +
        sqrt(r^2 + 2 R r)) for an elbow, etde_far_m - (dx + 2 r_B) for a tee, 0 when dx or the
        radius is unknown (as FeatureTracker computes it);
  model the estimator's mean error at extent x, m = bias + bias_edge x (for the parameters of
        --bias, default elbow radius, and only with --min-bias-features features or more; 0
        elsewhere: theta has none, dx is kept unbiased), the least squares of e on (1, x) weighted by
        1 / sigma^2 of a first fit of a, b, c; the tracker subtracts it before fusing;
  bias  per feature (case, seed, feature id): the mean of e - m over its frames -- the error
        every frame of that feature shares, which fusing does not average out;
  floor the root mean square of the biases over the features;
  a,b,c the random part r = e - m - bias as sigma = a + b d + c x: least squares of
        sqrt(pi/2) |r| (E|r| = sigma sqrt(2/pi) for a normal r) on (1, d, x), coefficients >= 0
        (a negative one is dropped and the rest refitted), a >= 1 % of the mean.
The per-frame evidence factor g (pose rms residual) multiplies sigma in the tracker; here it is
divided out of |r| first so a and b refer to g = 1.

Step 2 (--tracks RUN.csv --sets SETS): the floors again, so that the tracked parameters'
2-sigma intervals hold 95 % of the errors. RUN.csv is etde-eval --frames-csv of the training
suite run with SETS (the step-1 output line); the track's reported sigma^2 - floor^2 is the
fused variance P of each frame, and per kind and parameter the floor f' is found (bisection)
for which |e| <= 2 sqrt(P + f'^2) on 95 % of the approach frames with a confirmed track whose
true distance lies within --window of --at (where the controller uses the estimate: 1.0 m).

    build/bin/etde-eval tracker_training --frames-csv run.csv $(cat sets.txt)
    tools/eval/calibrate_tracker.py train.csv --tracks run.csv --sets sets.txt

Prints the keys as `--set` arguments and as the YAML of the tracker section. Standard library
only (Debian python3).
"""

import argparse
import csv
import math
import sys
from collections import defaultdict

PARAMS = [("theta", "theta_deg", "deg"), ("radius", "radius_m", "rel"),
          ("distance", "distance_m", "m"), ("length", "length_m", "rel")]


def solve(m, v):
    """Gaussian elimination of the small system m x = v (None when singular)."""
    n = len(v)
    a = [row[:] + [v[i]] for i, row in enumerate(m)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        if abs(a[p][c]) < 1e-15:
            return None
        a[c], a[p] = a[p], a[c]
        for r in range(n):
            if r != c:
                f = a[r][c] / a[c][c]
                a[r] = [x - f * y for x, y in zip(a[r], a[c])]
    return [a[i][n] / a[i][i] for i in range(n)]


def fit(features, ys):
    """Least squares y = a + b d + c x with b, c >= 0; features are (d, x) pairs."""
    active = [0, 1, 2]  # intercept, d, x
    my = sum(ys) / len(ys)
    while True:
        cols = [[1.0, d, x] for d, x in features]
        m = [[sum(c[i] * c[j] for c in cols) for j in active] for i in active]
        v = [sum(c[i] * y for c, y in zip(cols, ys)) for i in active]
        sol = solve(m, v) or [my] + [0.0] * (len(active) - 1)
        coef = dict(zip(active, sol))
        negative = [i for i in active if i != 0 and coef[i] < 0]
        if not negative:
            break
        active.remove(min(negative, key=lambda i: coef[i]))
    a = max(coef.get(0, 0.0), 0.01 * my)
    return a, coef.get(1, 0.0), coef.get(2, 0.0)


def refit_floors(args, out):
    """Step 2: floors for 95 % 2-sigma coverage of the tracked errors near --at."""
    used = {}
    with open(args.sets) as f:
        for token in f.read().split():
            if token.startswith("tracker.") and "_floor_" in token:
                key, value = token[len("tracker."):].split("=")
                used[key] = float(value)
    with open(args.tracks, newline="") as f:
        rows = [r for r in csv.DictReader(f)
                if r["track_confirmed"] == "1" and abs(float(r["true_distance_m"]) - args.at)
                <= args.window]
    for (kind, name), (a, b, c, floor, unit, n, nf, model) in list(out.items()):
        column = dict((p[0], p[1]) for p in PARAMS)[name]
        suffix = "_deg" if unit == "deg" else ("_m" if unit == "m" else "_rel")
        f_used = used.get(f"{kind}_{name}_floor{suffix}")
        if f_used is None:
            continue
        pairs = []  # (|e|, P) in the parameter's unit
        for r in rows:
            if r["kind"] != kind or r["track_" + column] == "":
                continue
            est = float(r["track_" + column])
            truth = float(r["true_" + column])
            sigma = float(r["track_" + column.replace("_deg", "_sigma_deg").replace(
                "_m", "_sigma_m") if name != "theta" else "track_theta_sigma_deg"])
            e = (est - truth + 180.0) % 360.0 - 180.0 if name == "theta" else est - truth
            fu = f_used * (abs(est) if unit == "rel" else 1.0)
            pairs.append((abs(e), max(sigma * sigma - fu * fu, 0.0), abs(est) if unit == "rel"
                          else 1.0))
        if len(pairs) < 10:
            continue

        def coverage(fl):
            return sum(e <= 2 * math.sqrt(p + (fl * s) ** 2) for e, p, s in pairs) / len(pairs)

        lo, hi = 0.0, max(10 * f_used, 1e-6)
        while coverage(hi) < 0.95 and hi < 1e3:
            hi *= 2
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if coverage(mid) < 0.95 else (lo, mid)
        print(f"# {kind} {name}: floor {f_used:.4g} -> {hi:.4g} ({len(pairs)} tracked frames, "
              f"coverage {coverage(f_used):.3f} -> {coverage(hi):.3f})", file=sys.stderr)
        out[(kind, name)] = (a, b, c, hi, unit, n, nf, model)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", help="etde-eval --frames-csv output of the training suite")
    parser.add_argument("--pose-rms-ref", type=float, default=0.01,
                        help="tracker.pose_rms_ref_m the tracker runs with (default 0.01 m)")
    parser.add_argument("--etde-far", type=float, default=2.0,
                        help="bands.etde_far_m the suite ran with (default 2.0 m)")
    parser.add_argument("--min-distance", type=float, default=0.5,
                        help="fit on frames at least this far (true dx, m) from the feature: "
                             "nearer, the per-frame estimates degrade (default 0.5 m)")
    parser.add_argument("--bias", default="elbow_radius",
                        help="comma-separated KIND_PARAMETER (radius or length) to fit a mean "
                             "error for (default elbow_radius: the tees' r_B mean error on the "
                             "training suite did not carry over to other tees, docs/results.md)")
    parser.add_argument("--min-bias-features", type=int, default=5,
                        help="fit the mean error model only on at least this many features "
                             "(default 5; fewer: no bias model)")
    parser.add_argument("--tracks", help="step 2: etde-eval --frames-csv of a run with --sets")
    parser.add_argument("--sets", help="step 2: the file with the --set line that run used")
    parser.add_argument("--at", type=float, default=1.0, help="step 2: distance (m), default 1")
    parser.add_argument("--window", type=float, default=0.2,
                        help="step 2: +- this around --at (m), default 0.2")
    args = parser.parse_args()

    rows = []
    with open(args.csv, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["classified"] == "1"
                and float(r["true_distance_m"]) >= args.min_distance]
    if not rows:
        sys.exit(f"calibrate_tracker: {args.csv}: no classified approach frames")

    out = {}
    for kind in ("elbow", "tee"):
        for name, column, unit in PARAMS:
            samples = []  # (feature key, d, e, g)
            for r in rows:
                if r["kind"] != kind or r[column] == "":
                    continue
                est = float(r[column])
                truth = float(r["true_" + column])
                if name == "theta":
                    e = (est - truth + 180.0) % 360.0 - 180.0
                elif unit == "rel":
                    e = (est - truth) / est
                else:
                    e = est - truth
                d = float(r["distance_m"]) if r["distance_m"] else float(r["true_distance_m"])
                g = math.sqrt(1.0 + (float(r["pose_rms_m"]) / args.pose_rms_ref) ** 2)
                extent = 0.0
                if r["distance_m"] and r["radius_m"]:
                    rad, pr = float(r["radius_m"]), float(r["pose_radius_m"])
                    far = math.sqrt(pr * pr + 2 * rad * pr) if kind == "elbow" else 2 * rad
                    extent = max(args.etde_far - (float(r["distance_m"]) + far), 0.0)
                x = 1.0 / (extent + 0.05)
                samples.append(((r["case"], r["seed"], r["feature"]), max(d, 0.0), e, g, x))
            if len(samples) < 10:
                print(f"# {kind} {name}: {len(samples)} samples, kept the current values",
                      file=sys.stderr)
                continue
            features = [(d, x) for _, d, _, _, x in samples]

            def random_part(model):
                by_feature = defaultdict(list)
                for key, _, e, _, x in samples:
                    by_feature[key].append(e - model[0] - model[1] * x)
                bias = {k: sum(v) / len(v) for k, v in by_feature.items()}
                floor = math.sqrt(sum(b * b for b in bias.values()) / len(bias))
                ys = [math.sqrt(math.pi / 2) * abs(e - model[0] - model[1] * x - bias[k]) / g
                      for k, _, e, g, x in samples]
                return fit(features, ys), floor, len(bias)

            model = (0.0, 0.0)
            (a, b, c), floor, nf = random_part(model)
            if f"{kind}_{name}" in args.bias.split(",") and nf >= args.min_bias_features:
                w = [1.0 / max(g * (a + b * d + c * x), 1e-12) ** 2 for _, d, _, g, x in samples]
                m = [[sum(wi * ci * cj for wi, (ci, cj) in zip(w, ((1.0, 1.0),) * len(w))),
                      sum(wi * x for wi, (_, _, _, _, x) in zip(w, samples))],
                     [sum(wi * x for wi, (_, _, _, _, x) in zip(w, samples)),
                      sum(wi * x * x for wi, (_, _, _, _, x) in zip(w, samples))]]
                v = [sum(wi * e for wi, (_, _, e, _, _) in zip(w, samples)),
                     sum(wi * e * x for wi, (_, _, e, _, x) in zip(w, samples))]
                model = tuple(solve(m, v) or (0.0, 0.0))
                (a, b, c), floor, nf = random_part(model)
            out[(kind, name)] = (a, b, c, floor, unit, len(samples), nf, model)

    if args.tracks:
        refit_floors(args, out)

    print("# per-frame sigma = a + b d + c x (relative for radius and length), "
          "floor = rms feature bias, mean error bias + bias_edge x")
    for (kind, name), (a, b, c, floor, unit, n, nf, model) in out.items():
        print(f"# {kind} {name}: {n} frames of {nf} features: a {a:.4g}, b {b:.4g} /m, "
              f"c {c:.4g}, floor {floor:.4g}, bias {model[0]:.4g} + {model[1]:.4g} x ({unit})")
    print("\n# as --set arguments:")
    sets = []
    for (kind, name), (a, b, c, floor, unit, _, _, model) in out.items():
        suffix = "_deg" if unit == "deg" else ("_m" if unit == "m" else "_rel")
        keys = [("sigma", a), ("sigma_per_m", b), ("sigma_edge", c), ("floor", floor)]
        if unit != "deg":
            keys += [("bias", model[0]), ("bias_edge", model[1])]
        for key, value in keys:
            sets.append(f"--set tracker.{kind}_{name}_{key}{suffix}={value:.4g}")
    print(" ".join(sets))
    print("\n# the tracker section's keys (config/etde.yaml):")
    for s in sets:
        print("  " + s.split("tracker.", 1)[1].replace("=", ": "))
    return 0


if __name__ == "__main__":
    sys.exit(main())
