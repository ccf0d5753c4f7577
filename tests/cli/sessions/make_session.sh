#!/usr/bin/env bash
# Re-records tests/cli/sessions/annotate_seed5.jsonl: a scripted annotation session on the
# generated scene of seed 5 (10,000 vertices), run through the CLI's refinement commands, kept as
# a text op log, and the content hash it leads to. Run it when the generator or the segmentation
# changes on purpose: `tests/cli/sessions/make_session.sh build/cli/scenemark`.
set -euo pipefail
sm=${1:?path to the scenemark binary}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export SCENEMARK_AUTHOR="session script"
"$sm" -q generate --seed 5 --vertices 10000 --frames 0 -o "$work/room" >/dev/null
doc="$work/room/scene.smk"
"$sm" -q segment "$doc" >/dev/null
region() { "$sm" regions "$doc" --json | python3 -c "import json,sys; r=sorted(json.load(sys.stdin), key=lambda r:(-r['vertices'], r['id'])); print(r[$1]['id'])"; }
"$sm" merge "$doc" "$(region 5)" "$(region 6)"
"$sm" labels create "$doc" wall --nyu40 1
"$sm" labels create "$doc" floor --nyu40 2
"$sm" label "$doc" floor --region "$(region 0)"
"$sm" label "$doc" wall --region "$(region 1)" --note "north wall"
"$sm" merge "$doc" --points "0.05,1.5,1.2;0.1,2.0,1.5;3.0,3.05,1.2"
# Split the region of most supervertices between its first and last supervertex.
ends=$("$sm" regions "$doc" --json --members | python3 -c "import json,sys; r=max(json.load(sys.stdin), key=lambda r:(len(r['members']), r['id'])); print('%d,%d' % (r['members'][0], r['members'][-1]))")
"$sm" split "$doc" --supervertices "$ends"
"$sm" extract "$doc" --vertices 100,101,102
"$sm" labels rename "$doc" wall "wall (painted)"
"$sm" labels recolor "$doc" floor 8f6a3a
"$sm" log "$doc" --oplog --limit 11 > "$here/annotate_seed5.jsonl"
"$sm" info "$doc" --json | python3 -c "import json,sys; print(json.load(sys.stdin)['content_hash'])" > "$here/annotate_seed5.hash"
echo "recorded $(wc -l < "$here/annotate_seed5.jsonl") changes, content hash $(cat "$here/annotate_seed5.hash")"
