#!/usr/bin/env bash
# tests/scenes/docs_test.sh — docs/scenes.md's key reference is the key tables'
# own listing: the text between its BEGIN/END generated markers equals
# `flexode-run --help-keys --markdown`, so the docs cannot drift from the code.
# Negative control: a doctored copy (one default changed) must differ.
# Usage: docs_test.sh FLEXODE-RUN DOCS/SCENES.MD
set -u
RUN="$1"; DOC="$2"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$RUN" --help-keys --markdown > "$T/gen" || { echo "FAIL --help-keys --markdown"; exit 1; }
sed -n '/^<!-- BEGIN generated: flexode-run --help-keys --markdown -->$/,/^<!-- END generated -->$/p' "$DOC" | sed '1d;$d' > "$T/doc"
[ -s "$T/doc" ] || { echo "FAIL no generated section in $DOC"; exit 1; }
if cmp -s "$T/gen" "$T/doc"; then echo "ok   docs/scenes.md key reference = flexode-run --help-keys --markdown ($(wc -l < "$T/gen") lines)"
else echo "FAIL docs/scenes.md differs from the key tables (regenerate it):"; diff "$T/doc" "$T/gen" | head -20; exit 1; fi
sed 's/| `15586` |/| `15587` |/' "$T/doc" > "$T/bad"
cmp -s "$T/gen" "$T/bad" && { echo "FAIL negative control: a changed default went unseen"; exit 1; }
echo "ok   negative control: a changed default is seen"
