#!/bin/sh
# The nanoflann target's check: check.sh OUTPUT EXPECTED. Both are one line per query with the
# squared distances of its k neighbours, sorted. Exit 1 when the shapes differ (a line or a
# distance missing, a word not a number). Otherwise prints the mean over the queries of the
# ratio of the sum of the found distances to that of the expected ones: 1 for the exact
# neighbours, more for worse ones (kfgi's accuracy, lower is better).
awk -v expected="$2" '
  function bad(why) { print FILENAME ": line " FNR ": " why; failed = 1; exit 1 }
  {
    if ((getline line < expected) <= 0) bad("more lines than the expected output")
    n = split(line, want, " ")
    if (NF != n) bad(NF " distances, expected " n)
    got = 0; ref = 0
    for (i = 1; i <= NF; ++i) {
      if ($i !~ /^[0-9.eE+-]+$/) bad("not a number: " $i)
      got += $i; ref += want[i]
    }
    sum += (ref > 0 ? got / ref : (got > 0 ? 2 : 1)); ++lines
  }
  END {
    if (failed) exit 1
    if ((getline line < expected) > 0) { print FILENAME ": fewer lines than the expected output"; exit 1 }
    if (lines == 0) { print "empty output"; exit 1 }
    printf "ratio %.9f\n", sum / lines
  }' "$1"
