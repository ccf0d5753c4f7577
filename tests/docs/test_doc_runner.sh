#!/usr/bin/env bash
# The doc runner itself (spec/docs.md DOC-2, DOC-3, DOC-5): a quoted figure that is wrong fails
# and is reported with the printed one; --update rewrites it in place, keeping the line's
# spacing, after which the document passes; a not-run block whose flags the parser refuses fails.
# Usage: test_doc_runner.sh RUNNER SCENEMARK
set -u
runner=$1 binary=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$(dirname "$0")/runner_fixture.md" "$work/doc.md"
fail() { echo "FAILED: $*"; exit 1; }

out=$(python3 "$runner" --binary "$binary" "$work/doc.md" 2>&1) && fail "a wrong figure passed: $out"
grep -q "figures differ" <<<"$out" || fail "no figure mismatch reported: $out"
grep -q "printed: the answer is 41, give or take 0.5" <<<"$out" || fail "the printed line is not shown: $out"

python3 "$runner" --binary "$binary" --update "$work/doc.md" >/dev/null 2>&1 || fail "--update did not leave a passing document"
grep -qx "the answer is 41, give or take 0.5" "$work/doc.md" || fail "the figure was not rewritten"
grep -qx "mesh          10119 vertices, … faces, colours" "$work/doc.md" || fail "a correct line was changed"
python3 "$runner" --binary "$binary" "$work/doc.md" >/dev/null 2>&1 || fail "the updated document does not pass"

sed -i 's/sm info absent.smk --json/sm info absent.smk --jsonn/' "$work/doc.md"
out=$(python3 "$runner" --binary "$binary" "$work/doc.md" 2>&1) && fail "a misspelt flag in a not-run block passed"
grep -q "usage error (exit 2)" <<<"$out" || fail "the usage error is not named: $out"
echo "ok"
