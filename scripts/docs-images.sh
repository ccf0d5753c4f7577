#!/usr/bin/env bash
# Remakes the pictures of docs/walkthrough.md by running the walk-through itself (spec/docs.md
# DOC-4): every picture is copied from the folder its block ran in, so the pictures are made by
# exactly the commands the text shows. Add --update to rewrite the quoted figures too.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 scripts/doc_test.py --images "$@" docs/walkthrough.md

# The one picture the walk-through's blocks cannot make: a real photo's masks, from the real scan
# of ../shared/data (never shipped as data; only the tool's overlays are kept).
sm=build/cli/scenemark
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A real photo (docs/walkthrough.md §10, spec/frames2d.md FR2D-21 …): scene0000_00's frame 0 from
# ../shared/data, projected, aligned by the paper's DP alone, and aligned with the supported-change
# rules; only the tool's overlays are kept (cropped to the desk, side by side, as one small PNG),
# never the photo. Skipped without the data.
data=${SM_SHARED_DATA:-$(cd .. && pwd)/shared/data}
[ -d "$data" ] || data=/work/shared/data
scan=$data/scannet/scene0000_00
if [ -f "$scan/scene0000_00.aggregation.json" ] && [ -f "$data/scannet/scene0000_00-frames/color/0.jpg" ] && command -v convert >/dev/null; then
  real=$work/real
  mkdir -p "$real"
  cp -r "$data/scannet/scene0000_00-frames/." "$real/"
  $sm -q import scannet "$scan" -o "$real/s.smk" --tsv "$scan/scannet-labels.combined.tsv" --allow-unknown-labels
  $sm -q frames add "$real/s.smk" --trajectory "$real/pose" --format scannet --intrinsics "$real/intrinsic/intrinsic_color.txt" \
      --width 1296 --height 968 --color 'color/{}.jpg'
  $sm -q project "$real/s.smk" --frames 0
  $sm -q mask overlay "$real/s.smk" --frame 0 --opacity 0.4 -o "$real/projected.png"
  $sm -q project "$real/s.smk" --frames 0 --align --nearest-candidates --keep-unsupported
  $sm -q mask overlay "$real/s.smk" --frame 0 --opacity 0.4 -o "$real/paper.png"
  $sm -q project "$real/s.smk" --frames 0 --align
  $sm -q mask overlay "$real/s.smk" --frame 0 --opacity 0.4 -o "$real/aligned.png"
  $sm -q eval align "$real/s.smk" --frames 0
  for f in projected paper aligned; do convert "$real/$f.png" -crop 760x520+520+300 +repage -resize 50% "$real/$f.crop.png"; done
  convert "$real/projected.crop.png" "$real/paper.crop.png" "$real/aligned.crop.png" +append -colors 128 docs/images/real_photo_masks.png
fi
