#!/usr/bin/env python3
"""Is a variant's held-out ATE worse than the reference's beyond the sensor's noise?

A case's ATE is deterministic: one sequence, one noise realisation, one number, so "no worse
beyond noise" cannot be read from it. This measures it over noise: each held-out case is
generated again with other seeds of the Kinect noise (kfusion-synth --seed; the case itself is
seed 1), the reference (or --against BASE) and the variant run on every one (kf-eval, counted
build: the ATE does not depend on the machine's load), and the paired ATE gains (%, positive:
the variant's error is lower) are summarised per case and over all: median, 95 % bootstrap
interval of the median, two-sided Wilcoxon signed-rank p (kf-stats: lib/stats, exact up to 25
values). The variant's ATE is worse beyond noise when the interval lies below 0.

  bench/ate-noise.py --config configs/kfusion.yaml --patch P [--against BASE] --out OUT
      [--case lr-kt0 --case lr-kt2] [--seeds 10] [--bin build/bin]

OUT gets noise.yaml (the target config with the extra cases, role full), noise.sqlite (its own
mutation database), reference.json (the reference's ATE per case, measured once: another patch
measured into the same OUT reuses it and the database's builds), ate.csv (one row per case and
seed) and ate.md (the table).
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys


def derived_config(config, cases, seeds, out, build):
    """The target config with each case again at seeds 2..seeds (name CASE-sN, role full)."""
    text = open(config).read()
    root = re.search(r"^root: *(.+)$", text, re.M)
    if not root:
        sys.exit(f"ate-noise: {config}: no 'root:' line")
    absolute = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(config)),
                                             root.group(1).strip()))
    text = text.replace(root.group(0), f"root: {absolute}", 1)
    if not re.search(r"^build_dir:", text, re.M):
        text = text.replace(f"root: {absolute}", f"root: {absolute}\nbuild_dir: {build}", 1)
    for case in cases:
        # A case is one flow mapping over two lines: "- {name: C, ..." and "prepare: [...]}".
        m = re.search(r"^( *- \{name: " + re.escape(case) + r", .*\n.*prepare: \[.*\]\})$", text, re.M)
        if not m:
            sys.exit(f"ate-noise: {config}: no case '{case}' written as '- {{name: {case}, ...}}'")
        entry = m.group(1)
        if "--seed" in entry:
            sys.exit(f"ate-noise: {config}: case '{case}' sets a noise seed already")
        added = []
        for s in range(2, seeds + 1):
            e = entry.replace(f"name: {case},", f"name: {case}-s{s},", 1)
            e = re.sub(r"role: \w+", "role: full", e, count=1)
            e = re.sub(r'input: "([^"]+)"', lambda q: f'input: "{q.group(1)}-s{s}"', e, count=1)
            e = e.replace("--out, \"{input}\"]}", f"--out, \"{{input}}\", --seed, \"{s}\"]}}")
            if f'--seed, "{s}"' not in e:
                sys.exit(f"ate-noise: {config}: case '{case}': its prepare does not end with --out, \"{{input}}\"")
            added.append(e)
        text = text.replace(entry, "\n".join([entry] + added), 1)
    path = os.path.join(out, "noise.yaml")
    open(path, "w").write(text)
    return path


def run_json(argv):
    p = subprocess.run(argv, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"ate-noise: {' '.join(argv)} failed ({p.returncode}): {p.stderr.strip()[-2000:]}")
    return json.loads(p.stdout)


def accuracies(evaluation):
    out = {}
    for c in evaluation["cases"]:
        if c["outcome"] != "ok":
            sys.exit(f"ate-noise: variant {evaluation.get('variant')} on {c['case']}: {c['outcome']} {c['detail']}")
        out[c["case"]] = c["metrics"]["accuracy"]
    return out


def paired_stats(gains, bin_dir):
    """median, 95 % bootstrap interval of the median and Wilcoxon's p: kf-stats (lib/stats, as
    kf-patch confirm computes them)."""
    r = subprocess.run([f"{bin_dir}/kf-stats", "paired"], input="\n".join(repr(g) for g in gains) + "\n",
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"ate-noise: kf-stats failed: {r.stderr.strip()}")
    return json.loads(r.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", required=True)
    ap.add_argument("--patch", required=True)
    ap.add_argument("--against", help="a base patch measured in the reference's place")
    ap.add_argument("--out", required=True)
    ap.add_argument("--case", action="append", default=[])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--bin", default="build/bin")
    a = ap.parse_args()
    cases = a.case or ["lr-kt0", "lr-kt2"]
    if a.seeds < 2 or a.seeds > 50:
        sys.exit("ate-noise: --seeds must lie in 2..50 (each seed is a generated sequence per case)")
    for p in [a.patch] + ([a.against] if a.against else []):
        if not os.path.isfile(p):
            sys.exit(f"ate-noise: {p}: no such patch file")
    os.makedirs(a.out, exist_ok=True)
    build = os.path.dirname(os.path.abspath(a.bin))
    cfg = derived_config(a.config, cases, a.seeds, a.out, build)
    db = os.path.join(a.out, "noise.sqlite")
    if not os.path.exists(db):
        subprocess.run([f"{a.bin}/kf-index", "--config", cfg, "-p", build, "--db", db], check=True,
                       capture_output=True)
    names = [c if s == 1 else f"{c}-s{s}" for c in cases for s in range(1, a.seeds + 1)]
    case_args = [x for n in names for x in ("--case", n)]
    evaluate = [f"{a.bin}/kf-eval", "--config", cfg, "--db", db] + case_args
    if a.against:
        base = accuracies(run_json(evaluate + ["--patch", a.against])["evaluation"])
    else:
        # Measured once per OUT (kf-eval --reference always measures): reference.json keeps it.
        stored = os.path.join(a.out, "reference.json")
        ref = json.load(open(stored)) if os.path.exists(stored) else {}
        if not all(n in ref for n in names):
            ref = {n: m["accuracy"] for n, m in run_json(evaluate + ["--reference"])["reference"].items()}
            json.dump(ref, open(stored, "w"), indent=1)
        base = {n: ref[n] for n in names}
    var = accuracies(run_json(evaluate + ["--patch", a.patch])["evaluation"])
    rows = []
    for c in cases:
        for s in range(1, a.seeds + 1):
            n = c if s == 1 else f"{c}-s{s}"
            rows.append({"case": c, "seed": s, "base_ate": base[n], "variant_ate": var[n],
                         "gain": 100 * (base[n] - var[n]) / base[n]})
    with open(os.path.join(a.out, "ate.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["case", "seed", "base_ate", "variant_ate", "gain"])
        w.writeheader()
        w.writerows(rows)
    against = f"`{a.against}`" if a.against else "the reference"
    md = [f"# Held-out ATE over sensor noise: `{a.patch}` against {against}", "",
          f"{a.seeds} noise seeds per case (seed 1 is the case itself); ATE gain % (positive: "
          "the variant's error is lower), median, 95 % bootstrap interval, Wilcoxon signed-rank p "
          "(kf-stats: lib/stats, as kf-patch confirm computes them).", "",
          "| case | seeds | median gain | interval | p | worse beyond noise |",
          "| --- | --- | --- | --- | --- | --- |"]
    worse = []
    for c in cases + ["all"]:
        g = [r["gain"] for r in rows if c == "all" or r["case"] == c]
        st = paired_stats(g, a.bin)
        lo, hi = st["lo"], st["hi"]
        md.append(f"| {c} | {len(g)} | {st['median']:+.2f} % | [{lo:+.2f}, {hi:+.2f}] | "
                  f"{st['wilcoxon_p']:.4f} | {'yes' if hi < 0 else 'no'} |")
        if hi < 0 and c != "all":
            worse.append(c)
    md += ["", "Worse beyond noise on some held-out case: " +
           (f"**yes** ({', '.join(worse)})" if worse else "no") +
           " (the pooled row mixes cases whose gains can have opposite signs; the verdict is per case)."]
    text = "\n".join(md) + "\n"
    open(os.path.join(a.out, "ate.md"), "w").write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
