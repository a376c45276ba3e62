# A result is the variant's, or it is not stored: a full workdir fails the evaluation loudly and
# caches nothing (after space is freed the same command evaluates afresh); a checker that prints
# bytes that are not UTF-8 is stored and shown escaped; run and check programs are found on PATH;
# a sandbox killed from outside while the variant runs is run again, and stores nothing when it
# keeps being killed.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
tiny_config > tiny.yaml
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
id_of() { sqlite3 t.sqlite "SELECT id FROM statements WHERE text = '$1' LIMIT 1"; }
printf 'delete %s\n' "$(id_of 'static_cast<void>(check);')" > p.patch
grep -qE '^delete s[0-9a-f]+$' p.patch || fail "no statement to delete"
stored() { sqlite3 t.sqlite "SELECT (SELECT count(*) FROM variants) || ' ' || (SELECT count(*) FROM case_results)"; }

# 1. A full workdir (a small tmpfs, filled): exit non-zero naming the cause, nothing stored.
if [ "$(id -u)" -eq 0 ] && mkdir -p full && mount -t tmpfs -o size=2m tmpfs full 2>/dev/null; then
  trap 'umount "$KFGI_TMP/full" 2>/dev/null || true' EXIT
  sed "s|workdir: $KFGI_TMP/work|workdir: $KFGI_TMP/full/work|" tiny.yaml > full.yaml
  grep -q "workdir: $KFGI_TMP/full/work" full.yaml || fail "config rewrite"
  "$E" --config full.yaml --db t.sqlite --reference --case small > /dev/null 2> ref.err || fail "reference: $(cat ref.err)"
  before=$(stored)
  dd if=/dev/zero of=full/filler bs=64k 2>/dev/null || true
  expect_fail 1 "no space left|No space left on device" -- \
    "$E" --config full.yaml --db t.sqlite --patch p.patch --case small
  grep -q "nothing stored for this variant" err.txt || fail "the cause does not say nothing was stored: $(cat err.txt)"
  [ "$(stored)" = "$before" ] || fail "a failure of the machine was stored as the variant's: $before -> $(stored)"
  rm -f full/filler
  "$E" --config full.yaml --db t.sqlite --patch p.patch --case small > freed.json 2> freed.err || fail "after freeing space: $(cat freed.err)"
  grep -q '^    "outcome": "ok"' freed.json || fail "after freeing space: $(cat freed.json)"
  grep -qE '^    "cached": false,$' freed.json || fail "after freeing space the answer came from the cache"
  umount full; trap - EXIT
  # A full disk under the database: the cause (SQLite's "disk is full"), not "cannot rollback",
  # and the database as it was.
  mkdir -p dbfull && mount -t tmpfs -o size=1m tmpfs dbfull
  trap 'umount "$KFGI_TMP/dbfull" 2>/dev/null || true' EXIT
  cp t.sqlite dbfull/t.sqlite
  before=$(sqlite3 dbfull/t.sqlite "SELECT count(*) FROM statements")
  dd if=/dev/zero of=dbfull/filler bs=4k 2>/dev/null || true
  expect_fail 1 "disk is full|No space left" -- "$I" --config tiny.yaml --db dbfull/t.sqlite
  ! grep -q "cannot rollback" err.txt || fail "the cause hidden by the rollback: $(cat err.txt)"
  rm -f dbfull/filler
  [ "$(sqlite3 dbfull/t.sqlite "PRAGMA integrity_check")" = ok ] || fail "the database is damaged"
  [ "$(sqlite3 dbfull/t.sqlite "SELECT count(*) FROM statements")" = "$before" ] || fail "the index changed"
  umount dbfull; trap - EXIT
else
  echo "  (skipped the full-workdir check: needs root and a tmpfs mount)"
fi

# 2. A checker that prints bytes that are not UTF-8 on a rejected output: stored, shown escaped,
# and the cached answer reads back the same.
sed "s|^root: ../..|root: $KFGI_SRC\nbuild_dir: $KFGI_TMP|" "$KFGI_SRC/test/plain-target/plain.yaml" > plain.yaml
printf '#!/bin/sh\ncmp -s "$1" "$2" && exit 0\nprintf "differs \\377\\376 here\\n"\nexit 1\n' > mycheck
chmod +x mycheck && mkdir -p bin && mv mycheck bin/
sed -i 's|^check: .*|check: [mycheck, "{output}", "{expected}"]|' plain.yaml
"$I" --config plain.yaml --db p.sqlite 2>/dev/null
pid_of() { sqlite3 p.sqlite "SELECT id FROM statements WHERE text = '$1'"; }
echo "delete $(pid_of 'if (n % d == 0) return false;')" > wrong.patch
for k in 1 2; do
  PATH="$KFGI_TMP/bin:$PATH" "$E" --config plain.yaml --db p.sqlite --patch wrong.patch > bytes$k.json 2> bytes$k.err \
    || fail "non-UTF-8 checker output (run $k): $(cat bytes$k.err)"
  grep -qF 'check: exit 1: differs \\xFF\\xFE here' bytes$k.json || fail "checker bytes not shown escaped (run $k): $(cat bytes$k.json)"
