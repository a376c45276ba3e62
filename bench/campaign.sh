#!/usr/bin/env bash
# A campaign: a declared grid of searches (methods x seeds at one budget of evaluations) on one
# database, so a variant one run evaluated is a cache hit for every other (counted costs are
# deterministic). Interrupted at any point, the same command goes on: a finished run is skipped,
# an unfinished one resumed, so the grid can be completed piece by piece over days. Each finished
# run's small files (pareto.csv, log, settings, target config, front patches and diffs) are
# copied to RESULTS/<method>-<seed>/ as it completes; then kf-compare over every finished run
# writes RESULTS/compare/ (hypervolume, best gains, behaviour cells, Mann-Whitney U with A12,
# the convergence figure).
#
#   bench/campaign.sh OUT
#     METHODS="novelty objective local map-elites random sweep" SEEDS="1 2 3 4 5" BUDGET=150
#     (the sweep, deterministic, is the reference line: its seeds after the first are cache hits)
#     SEARCH=configs/search-campaign.yaml DB=mutation-db/kfusion.sqlite BUILD=build
#     RESULTS=OUT/results  HELD_OUT=1 (kf-compare --held-out)  REFERENCE_POINT=0,-10
#     TIME_PAIRS=5 (each run's pick, its best training EXT at no training ATE loss, A/B-timed on
#     the held-out cases with this many pairs, kf-compare --time-pairs; 0: none; RESULTS/compare/timed.csv
#     keeps the timings, so a later call times only the new runs' members)
# OUT/runs/<method>-<seed>/ are the run folders (OUT/runs/*/done marks a finished one);
# OUT/campaign.log says what each call did. A run whose small files in RESULTS carry its done
# mark and history.json is finished too, wherever it ran: a fresh checkout with the committed
# RESULTS (and no OUT, no database) skips it and compares it from its history, so a grid can be
# completed over sessions that each start from a clean clone. TARGET (default: the search
# config's target) is the target config the held-out re-measurement of such runs uses.
# STATUS=1 bench/campaign.sh OUT says where the grid stands (each run done, unfinished or not
# started, with its evaluations and minutes; the hours of runs left, a sweep after a finished one
# counted as the cache hits it is where the database holds that one) and runs nothing.
# An unfinished run survives a clean clone too: SAVE=1 bench/campaign.sh OUT copies each
# unfinished run's small files (history.json, run.json among them) into RESULTS and runs nothing
# (do it, and commit RESULTS, before a session ends); on a clone that holds them and not the run
# folder, the run is resumed from them (kf-search --resume carries its history into DB).
set -euo pipefail
SRC="$(cd "$(dirname "$0")/.." && pwd)"
OUT=${1:?usage: bench/campaign.sh OUT (METHODS, SEEDS, BUDGET, SEARCH, DB, RESULTS in the environment)}
METHODS=${METHODS:-novelty objective local map-elites random sweep}
SEEDS=${SEEDS:-1 2 3 4 5}
BUDGET=${BUDGET:-150}
SEARCH=${SEARCH:-$SRC/configs/search-campaign.yaml}
BUILD=${BUILD:-$SRC/build}
DB=${DB:-$SRC/mutation-db/kfusion.sqlite}
RESULTS=${RESULTS:-$OUT/results}
HELD_OUT=${HELD_OUT:-1}
REFERENCE_POINT=${REFERENCE_POINT:-0,-10}
TIME_PAIRS=${TIME_PAIRS:-5}
BIN="$BUILD/bin"
if [ -z "${TARGET:-}" ] && [ -f "$SEARCH" ]; then
  target=$(sed -n 's/^target: *//p' "$SEARCH" | head -1)
  case $target in /*) TARGET=$target ;; ?*) TARGET="$(cd "$(dirname "$SEARCH")" && pwd)/$target" ;; esac
fi
say() { echo "campaign: $*" | tee -a "$OUT/campaign.log" >&2; }
case $BUDGET in ''|*[!0-9]*|0) echo "campaign: BUDGET '$BUDGET' is not a positive whole number" >&2; exit 1 ;; esac
if [ "${STATUS:-0}" = 1 ]; then
  # Where the grid stands, from the run folders and RESULTS (their histories): runs nothing.
  python3 - "$OUT" "$RESULTS" "$BUDGET" "$METHODS" "$SEEDS" <<'PY'
import json, os, statistics, sys
out, results, budget, methods, seeds = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4].split(), sys.argv[5].split()
def history(*dirs):
    for d in dirs:
        try:
            with open(os.path.join(d, "history.json")) as f:
                return json.load(f)
        except (OSError, ValueError):
            pass
    return None
done, minutes, left, sweep_done = 0, [], 0, None
for seed in seeds:
    for method in methods:
        name = "%s-%s" % (method, seed)
        run, keep = os.path.join(out, "runs", name), os.path.join(results, name)
        h = history(run, keep)
        gens = h["generations"] if h else []
        evals = gens[-1]["evaluations"] if gens else 0
        if os.path.exists(os.path.join(run, "done")) or (os.path.exists(os.path.join(keep, "done")) and h):
            done += 1
            took = (gens[-1]["completed_at"] - h["started_at"]) / 60 if gens else float("nan")
            if method == "sweep":
                sweep_done = sweep_done or name
            else:
                minutes.append(took)  # a sweep after the first is cache hits: not a run's time
            print("%-16s done: %d evaluations, %d generations, %.0f min" % (name, evals, len(gens), took))
        elif h:
            left += max(0, budget - evals)
            print("%-16s unfinished: %d evaluations, %d generations" % (name, evals, len(gens)))
        elif method == "sweep" and sweep_done:
            print("%-16s not started (deterministic: cache hits where the database holds %s)"
                  % (name, sweep_done))
        else:
            left += budget
            print("%-16s not started" % name)
total = len(seeds) * len(methods)
line = "campaign: %d of %d runs done" % (done, total)
finite = [m for m in minutes if m == m]
if finite and left:
    line += "; about %.1f h of runs left at the median %.0f min a run" % (
        statistics.median(finite) * left / budget / 60, statistics.median(finite))
print(line)
PY
  exit 0
fi
for tool in kf-search kf-compare; do
  [ -x "$BIN/$tool" ] || { echo "campaign: $BIN/$tool is missing (make build, or BUILD=...)" >&2; exit 1; }
done
[ -f "$SEARCH" ] || { echo "campaign: the search config $SEARCH does not exist" >&2; exit 1; }
[ -f "$DB" ] || { echo "campaign: the database $DB does not exist (kf-index first)" >&2; exit 1; }
case $TIME_PAIRS in 0) ;; ''|*[!0-9]*|1) echo "campaign: TIME_PAIRS '$TIME_PAIRS' is not 0 or a whole number of at least 2" >&2; exit 1 ;; esac
mkdir -p "$OUT/runs" "$RESULTS"
done_runs=()
retarget=()
small_files="pareto.csv log.txt settings.json target.yaml history.json"
# keep_small RUN KEEP: the run's small files into KEEP. A finished run's without run.json (it
# names this checkout's database: kf-compare reads the history instead), an unfinished one's
# with it (what --resume starts from).
keep_small() {
  mkdir -p "$2/pareto"
  for f in $small_files "done"; do
    if [ -f "$1/$f" ]; then cp "$1/$f" "$2/"; fi
  done
  if [ -f "$1/done" ]; then rm -f "$2/run.json"; else cp "$1/run.json" "$2/"; fi
  for f in "$1"/pareto/*.patch "$1"/pareto/*.diff; do
    if [ -f "$f" ]; then cp "$f" "$2/pareto/"; fi
  done
}
if [ "${SAVE:-0}" = 1 ]; then
  for run in "$OUT"/runs/*/; do
    run=${run%/}
    if [ ! -f "$run/run.json" ] || [ ! -f "$run/history.json" ] || [ -f "$run/done" ]; then continue; fi
    keep_small "$run" "$RESULTS/$(basename "$run")"
    say "$(basename "$run"): unfinished, its small files saved to $RESULTS/$(basename "$run")"
  done
  exit 0
