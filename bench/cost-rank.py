#!/usr/bin/env python3
"""Does the counted cost rank variants as time does? Counted gains against A/B-timed gains.

Every *.patch of VARIANTS (single edits and multi-edit patches) is measured twice on each case:
its counted cost (`kf-eval`, the deterministic cost a search sees: gain per pipeline against
the unmodified program) and its time (`kf-patch confirm`, interleaved A/B pairs against the
unmodified program: median gain per pipeline). Spearman's rho of the two, per pipeline and for
the computation (the config's metrics.computation pipelines), is what says whether a search
that ranks by the count ranks by time.

Each measurement is kept in OUT/rows/ as it is made (an interrupted run goes on where it
stopped). `--label L` names the counted side: after a change of the cost (e.g. the config's
evaluation.cost_weights), `--label L --counted-only` measures only the counted side again, and
the table shows every label's rho beside the others against the same timings.

  bench/cost-rank.py --config configs/kfusion.yaml --db mutation-db/kfusion.sqlite
      --variants DIR --out OUT [--case lr-kt0]... [--pairs 5] [--label counts]
      [--counted-only] [--summary-only] [--bin build/bin]
Writes OUT/variants.csv (one row per variant, case and label) and OUT/rank.md (rho table).
"""
import argparse
import csv
import json
import os
import subprocess
import sys