done
grep -qE '^    "cached": true,$' bytes2.json || fail "the second answer was not the stored one"

# 3. A run program named without a folder is found on PATH (a wrapper that runs the binary).
printf '#!/bin/sh\nexec "$@"\n' > bin/runwrap && chmod +x bin/runwrap
sed -i 's|^run: \["{binary}", "{input}"\]|run: [runwrap, "{binary}", "{input}"]|' plain.yaml
grep -q '^run: \[runwrap' plain.yaml || fail "config rewrite (run)"
"$I" --config plain.yaml --db r.sqlite 2>/dev/null
PATH="$KFGI_TMP/bin:$PATH" "$E" --config plain.yaml --db r.sqlite --reference > wrapped.json 2> wrapped.err \
  || fail "a run program on PATH: $(cat wrapped.err)"

# 4. output: a program that writes its result to a file (here through sh, on PATH): the check
# compares that file; a variant that writes another result is wrong_output.
sed "s|^root: ../..|root: $KFGI_SRC\nbuild_dir: $KFGI_TMP|" "$KFGI_SRC/test/plain-target/plain.yaml" > file.yaml
sed -i -e 's|^run: \["{binary}", "{input}"\]|run: [sh, -c, "\\"$0\\" \\"$1\\" > result.txt", "{binary}", "{input}"]\noutput: result.txt|' file.yaml
grep -q '^output: result.txt' file.yaml || fail "config rewrite (output): $(cat file.yaml)"
"$I" --config file.yaml --db f.sqlite 2>/dev/null
"$E" --config file.yaml --db f.sqlite --reference > fref.json 2> fref.err || fail "reference writing a file: $(cat fref.err)"
fid_of() { sqlite3 f.sqlite "SELECT id FROM statements WHERE text = '$1'"; }
echo "delete $(fid_of 'if (n % d == 0) return false;')" > fwrong.patch
"$E" --config file.yaml --db f.sqlite --patch fwrong.patch > fwrong.json 2> fwrong.err || fail "variant writing a file: $(cat fwrong.err)"
grep -q '^    "outcome": "wrong_output"' fwrong.json || fail "a changed output file was not caught: $(cat fwrong.json)"
echo "delete $(fid_of '++numbers;')" > fsame.patch
"$E" --config file.yaml --db f.sqlite --patch fsame.patch > fsame.json 2> fsame.err || fail "same output file: $(cat fsame.err)"
grep -q '^    "outcome": "ok"' fsame.json || fail "the same output file: $(cat fsame.json)"
sed 's|^output: result.txt|output: ../outside.txt|' file.yaml > badout.yaml
expect_fail 1 "badout.yaml: 'output' '../outside.txt': a file the program writes, relative to the folder it runs in" -- \
  "$E" --config badout.yaml --db f.sqlite --reference

# 5. An output that is an image (a binary PPM, here the program's first six bytes as two pixels):
# kf-report shows it, reference beside variant, with no render section.
# image_report NAME MAGIC SED: the run rewritten by SED to write its first bytes as the PPM
# result.ppm; a search and its report, which shows the reference's picture and member 000's.
image_report() {
  sed -e 's|^output: result.txt|output: result.ppm|' -e "$3" file.yaml > "$1.yaml"
  grep -q "$2" "$1.yaml" || fail "config rewrite ($2): $(cat "$1.yaml")"
  "$I" --config "$1.yaml" --db "$1.sqlite" 2>/dev/null
  "$KFGI_BIN/kf-search" --novelty --config "$1.yaml" --db "$1.sqlite" --run "$1-run" --generations 1 --population 3 \
    > "$1-search.out" 2>&1 || fail "search with a $2 output: $(cat "$1-search.out")"
  "$KFGI_BIN/kf-report" "$1-run" --db "$1.sqlite" --out "$1-report" > "$1-report.out" 2>&1 || fail "$2 report: $(cat "$1-report.out")"
  head -c 2 "$1-report/render-small-reference.ppm" | grep -q "$2" || fail "no $2 reference picture: $(ls "$1-report")"
  [ -s "$1-report/member-000-render.png" ] || fail "the $2 picture was not drawn: $(cat "$1-report.out")"
}
image_report ppm P6 's|> result.txt|> r.txt; { printf \x27P6\\\\n2 1\\\\n255\\\\n\x27; head -c 6 r.txt; } > result.ppm|'
grep -q '!\[output image, reference and variant\](member-000-render.png)' ppm-report/report.md \
  || fail "no output image in the report: $(grep -n -i 'picture\|image' ppm-report/report.md)"
