#!/usr/bin/env python3
"""How often confirmation lies: planted controls through `kf-patch confirm`.

Null controls change nothing the machine executes differently: the deletion of a statement no
case reaches (the reference's line counts say which lines ran), a floating literal spelt
otherwise with the same value (0.75f -> 0.750f), and the empty patch (measured again each time).
Known effects make one kernel do more work: a top-level loop of a reached function run twice
(the loop inserted before itself), then, where those are fewer than asked for, a loop nested in
another run twice inside it; a controls folder planted with fewer effects than --effects is
topped up, the new ones numbered after its last control. Each control goes through `kf-patch
confirm` at its default settings (or --pairs); a null "confirmed" faster is a false discovery, a known effect found
slower is a detection. Results go to OUT/fdr.csv (one row per control, case (each case alone and
"mean", the verdict confirm gives) and number of pairs (the full count and each --also-pairs K:
the first K pairs of the same runs), appended as each control is measured, so an interrupted
measurement goes on where it stopped), OUT/runs.csv (every A/B run each control's confirmation
made, in the order run, for other judgements of the same runs) and OUT/fdr.md (the tables).

  bench/fdr.py --config configs/kfusion.yaml --db mutation-db/kfusion.sqlite --out OUT
      [--nulls 40] [--effects 20] [--pairs N] [--also-pairs K]... [--case NAME]... [--effect-pipeline P]...
      [--min-gain F]
      [--bin build/bin] [--summary-only]
"""
import argparse
import csv
import json
import os
import re
import sqlite3
import subprocess
import sys

FIELDS = ["control", "kind", "patch", "pairs", "case", "measure", "median", "lo", "hi", "p", "verdict",
          "detail"]
FLOORS = [0.0, 0.25, 0.5, 1.0]  # the smallest gains claimed the summary judges the intervals at
RUN_FIELDS = ["control", "case", "pair", "order", "arm", "run_s", "load", "accuracy", "pipelines"]


def last_ab_run(db_path):
    db = sqlite3.connect("file:%s?mode=ro" % db_path, uri=True)
    try:
        return db.execute("SELECT COALESCE(MAX(rowid), 0) FROM ab_runs").fetchone()[0]
    finally:
        db.close()


def record_runs(db_path, after, control, path):
    """Append the A/B runs kf-patch confirm stored after rowid `after` (the control's) to
    runs.csv: one row per run in the order run, its pipelines' seconds as name=seconds, so any
    other judgement of the same runs (blocks, floors, tests) can be made later without new runs."""
    db = sqlite3.connect("file:%s?mode=ro" % db_path, uri=True)
    try:
        rows = db.execute("SELECT case_name, pair, arm, metrics, run_s, load FROM ab_runs "
                          "WHERE rowid > ? ORDER BY rowid", (after,)).fetchall()
    finally:
        db.close()
    new_file = not os.path.exists(path)
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=RUN_FIELDS)
        if new_file:
            w.writeheader()
        for order, (case, pair, arm, metrics, run_s, load) in enumerate(rows):
            m = json.loads(metrics)
            pipes = m.get("pipelines", {})
            w.writerow({"control": control, "case": case, "pair": pair, "order": order, "arm": arm,
                        "run_s": "%.4f" % run_s, "load": "%.2f" % load,
                        "accuracy": m.get("accuracy", ""),
                        "pipelines": " ".join("%s=%.6f" % (k, pipes[k]) for k in sorted(pipes))})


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


def effect_candidates(db, reached, pipelines):
    """Known effects, in the order planted: each reached top-level loop (of a function of
    `pipelines`, when given) run twice, the loop inserted before itself; then each reached loop
    nested in another, run twice inside it: the first of each function's, then the second of
    each, ... (so that a few of them are spread over the kernels)."""
    rows = [r for r in db.execute(
        "SELECT s.id, f.path, s.line_begin, fn.pipeline, s.parent_id IS NULL, fn.id FROM statements s "
        "JOIN files f ON f.id = s.file_id JOIN functions fn ON fn.id = s.function_id "
        "WHERE s.slot = 'stmt' AND s.kind = 'for' ORDER BY f.path, s.begin_offset").fetchall()
            if r[1] in reached and r[2] in reached[r[1]] and (not pipelines or r[3] in pipelines)]
    top = [("effect-loop-twice-" + r[0], "effect: a loop run twice",
            "insert %s before %s\n" % (r[0], r[0])) for r in rows if r[4]]
    seen = {}
    ranked = []
    for k, r in enumerate(x for x in rows if not x[4]):
        seen[r[5]] = seen.get(r[5], -1) + 1
        ranked.append((seen[r[5]], k, r[0]))
    inner = [("effect-inner-loop-twice-" + sid, "effect: an inner loop run twice",
              "insert %s before %s\n" % (sid, sid)) for _, _, sid in sorted(ranked)]
    return top + inner


