# The engine's safety flags: an edit that makes a non-void function fall off its end is a build
# failure even when the target's config does not ask for -Werror=return-type (it would run as a
# crash, a hang or a wrong answer). A target written here: one .cpp, a config without the flag.
source "$(dirname "$0")/lib.sh"
mkdir -p fall/src
cat > fall/src/f.cpp <<'CPP'
#include <cstdio>
int pick(int x) {
  if (x > 1) {
    return 1;
  } else {
    return 2;
  }
}
int main(int argc, char** argv) {
  std::FILE* f = std::fopen(argv[argc - 1], "w");
  std::fprintf(f, "{\"error\": 0, \"pipelines\": {\"p\": %d}}\n", pick(argc));
  return std::fclose(f);
}
CPP
cat > fall/fall.yaml <<YAML
target: fall
root: .
index:
  files: [src/f.cpp]
  functions:
    pick: {kernel: pick, pipeline: p}
    main: {kernel: main, pipeline: none}
build:
  compile: [g++, -O1, -c, "{source}", -o, "{object}"]
  link: [g++, "{object}", -o, "{binary}"]
run: ["{binary}", --metrics, "{metrics}"]
cases:
  - {name: one, role: train, input: "{root}/src/f.cpp"}
metrics: {accuracy: error}
evaluation: {reference_repeats: 1, workdir: $KFGI_TMP/work}
YAML
"$KFGI_BIN/kf-index" --config fall/fall.yaml --db f.sqlite 2> index.err || fail "kf-index: $(cat index.err)"
"$KFGI_BIN/kf-index" --db f.sqlite --dump > dump.json
id=$(awk '/"id": / { id = $2 } /"text": "return 2;"/ { gsub(/[",]/, "", id); print id; exit }' dump.json)
[ -n "$id" ] || fail "no id for 'return 2;'"
printf 'delete %s\n' "$id" > fall.patch
"$KFGI_BIN/kf-patch" --db f.sqlite check fall.patch > /dev/null || fail "the rules refuse the deletion (the test needs it)"
"$KFGI_BIN/kf-eval" --config fall/fall.yaml --db f.sqlite --patch fall.patch > out.json 2> eval.err || fail "kf-eval: $(cat eval.err)"
grep -q '"outcome": "build_failed"' out.json && grep -q "control reaches end of non-void function" out.json \
  || fail "falling off the end was not a build failure: $(cat out.json)"
# The compiler alone, with the config's flags, takes it (so the engine's flags made the difference).
sed "/return 2;/d" fall/src/f.cpp > alone.cpp
g++ -O1 -c alone.cpp -o alone.o 2> /dev/null || fail "g++ -O1 refuses the variant by itself"
echo ok
