# Helpers for the end-to-end tests. Each test gets a fresh scratch folder in $KFGI_TMP.
set -euo pipefail
: "${KFGI_BIN:?}" "${KFGI_SRC:?}" "${KFGI_TMP:?}"
rm -rf "$KFGI_TMP"; mkdir -p "$KFGI_TMP"; cd "$KFGI_TMP"
fail() { echo "FAIL: $*" >&2; exit 1; }
# expect_fail CODE PATTERN -- CMD...: the command exits with CODE and its stderr matches PATTERN.
expect_fail() {
  local code=$1 pattern=$2; shift 3
  set +e; "$@" >out.txt 2>err.txt; local rc=$?; set -e
  [ "$rc" -eq "$code" ] || fail "$* exited $rc, expected $code; stderr: $(cat err.txt)"
  grep -qE -- "$pattern" err.txt || fail "$*: stderr lacks /$pattern/: $(cat err.txt)"
}
# shrunk_kfusion_config > kfusion.yaml: the real kfusion config, shrunk for tests (16 frames of
# 160x120, 64^3 voxels, one reference run), its data and workspaces in this test's folder.
shrunk_kfusion_config() {
  sed -e "s|^root: ..|root: $KFGI_SRC\nbuild_dir: $KFGI_BIN/..|" \
      -e "s|{root}/data/|$KFGI_TMP/data/|g" \
      -e 's|--frames, "60"|--frames, "16", --width, "160", --height, "120"|g' \
      -e 's|args: \[-c, "1", --timer|args: [-c, "1", -v, "64", --timer|g' \
      -e 's|args: \[-c, "2", |args: [-c, "1", -v, "64", |g' \
      -e "s|^evaluation: {|evaluation: {workdir: $KFGI_TMP/work, |" \
      "$KFGI_SRC/configs/kfusion.yaml"
}
# tiny_config [SETTINGS] > tiny.yaml: the tiny target's config with this test's root, build and
# workspace, one reference run, and SETTINGS (e.g. "cost: counts") added to its evaluation.
tiny_config() {
  sed -e "s|^root: ../..|root: $KFGI_SRC\nbuild_dir: $KFGI_BIN/..|" \
      -e "s|evaluation: {reference_repeats: 3}|evaluation: {reference_repeats: 1, workdir: $KFGI_TMP/work${1:+, $1}}|" \
      "$KFGI_SRC/test/tiny-target/tiny.yaml"
}
# id_of TEXT: the id of the first statement whose text is TEXT in dump.json (kf-index --dump).
id_of() { T="\"text\": \"$1\"," awk '/"id": / { id = $2 } index($0, ENVIRON["T"]) { gsub(/[",]/, "", id); print id; exit }' dump.json; }