def top_up_effects(db, out, controls, effects, pipelines):
    """Known effects planted beside a folder's controls until it has `effects` of them (a folder
    planted when fewer kinds existed), numbered after its last control; the new ones."""
    have = [c for c in controls if c[1].startswith("effect")]
    if len(have) >= effects:
        return []
    texts = {c[2] for c in controls}
    new = [c for c in effect_candidates(db, reached_lines(db), pipelines) if c[2] not in texts]
    new = new[: effects - len(have)]
    last = max([int(c[0].split("-", 1)[0]) for c in controls if c[0][:3].isdigit()] or [0])
    out_controls = [("%03d-%s" % (last + k + 1, name), kind, text)
                    for k, (name, kind, text) in enumerate(new)]
    for c in out_controls:
        write_control(out, *c)
    if len(have) + len(new) < effects:
        print("fdr: only %d known effects can be planted (asked for %d)" % (len(have) + len(new), effects),
              file=sys.stderr)
    return out_controls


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
    controls += effect_candidates(db, reached, pipelines)[:effects]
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
    for c in controls:
        write_control(out, *c)
    return controls


def write_control(out, name, kind, text):
    """OUT/controls/NAME.patch: a "# kind" line, then the patch (kf-patch reads # as a comment)."""
    with open(os.path.join(out, "controls", name + ".patch"), "w") as f:
        f.write("# %s\n%s" % (kind, text))


def load_controls(out):
    """The controls of OUT/controls: (name, kind, patch text without its "# kind" line)."""
    controls = []
    folder = os.path.join(out, "controls")
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".patch"):
            continue
        with open(os.path.join(folder, name)) as f:
            text = f.read()
        kind, body = "?", text
        if text.startswith("# "):
            first, _, body = text.partition("\n")
            kind = first[2:]
        controls.append((name[:-6], kind, body))
    return controls