# The same picture as an ASCII PPM (P3, the bytes as numbers): shown as well.
image_report p3 P3 's|> result.txt|> r.txt; { printf \x27P3\\\\n2 1\\\\n255\\\\n\x27; head -c 6 r.txt \| od -An -tu1; } > result.ppm|'

# 6. The sandbox's monitor killed from outside while the variant runs (a user, or the kernel's
# out-of-memory killer choosing it): not the variant's timeout or crash. Killed once: run again,
# the variant's own result stored; killed every time: the evaluation fails, nothing stored.
sed "s|^root: ../..|root: $KFGI_SRC\nbuild_dir: $KFGI_TMP|" "$KFGI_SRC/test/plain-target/plain.yaml" > lost.yaml
# The wrapper sleeps 1.713 s, or 9.713 s while the file hold exists: a run to be killed waits for
# the kill even where this script is starved of CPU by the tests beside it.
printf '#!/bin/sh\nif [ -e %s/hold ]; then sleep 9.713; else sleep 1.713; fi\nexec "$@"\n' "$KFGI_TMP" > bin/slowwrap
chmod +x bin/slowwrap
sed -i 's|^run: \["{binary}", "{input}"\]|run: [slowwrap, "{binary}", "{input}"]|' lost.yaml
grep -q '^run: \[slowwrap' lost.yaml || fail "config rewrite (slowwrap)"
"$I" --config lost.yaml --db l.sqlite 2>/dev/null
PATH="$KFGI_TMP/bin:$PATH" "$E" --config lost.yaml --db l.sqlite --reference > /dev/null 2> lref.err || fail "reference: $(cat lref.err)"
echo "delete $(sqlite3 l.sqlite "SELECT id FROM statements WHERE text = '++numbers;'")" > lsame.patch
# kill_monitors PID N: each time the wrapper sleeps (the variant is running), SIGKILL the
# sandbox's monitor, N times, then let the next run go: the sleep's parent is the wrapper, its
# parent the sandbox's init, and its parent the monitor (the init and the program die with it).
ppid_of() { ps -o ppid= -p "$1" | tr -d ' '; }
kill_monitors() {
  local n=0 s m
  while kill -0 "$1" 2>/dev/null && [ "$n" -lt "$2" ]; do
    s=$(pgrep -f '^sleep 9\.713$' | head -1)
    if [ -n "$s" ]; then
      m=$(ppid_of "$(ppid_of "$(ppid_of "$s")")")
      if [ "$(ps -o comm= -p "$m")" != kf-eval ]; then
        # (A run that ended between the looks, its timeout say, is for the checks below to tell.)
        kill -0 "$s" 2>/dev/null || continue
        fail "the sleep's third ancestor $m is not the sandbox's monitor: $(ps -o pid,ppid,stat,comm -e)"
      fi
      kill -9 "$m" || true; n=$((n + 1))
      [ "$n" -lt "$2" ] || rm -f hold
      while pgrep -f '^sleep 9\.713$' > /dev/null; do sleep 0.05; done
    fi
    sleep 0.05
  done
  rm -f hold
}
lstored() { sqlite3 l.sqlite "SELECT count(*) FROM case_results"; }
# evaluate_killed PATCH N OUT: kf-eval of PATCH with its monitor killed N times; rc its exit.
evaluate_killed() {
  set +e
  touch hold
  PATH="$KFGI_TMP/bin:$PATH" "$E" --config lost.yaml --db l.sqlite --patch "$1" > "$3.json" 2> "$3.err" &
  local pid=$!
  kill_monitors $pid "$2"; wait $pid; rc=$?
  set -e
}
before=$(lstored)
evaluate_killed lsame.patch 1 lost1
[ "$rc" -eq 0 ] || fail "a monitor killed once: exit $rc: $(cat lost1.err)"
grep -q "monitor died after .* before the program's end (killed from outside?), run again" lost1.err || fail "the lost run not said: $(cat lost1.err)"
grep -q '^    "outcome": "ok"' lost1.json || fail "after a lost run: $(cat lost1.json)"
[ "$(lstored)" -eq $((before + 1)) ] || fail "the variant's own result not stored: $before -> $(lstored)"
echo "delete $(sqlite3 l.sqlite "SELECT id FROM statements WHERE text = 'if (n % d == 0) return false;'")" > lwrong.patch
before=$(lstored)
evaluate_killed lwrong.patch 3 lost3
[ "$rc" -ne 0 ] || fail "a monitor killed three times: exit 0: $(cat lost3.json)"
grep -q "the sandbox lost the run of .* in three tries; nothing stored for this variant" lost3.err || fail "the cause not said: $(cat lost3.err)"
[ "$(lstored)" = "$before" ] || fail "a lost run was stored as the variant's: $before -> $(lstored)"
echo ok