fi
# Seed by seed, every method at each seed: a grid stopped part-way leaves every method with the
# same number of finished seeds, so its partial comparison is a fair one.
for seed in $SEEDS; do
  for method in $METHODS; do
    run="$OUT/runs/$method-$seed"
    keep="$RESULTS/$method-$seed"
    if [ ! -f "$run/done" ] && [ -f "$keep/done" ] && [ -f "$keep/history.json" ]; then
      say "$method seed $seed: done before (its results alone), skipped"
      done_runs+=("$keep")
      continue
    fi
    if [ -f "$run/done" ]; then
      say "$method seed $seed: done before, skipped"
    else
      if [ ! -f "$run/run.json" ] && [ -f "$keep/run.json" ] && [ -f "$keep/history.json" ]; then
        # Saved unfinished from another checkout: its folder again from the small files (an
        # unfinished run's keep has run.json and no done, so keep_small copies it back whole).
        # (its run.json names that checkout's target config: this one's is TARGET)
        keep_small "$keep" "$run"
        [ -n "${TARGET:-}" ] && retarget=(--target "$TARGET")
        say "$method seed $seed: unfinished in another checkout, resumed from its saved history"
      fi
      if [ -f "$run/run.json" ]; then
        say "$method seed $seed: resumed"
        nice "$BIN/kf-search" --resume "$run" --db "$DB" "${retarget[@]}" 2>> "$OUT/search.log"
        retarget=()
      else
        say "$method seed $seed: started (budget $BUDGET evaluations)"
        nice "$BIN/kf-search" "--$method" --config "$SEARCH" --db "$DB" --run "$run" --seed "$seed" \
          --budget "$BUDGET" 2>> "$OUT/search.log"
      fi
      touch "$run/done"
      say "$method seed $seed: finished, $(tail -1 "$run/log.txt")"
    fi
    # The run's small files, for results/ (copied again on every call: cheap, and never stale).
    keep_small "$run" "$keep"
    done_runs+=("$run")
  done
done
held=(); [ "$HELD_OUT" = 1 ] && held=(--held-out)
[ "$HELD_OUT" = 1 ] && [ "$TIME_PAIRS" != 0 ] && held+=(--time-pairs "$TIME_PAIRS")
[ -n "${TARGET:-}" ] && held+=(--db "$DB" --target "$TARGET")
"$BIN/kf-compare" "${held[@]}" --reference-point "$REFERENCE_POINT" --out "$RESULTS/compare" "${done_runs[@]}" \
  > /dev/null 2>> "$OUT/search.log"
say "compared ${#done_runs[@]} run(s): $RESULTS/compare/compare.md"