def confirm(args, patch_path):
    """One kf-patch confirm of the patch: a result per (pairs, case) it gave (the case "mean"
    over the cases; with --also-pairs, the first K pairs too), or one failed result."""
    cmd = [os.path.join(args.bin, "kf-patch"), "--db", args.db, "--config", args.config,
           "confirm", patch_path, "--json"]
    if args.pairs:
        cmd += ["--pairs", str(args.pairs)]
    for k in args.also_pairs:
        cmd += ["--also-pairs", str(k)]
    for c in args.case:
        cmd += ["--case", c]
    if args.min_gain is not None:
        cmd += ["--min-gain", str(args.min_gain)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        tail = (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[-1]
        return [{"case": "mean", "verdict": "failed", "detail": tail}]
    found = {}  # (pairs, case) -> {measure: estimate}
    for k in json.loads(r.stdout):
        for e in k["estimates"]:
            if e["measure"] in ("computation", "total"):
                found.setdefault((str(k["pairs"]), e["case"]), {})[e["measure"]] = e
    out = []
    for (pairs, case), by in found.items():
        e = by.get("computation") or by.get("total")
        # as the table printed them (the rows of fdr.csv before --json)
        out.append({"pairs": pairs, "case": case, "measure": e["measure"],
                    "median": round(e["median"], 2), "lo": round(e["lo"], 2),
                    "hi": round(e["hi"], 2), "p": "%.3g" % e["p"], "verdict": e["verdict"],
                    "detail": ""})
    if not any(o["case"] == "mean" for o in out):
        return [{"case": "mean", "verdict": "failed", "detail": "no mean estimate in kf-patch confirm's output"}]
    return out


def verdicts(args, rows, floor):
    """kf-patch confirm's verdict on each row's interval at smallest gain `floor`: kf-stats verdict
    (lib/confirm's rule, not a copy of it)."""
    if not rows:
        return []
    r = subprocess.run([os.path.join(args.bin, "kf-stats"), "verdict", "--min-gain", str(floor)],
                       input="".join("%s %s\n" % (x["lo"], x["hi"]) for x in rows),
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("fdr: kf-stats failed: " + r.stderr.strip())
    return json.loads(r.stdout)["verdicts"]


def wilson(args, k, n):
    """95 % Wilson score interval of a proportion, in %: kf-stats (lib/stats)."""
    if n == 0:
        return (float("nan"), float("nan"))
    r = subprocess.run([os.path.join(args.bin, "kf-stats"), "proportion", str(k), str(n)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("fdr: kf-stats failed: " + r.stderr.strip())
    j = json.loads(r.stdout)
    return (100 * j["lo"], 100 * j["hi"])


def rates(rows):
    """(nulls measured, confirmed faster, found slower, effects measured, found faster, found
    slower) of the rows."""
    nulls = [r for r in rows if r["kind"].startswith("null") and r["verdict"] != "failed"]
    effects = [r for r in rows if r["kind"].startswith("effect") and r["verdict"] != "failed"]
    return (len(nulls), sum(r["verdict"] == "faster" for r in nulls),
            sum(r["verdict"] == "slower" for r in nulls), len(effects),
            sum(r["verdict"] == "faster" for r in effects),
            sum(r["verdict"] == "slower" for r in effects))


def summary(args, rows):
    full = str(args.pairs or 10)
    main_rows = [r for r in rows if r["case"] == "mean" and r["pairs"] in (full, "")]
    n_null, fp, slower_nulls, n_eff, eff_faster, found = rates(main_rows)
    lo, hi = wilson(args, fp, n_null)
    plo, phi = wilson(args, found, n_eff)
    cases = " ".join(args.case) or "the training cases"
    md = ["# How often confirmation lies: %d planted controls measured" % len(
              {r["control"] for r in rows}), "",
          "`kf-patch confirm` with %s pairs on %s (config %s). A null control changes nothing the "
          "machine executes differently; a known effect runs one loop twice. A null confirmed "
          "faster (confirm's verdict: its interval above the smallest gain claimed, 0 before "
          "kf-patch had --min-gain) is a false discovery; a known effect found slower is detected." % (full, cases, args.config), "",
          "| controls | measured | confirmed faster | found slower | rate (95 % Wilson) |",
          "| --- | --- | --- | --- | --- |",
          "| null | %d | %d | %d | false discoveries %.1f %% [%.1f, %.1f] |" % (
              n_null, fp, slower_nulls, 100 * fp / max(1, n_null), lo, hi),
          "| known effect | %d | %d | %d | power %.1f %% [%.1f, %.1f] |" % (
              n_eff, eff_faster, found, 100 * found / max(1, n_eff), plo, phi)]
    groups = sorted({(int(r["pairs"] or full), r["case"]) for r in rows if r["verdict"] != "failed"})
    if len(groups) > 1:
        md += ["", "By pairs and case, from the same runs (the first K pairs: what a K-pair "
               "confirmation would have said; a case alone: its own interval, not the mean's):", "",
               "| pairs | case | nulls | false discoveries (95 % Wilson) | nulls slower | effects | power (95 % Wilson) |",
               "| --- | --- | --- | --- | --- | --- | --- |"]
        for k, case in groups:
            g = [r for r in rows if int(r["pairs"] or full) == k and r["case"] == case]
            n0, f0, s0, n1, _, d1 = rates(g)
            a, b = wilson(args, f0, n0)
            c, d = wilson(args, d1, n1)
            md.append("| %d | %s | %d | %d: %.1f %% [%.1f, %.1f] | %d | %d | %d: %.1f %% [%.1f, %.1f] |" % (
                k, case, n0, f0, 100 * f0 / max(1, n0), a, b, s0, n1, d1, 100 * d1 / max(1, n1), c, d))
    judged = [r for r in main_rows if r["verdict"] != "failed"]
    md += ["", "At other smallest gains claimed (`kf-patch confirm --min-gain F`: faster when the "
           "interval lies above +F %, slower when below -F %), the same intervals judged again:", "",
           "| smallest gain claimed | nulls confirmed faster (95 % Wilson) | nulls slower | effects found slower (95 % Wilson) |",
           "| --- | --- | --- | --- |"]
    nulls = [r for r in judged if r["kind"].startswith("null")]
    effects = [r for r in judged if r["kind"].startswith("effect")]
    for floor in FLOORS:
        vn, ve = verdicts(args, nulls, floor), verdicts(args, effects, floor)
        fp, ns, found = vn.count("faster"), vn.count("slower"), ve.count("slower")
        a, b = wilson(args, fp, len(nulls))
        c, d = wilson(args, found, len(effects))
        md.append("| %.2f %% | %d of %d: %.1f %% [%.1f, %.1f] | %d | %d of %d: %.1f %% [%.1f, %.1f] |" % (
            floor, fp, len(nulls), 100 * fp / max(1, len(nulls)), a, b, ns, found, len(effects),
            100 * found / max(1, len(effects)), c, d))
    md += ["", "By kind:", "", "| kind | measured | faster | no difference | slower | median gain |",
           "| --- | --- | --- | --- | --- | --- |"]
    failed = [r for r in main_rows if r["verdict"] == "failed"]
    for kind in sorted({r["kind"] for r in main_rows}):
        of = [r for r in main_rows if r["kind"] == kind and r["verdict"] != "failed"]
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
    ap.add_argument("--min-gain", type=float, default=None,
                    help="kf-patch confirm --min-gain F (default: confirm's); 0 judges as confirm "
                         "did before it had one, as the rows of a folder measured then")
    ap.add_argument("--also-pairs", action="append", type=int, default=[],
                    help="also the verdicts of each control's first K pairs (kf-patch confirm --also-pairs)")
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
        if not args.summary_only:
            db = sqlite3.connect("file:%s?mode=ro" % args.db, uri=True)
            controls += top_up_effects(db, args.out, controls, args.effects, args.effect_pipeline)
    else:
        db = sqlite3.connect("file:%s?mode=ro" % args.db, uri=True)
        controls = make_controls(db, args.out, args.nulls, args.effects, args.effect_pipeline)
    csv_path = os.path.join(args.out, "fdr.csv")
    rows = []
    if os.path.exists(csv_path):
        with open(csv_path) as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            header = reader.fieldnames
        if header != FIELDS:
            # Written before rows had their pairs and case: each was the mean at the pairs it was
            # measured with, which only the caller knows (the default would mislabel it for good).
            if not args.pairs:
                sys.exit("fdr: %s was written before its rows named their pairs: give --pairs N, "
                         "the pairs it was measured with, to rewrite it" % csv_path)
            for r in rows:
                r.setdefault("pairs", str(args.pairs or 10))
                r.setdefault("case", "mean")
            with open(csv_path + ".tmp", "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
                w.writeheader()
                w.writerows(rows)
            os.replace(csv_path + ".tmp", csv_path)
    done = {r["control"] for r in rows}
    runs_path = os.path.join(args.out, "runs.csv")
    if os.path.exists(runs_path) and not args.summary_only:
        # A control interrupted after its runs were kept and before its verdict is measured again.
        with open(runs_path) as f:
            kept = [r for r in csv.DictReader(f) if r["control"] in done]
        with open(runs_path + ".tmp", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=RUN_FIELDS)
            w.writeheader()
            w.writerows(kept)
        os.replace(runs_path + ".tmp", runs_path)
    new_file = not os.path.exists(csv_path)
    with open(csv_path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        if new_file:
            w.writeheader()
        for name, kind, text in controls:
            if name in done or args.summary_only:
                continue
            after = last_ab_run(args.db)
            results = confirm(args, os.path.join(args.out, "controls", name + ".patch"))
            record_runs(args.db, after, name, runs_path)
            for r in results:
                row = {k: "" for k in FIELDS}
                row.update({"control": name, "kind": kind, "pairs": str(args.pairs or 10),
                            "patch": " | ".join(l for l in text.splitlines() if not l.startswith("#"))})
                row.update({k: v for k, v in r.items() if k in FIELDS})
                w.writerow(row)
                rows.append({k: str(v) for k, v in row.items()})
                if row["case"] == "mean" and row["pairs"] == str(args.pairs or 10):
                    print("fdr: %s: %s %s" % (name, row["verdict"], row["median"]), file=sys.stderr)
            f.flush()
    sys.stdout.write(summary(args, rows))


if __name__ == "__main__":
    main()
