#!/usr/bin/env python3
"""How often confirmation lies: planted controls through `kf-patch confirm`.

Null controls change nothing the machine executes differently: the deletion of a statement no
case reaches (the reference's line counts say which lines ran), a floating literal spelt
otherwise with the same value (0.75f -> 0.750f), and the empty patch (measured again each time).
Known effects make one kernel do more work: a top-level loop of a reached function run twice
(the loop inserted before itself). Each control goes through `kf-patch confirm` at its default
settings (or --pairs); a null "confirmed" faster is a false discovery, a known effect found
slower is a detection. Results go to OUT/fdr.csv (one row per control, appended as each is
measured, so an interrupted measurement goes on where it stopped) and OUT/fdr.md (the table).

  bench/fdr.py --config configs/kfusion.yaml --db mutation-db/kfusion.sqlite --out OUT
      [--nulls 40] [--effects 20] [--pairs N] [--case NAME]... [--effect-pipeline P]...
      [--bin build/bin] [--summary-only]
"""
import argparse
import csv
import json
import math
import os
import re
import sqlite3
import subprocess
import sys

FIELDS = ["control", "kind", "patch", "measure", "median", "lo", "hi", "p", "verdict", "detail"]


def reached_lines(db):
    """Lines (file -> set of line numbers) that ran in any stored reference run with counts."""
    reached = {}
    for (metrics,) in db.execute("SELECT metrics FROM reference_runs"):
        try:
            lines = json.loads(metrics).get("lines", {})
        except ValueError:
            continue
        for path, counts in lines.items():
            reached.setdefault(path, set()).update(
                int(n) for n, c in counts.items() if float(c) > 0)
    return reached


def respelt(text):
    """The same floating value spelt otherwise (a 0 after the mantissa's last digit), or None."""
    m = re.fullmatch(r"([0-9]*\.[0-9]*)([eE][+-]?[0-9]+)?([fFlL]?)", text)
    if not m or not re.search(r"[0-9]", m.group(1)):
        return None
    return m.group(1) + "0" + (m.group(2) or "") + m.group(3)