def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        tail = (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[-1]
        raise RuntimeError("%s: %s" % (os.path.basename(cmd[0]), tail))
    return r.stdout


def counted(args, patch, case, computation):
    """Counted gains per pipeline and for the computation, from kf-eval's JSON."""
    out = json.loads(run([os.path.join(args.bin, "kf-eval"), "--config", args.config, "--db",
                          args.db, "--patch", patch, "--case", case]))
    ev = out["evaluation"]
    c = ev["cases"][0]
    if c["outcome"] != "ok":
        return {"outcome": c["outcome"]}
    g = out["gains"][0]
    row = {"outcome": "ok", "accuracy": g["accuracy"]}
    var = c["metrics"]["pipelines"]
    ref_sum = var_sum = 0.0
    for p, gain in g["pipelines"].items():
        row[p] = gain
        if p in computation and gain < 100:
            ref = var[p] / (1 - gain / 100)  # gain = (ref - var) / ref * 100
            ref_sum += ref
            var_sum += var[p]
    row["computation"] = 100 * (ref_sum - var_sum) / ref_sum if ref_sum > 0 else 0.0
    return row


def timed(args, patch, case):
    """Median A/B time gains per pipeline (and computation, total) from kf-patch confirm --json."""
    text = run([os.path.join(args.bin, "kf-patch"), "--db", args.db, "--config", args.config,
                "confirm", patch, "--case", case, "--pairs", str(args.pairs), "--json"])
    row = {}
    for e in json.loads(text)[0]["estimates"]:
        if e["case"] == case:
            row[e["measure"]] = e["median"]
            row[e["measure"] + ".lo"] = e["lo"]
            row[e["measure"] + ".hi"] = e["hi"]
    if "computation" not in row:
        raise RuntimeError("kf-patch confirm gave no computation estimate for " + case)
    return row


def spearman(xs, ys, bin_dir):
    """Spearman's rho by kf-stats (lib/stats, as kf-compare computes it); NaN under 3 pairs."""
    if len(xs) < 3:
        return float("nan")
    r = subprocess.run([os.path.join(bin_dir, "kf-stats"), "spearman"],
                       input="".join("%r %r\n" % (x, y) for x, y in zip(xs, ys)),
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("kf-stats failed: " + r.stderr.strip())
    rho = json.loads(r.stdout)["rho"]
    return float("nan") if rho is None else rho


def load(path):
    if os.path.exists(path):
        with open(path) as f:
            return json.load(f)
    return None


def save(path, data):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(data, f, indent=1, sort_keys=True)
    os.replace(tmp, path)


def summary(args, names, pipelines):
    rows_dir = os.path.join(args.out, "rows")
    labels = sorted({f.split("@")[1][:-5] for f in os.listdir(rows_dir) if "@" in f})
    measures = pipelines + ["computation"]
    table, csv_rows = [], []
    for label in labels:
        for case in args.case:
            pairs = {m: ([], []) for m in measures}
            moved = {m: ([], []) for m in measures}  # where the timed interval excludes 0
            for name in names:
                t = load(os.path.join(rows_dir, "%s.%s.time.json" % (name, case)))
                c = load(os.path.join(rows_dir, "%s.%s@%s.json" % (name, case, label)))
                if not t or not c:
                    continue
                csv_rows.append({"variant": name, "case": case, "label": label,
                                 "outcome": c.get("outcome"), **{
                                     "counted." + m: c.get(m, "") for m in measures},
                                 **{"timed." + m: t.get(m, "") for m in measures},
                                 **{"timed.computation.lo": t.get("computation.lo"),
                                    "timed.computation.hi": t.get("computation.hi"),
                                    "accuracy": c.get("accuracy", "")}})
                if c.get("outcome") != "ok":
                    continue
                for m in measures:
                    if m in t and m in c:
                        pairs[m][0].append(c[m])
                        pairs[m][1].append(t[m])
                        if t.get(m + ".lo", 0) > 0 or t.get(m + ".hi", 0) < 0:
                            moved[m][0].append(c[m])
                            moved[m][1].append(t[m])
            table.append((label, case, {m: (spearman(*pairs[m], args.bin), len(pairs[m][0]))
                                        for m in measures},
                          {m: (spearman(*moved[m], args.bin), len(moved[m][0])) for m in measures}))
    fields = ["variant", "case", "label", "outcome", "accuracy"] + \
        ["counted." + m for m in measures] + ["timed." + m for m in measures] + \
        ["timed.computation.lo", "timed.computation.hi"]
    with open(os.path.join(args.out, "variants.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in csv_rows:
            w.writerow({k: ("%.3f" % v if isinstance(v, float) else v) for k, v in r.items()})
    lines = ["# Counted cost against A/B-timed gains: Spearman's rho", "",
             "%d variants in %s; %d A/B pairs each against the unmodified program." % (
                 len(names), args.variants, args.pairs), "",
             "| cost | case | " + " | ".join(measures) + " |",
             "| --- | --- | " + " | ".join("---" for _ in measures) + " |"]
    for label, case, rho, _ in table:
        lines.append("| %s | %s | " % (label, case) + " | ".join(
            "%.2f (n=%d)" % rho[m] for m in measures) + " |")
    lines += ["", "The same over the variants whose time in that pipeline moved (its 95 % interval "
              "excludes 0):", "",
              "| cost | case | " + " | ".join(measures) + " |",
              "| --- | --- | " + " | ".join("---" for _ in measures) + " |"]
    for label, case, _, rho in table:
        lines.append("| %s | %s | " % (label, case) + " | ".join(
            "%.2f (n=%d)" % rho[m] for m in measures) + " |")
    with open(os.path.join(args.out, "rank.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


def seed_timings(path, rows_dir, pipelines):
    """OUT/rows/NAME.CASE.time.json from a variants.csv's timed columns, where none is there."""
    with open(path) as f:
        for r in csv.DictReader(f):
            tpath = os.path.join(rows_dir, "%s.%s.time.json" % (r["variant"], r["case"]))
            if os.path.exists(tpath) or not r.get("timed.computation"):
                continue
            row = {m: float(r["timed." + m]) for m in pipelines + ["computation"]
                   if r.get("timed." + m)}
            for end in ("lo", "hi"):
                if r.get("timed.computation." + end):
                    row["computation." + end] = float(r["timed.computation." + end])
            save(tpath, row)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", required=True)
    ap.add_argument("--db", required=True)
    ap.add_argument("--variants", required=True, help="folder of *.patch files")
    ap.add_argument("--out", required=True)
    ap.add_argument("--case", action="append", default=[])
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--label", default="counts", help="name of the counted side (the cost)")
    ap.add_argument("--counted-only", action="store_true")
    ap.add_argument("--summary-only", action="store_true")
    ap.add_argument("--bin", default="build/bin")
    ap.add_argument("--pipelines", default="preprocessing,tracking,integration,raycasting")
    ap.add_argument("--timings", help="a committed variants.csv whose timed columns stand for the "
                    "time side (reused, not measured again; its intervals are the computation's)")
    args = ap.parse_args()
    if not args.case:
        sys.exit("cost-rank: name at least one --case (a held-out case)")
    if "@" in args.label or "/" in args.label:
        sys.exit("cost-rank: --label '%s' may not hold '@' or '/'" % args.label)
    if not os.path.isdir(args.variants):
        sys.exit("cost-rank: %s is not a folder of patches" % args.variants)
    names = sorted(f[:-6] for f in os.listdir(args.variants) if f.endswith(".patch"))
    if not names:
        sys.exit("cost-rank: %s holds no *.patch file" % args.variants)
    pipelines = args.pipelines.split(",")
    rows_dir = os.path.join(args.out, "rows")
    os.makedirs(rows_dir, exist_ok=True)
    if args.timings:
        seed_timings(args.timings, rows_dir, pipelines)
    if not args.summary_only:
        for k, name in enumerate(names):
            patch = os.path.join(args.variants, name + ".patch")
            for case in args.case:
                cpath = os.path.join(rows_dir, "%s.%s@%s.json" % (name, case, args.label))
                tpath = os.path.join(rows_dir, "%s.%s.time.json" % (name, case))
                try:
                    if load(cpath) is None:
                        save(cpath, counted(args, patch, case, pipelines))
                    c = load(cpath)
                    if not args.counted_only and load(tpath) is None and c["outcome"] == "ok":
                        save(tpath, timed(args, patch, case))
                except RuntimeError as e:
                    print("cost-rank: %s on %s: %s" % (name, case, e), file=sys.stderr)
                    continue
                t = load(tpath) or {}
                print("cost-rank: [%d/%d] %s %s: counted %+.2f %%, timed %s" % (
                    k + 1, len(names), name, case, c.get("computation", float("nan")),
                    "%+.2f %%" % t["computation"] if "computation" in t else "-"),
                    file=sys.stderr, flush=True)
    summary(args, names, pipelines)


if __name__ == "__main__":
    main()
