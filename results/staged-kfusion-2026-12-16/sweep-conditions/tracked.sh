#!/usr/bin/env bash
# tracked.sh PATCH OUTDIR: the variant built as kf-eval builds it, run on the held-out cases; prints frames/tracked
set -euo pipefail
P=$1; O=$2; B=$PWD/build; mkdir -p $O
build/bin/kf-patch --db mutation-db/kfusion.sqlite apply $P --out $O/src >/dev/null
g++ -std=c++20 -O3 -DNDEBUG -I$PWD/target-kfusion/include -c $O/src/target-kfusion/src/kernels.cpp -o $O/k.o
g++ $O/k.o $B/lib/libkfusion_bench_main.a $B/lib/libkfusion_core.a $B/lib/libkfusion_scene.a $B/lib/libkfusion_solve.a $B/lib/libkfusion_io.a $B/lib/libkfusion_ate.a -lyaml-cpp -lopencv_imgcodecs -lopencv_imgproc -lopencv_core -o $O/bench
for c in lr-kt0 lr-kt2; do $O/bench -i data/$c-60 -q --metrics $O/$c.json -c 2 --timer cpu >/dev/null; python3 -c "import json,sys; m=json.load(open('$O/$c.json')); print('$c', {k:m[k] for k in m if k in ('frames','tracked','integrated','status','ate','accuracy')})"; done