def make_controls(db, out, nulls, effects, pipelines):
    reached = reached_lines(db)
    if not reached:
        sys.exit("fdr: the database has no reference run with line counts "
                 "(evaluation: {cost: counts}, then kf-eval --reference)")
    controls = []  # (name, kind, patch text)
    rows = db.execute(
        "SELECT s.id, f.path, s.line_begin, s.line_end, s.kind FROM statements s "
        "JOIN files f ON f.id = s.file_id WHERE s.slot = 'stmt' "
        "AND s.kind IN ('expr', 'if', 'for', 'while') ORDER BY f.path, s.begin_offset").fetchall()
    unreached = [r for r in rows if r[1] in reached and
                 not any(n in reached[r[1]] for n in range(r[2], r[3] + 1))]
    for sid, *_ in unreached[: nulls // 3]:
        controls.append(("null-unreached-" + sid, "null: unreached statement deleted",
                         "delete %s\n" % sid))
    literal_rows = db.execute(
        "SELECT s.id, s.text FROM sites s WHERE s.kind = 'literal' "
        "AND s.type IN ('float', 'double') ORDER BY s.file_id, s.begin_offset").fetchall()
    respellings = [(i, respelt(t)) for i, t in literal_rows if respelt(t)]
    for lid, text in respellings[: nulls // 3]:
        controls.append(("null-literal-" + lid, "null: literal spelt otherwise",
                         "literal %s %s\n" % (lid, text)))
    k = 0
    while sum(c[1].startswith("null") for c in controls) < nulls:
        k += 1
        controls.append(("null-empty-%02d" % k, "null: empty patch", ""))
    loops = [r for r in db.execute(
        "SELECT s.id, f.path, s.line_begin, fn.pipeline FROM statements s "
        "JOIN files f ON f.id = s.file_id JOIN functions fn ON fn.id = s.function_id "
        "WHERE s.slot = 'stmt' AND s.kind = 'for' AND s.parent_id IS NULL "
        "ORDER BY f.path, s.begin_offset").fetchall()
             if r[1] in reached and r[2] in reached[r[1]] and (not pipelines or r[3] in pipelines)]
    for sid, *_ in loops[:effects]:
        controls.append(("effect-loop-twice-" + sid, "effect: a loop run twice",
                         "insert %s before %s\n" % (sid, sid)))
    # Kinds interleaved, in the order measured (the names say it), so that a measurement cut
    # short has some of every kind.
    by_kind = {}
    for c in controls:
        by_kind.setdefault(c[1], []).append(c)
    queues = [by_kind[k] for k in sorted(by_kind)]
    ordered = []
    while any(queues):
        for q in queues:
            if q:
                ordered.append(q.pop(0))
    controls = [("%03d-%s" % (k + 1, name), kind, text) for k, (name, kind, text) in enumerate(ordered)]
    os.makedirs(os.path.join(out, "controls"), exist_ok=True)
    for name, kind, text in controls:
        with open(os.path.join(out, "controls", name + ".patch"), "w") as f:
            f.write("# %s\n%s" % (kind, text))
    return controls


def load_controls(out):
    controls = []
    folder = os.path.join(out, "controls")
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".patch"):
            continue
        with open(os.path.join(folder, name)) as f:
            text = f.read()
        kind = text.splitlines()[0][2:] if text.startswith("# ") else "?"
        controls.append((name[:-6], kind, text))
    return controls


LINE = re.compile(r"^mean +(computation|total) +([+-]?[0-9.]+)% +\[ *([+-]?[0-9.]+)%, *"
                  r"([+-]?[0-9.]+)%\] +(\S+)$")


def confirm(args, patch_path):
    cmd = [os.path.join(args.bin, "kf-patch"), "--db", args.db, "--config", args.config,
           "confirm", patch_path]
    if args.pairs:
        cmd += ["--pairs", str(args.pairs)]
    for c in args.case:
        cmd += ["--case", c]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        tail = (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[-1]
        return {"verdict": "failed", "detail": tail}
    found = {}
    for line in r.stdout.splitlines():
        m = LINE.match(line.strip())
        if m:
            found[m.group(1)] = m
    m = found.get("computation") or found.get("total")
    if not m:
        return {"verdict": "failed", "detail": "no mean line in kf-patch confirm's output"}
    med, lo, hi = float(m.group(2)), float(m.group(3)), float(m.group(4))
    verdict = "faster" if lo > 0 else "slower" if hi < 0 else "no difference"
    return {"measure": m.group(1), "median": med, "lo": lo, "hi": hi, "p": m.group(5),
            "verdict": verdict, "detail": ""}


def wilson(k, n):
    """95 % Wilson score interval of a proportion, in %."""
    if n == 0:
        return (float("nan"), float("nan"))
    z, p = 1.96, k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (100 * max(0.0, centre - half), 100 * min(1.0, centre + half))


def summary(args, rows):
    nulls = [r for r in rows if r["kind"].startswith("null") and r["verdict"] != "failed"]
    effects = [r for r in rows if r["kind"].startswith("effect") and r["verdict"] != "failed"]
    failed = [r for r in rows if r["verdict"] == "failed"]
    fp = sum(r["verdict"] == "faster" for r in nulls)
    slower_nulls = sum(r["verdict"] == "slower" for r in nulls)
    found = sum(r["verdict"] == "slower" for r in effects)
    lo, hi = wilson(fp, len(nulls))
    plo, phi = wilson(found, len(effects))
    pairs = args.pairs or "the default"
    cases = " ".join(args.case) or "the training cases"
    md = ["# How often confirmation lies: %d planted controls measured" % len(rows), "",
          "`kf-patch confirm` with %s pairs on %s (config %s). A null control changes nothing the "
          "machine executes differently; a known effect runs one loop twice. A null confirmed "
          "faster (interval above 0) is a false discovery; a known effect whose interval lies "
          "below 0 is detected." % (pairs, cases, args.config), "",
          "| controls | measured | confirmed faster | found slower | rate (95 % Wilson) |",
          "| --- | --- | --- | --- | --- |",
          "| null | %d | %d | %d | false discoveries %.1f %% [%.1f, %.1f] |" % (
              len(nulls), fp, slower_nulls, 100 * fp / max(1, len(nulls)), lo, hi),
          "| known effect | %d | %d | %d | power %.1f %% [%.1f, %.1f] |" % (
              len(effects), sum(r["verdict"] == "faster" for r in effects), found,
              100 * found / max(1, len(effects)), plo, phi),
          "", "By kind:", "", "| kind | measured | faster | no difference | slower | median gain |",
          "| --- | --- | --- | --- | --- | --- |"]
    for kind in sorted({r["kind"] for r in rows}):
        of = [r for r in rows if r["kind"] == kind and r["verdict"] != "failed"]
        gains = sorted(float(r["median"]) for r in of)
        mid = gains[len(gains) // 2] if gains else float("nan")
        md.append("| %s | %d | %d | %d | %d | %+.2f %% |" % (
            kind, len(of), sum(r["verdict"] == "faster" for r in of),
            sum(r["verdict"] == "no difference" for r in of),
            sum(r["verdict"] == "slower" for r in of), mid))
    if failed:
        md += ["", "Not measured (the variant failed): %d, e.g. %s: %s" % (
            len(failed), failed[0]["control"], failed[0]["detail"])]
    text = "\n".join(md) + "\n"
    with open(os.path.join(args.out, "fdr.md"), "w") as f:
        f.write(text)
    return text


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True)
    ap.add_argument("--db", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--nulls", type=int, default=40)
    ap.add_argument("--effects", type=int, default=20)
    ap.add_argument("--pairs", type=int, default=0)
    ap.add_argument("--case", action="append", default=[])
    ap.add_argument("--effect-pipeline", action="append", default=[],
                    help="known effects only in functions of these pipelines (default: any)")
    ap.add_argument("--bin", default=os.path.join(os.path.dirname(__file__), "..", "build", "bin"))
    ap.add_argument("--summary-only", action="store_true",
                    help="write fdr.md from the rows of fdr.csv measured so far, measuring nothing")
    args = ap.parse_args()
    if not os.path.exists(args.db):
        sys.exit("fdr: %s: no such database (kf-index first)" % args.db)
    if args.nulls < 1 or args.effects < 0:
        sys.exit("fdr: --nulls must be at least 1 and --effects at least 0")
    os.makedirs(args.out, exist_ok=True)
    if os.path.isdir(os.path.join(args.out, "controls")):
        controls = load_controls(args.out)
    else:
        db = sqlite3.connect("file:%s?mode=ro" % args.db, uri=True)
        controls = make_controls(db, args.out, args.nulls, args.effects, args.effect_pipeline)
    csv_path = os.path.join(args.out, "fdr.csv")
    rows = []
    if os.path.exists(csv_path):
        with open(csv_path) as f:
            rows = list(csv.DictReader(f))
    done = {r["control"] for r in rows}
    new_file = not os.path.exists(csv_path)
    with open(csv_path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        if new_file:
            w.writeheader()
        for name, kind, text in controls:
            if name in done or args.summary_only:
                continue
            r = confirm(args, os.path.join(args.out, "controls", name + ".patch"))
            row = {k: "" for k in FIELDS}
            row.update({"control": name, "kind": kind,
                        "patch": " | ".join(l for l in text.splitlines() if not l.startswith("#"))})
            row.update({k: v for k, v in r.items() if k in FIELDS})
            w.writerow(row)
            f.flush()
            rows.append({k: str(v) for k, v in row.items()})
            print("fdr: %s: %s %s" % (name, row["verdict"], row["median"]), file=sys.stderr)
    sys.stdout.write(summary(args, rows))


if __name__ == "__main__":
    main()
