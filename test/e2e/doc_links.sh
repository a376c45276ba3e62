# Every relative link of the README, docs/, the target's README and results/ resolves, anchors
# included (scripts/check-links.py); and the checker does find a broken one.
source "$(dirname "$0")/lib.sh"
python3 "$KFGI_SRC/scripts/check-links.py" "$KFGI_SRC" > links.txt 2> links.err || fail "broken links: $(cat links.txt)"
mkdir -p tree/docs
printf '# Top\n[ok](docs/a.md#the-part) [gone](docs/missing.md) [far](https://example.org/x)\n' > tree/README.md
printf '# A\n## The part\n[back](../README.md#top) [bad anchor](../README.md#nowhere)\n```\n[in code](nope.md)\n```\n' > tree/docs/a.md
expect_fail 1 "check-links: 2 Markdown files, 2 broken link" -- python3 "$KFGI_SRC/scripts/check-links.py" tree
grep -qx "README.md:2: docs/missing.md (no such file)" out.txt || fail "missing file not named: $(cat out.txt)"
grep -qx "docs/a.md:3: ../README.md#nowhere (no such heading)" out.txt || fail "bad anchor not named: $(cat out.txt)"
echo "doc_links: ok"
