#!/usr/bin/env bash
# Remakes the pictures of docs/walkthrough.md with the project's own commands.
set -euo pipefail
cd "$(dirname "$0")/.."
sm=build/cli/scenemark
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
$sm -q generate --seed 1 --vertices 150000 --frames 12 -o "$work/room"
$sm -q render "$work/room/scene.smk" --view iso --width 800 --height 600 -o docs/images/scene_iso.png
$sm -q render "$work/room/scene.smk" --view frame:4 -o docs/images/frame4.png
$sm -q render "$work/room/ground_truth.smk" --view iso --color-by label --width 800 --height 600 -o docs/images/ground_truth_labels.png
$sm -q render "$work/room/ground_truth.smk" --view top --color-by region --width 800 --height 600 -o docs/images/ground_truth_regions_top.png
$sm -q import "$work/room/scene.ply" -o "$work/scene.smk"
$sm -q segment "$work/scene.smk"
$sm -q render "$work/scene.smk" --view iso --color-by supervertex --width 800 --height 600 -o docs/images/supervertices.png
$sm -q render "$work/scene.smk" --view iso --color-by region --width 800 --height 600 -o docs/images/regions.png
# Refinement: label the floor by a 3D point and two walls by pixels of the iso view, then render by label.
$sm -q labels create "$work/scene.smk" floor --nyu40 2
$sm -q labels create "$work/scene.smk" wall --nyu40 1
$sm -q label "$work/scene.smk" floor --points "2.0,2.0,0.0"
$sm -q label "$work/scene.smk" wall --screen "300,150" --view iso --size 800x600
$sm -q label "$work/scene.smk" wall --screen "700,200" --view iso --size 800x600
$sm -q render "$work/scene.smk" --view iso --color-by label --width 800 --height 600 -o docs/images/refined_labels.png
# Object search (spec/search.md): the chair under a 3D point as the template, every proposal coloured.
$sm -q search "$work/scene.smk" --points "2.37,1.11,0.46" --png docs/images/search_hits.png >/dev/null
# 2D masks (spec/frames2d.md): the ground truth projected into frame 4, aligned, by label.
$sm -q project "$work/room/ground_truth.smk" --depth-test
$sm -q mask overlay "$work/room/ground_truth.smk" --frame 4 --color-by label -o docs/images/frame4_masks.png
$sm -q project "$work/room/ground_truth.smk" --align --depth-test --frames 4
$sm -q mask overlay "$work/room/ground_truth.smk" --frame 4 --color-by label -o docs/images/frame4_masks_aligned.png
# A whole dataset (spec/dataset.md): six generated rooms planned, run two at a time, collected.
for i in 1 2 3 4 5 6; do
  $sm -q generate --seed $((40 + i)) --vertices 40000 --frames 2 --width 160 --height 120 -o "$work/dataset/room_$i"
done
$sm -q dataset plan "$work/dataset" --layout generated -o "$work/dataset_work" >/dev/null
$sm -q dataset run "$work/dataset_work" -j 2 >/dev/null
cp "$work/dataset_work/contact_sheet.png" docs/images/dataset_contact_sheet.png  # docs/walkthrough.md §12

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

# The desktop app (docs/walkthrough.md §9, README) on the refined scene, under its own Xvfb, driven by
# a --self-test script of real input events (app/self_test.hpp); `import` (ImageMagick) grabs
# the window while the script waits for it.
app=build/app/scenemark-app
if [ -x "$app" ] && command -v Xvfb >/dev/null && command -v import >/dev/null; then
  display=:97
  Xvfb "$display" -screen 0 1280x860x24 -nolisten tcp &
  xvfb=$!
  trap 'kill "$xvfb"; rm -rf "$work"' EXIT
  for i in 1 2 3 4 5 6 7 8 9 10; do [ -e "/tmp/.X11-unix/X${display#:}" ] && break; sleep 0.3; done
  $sm -q save "$work/scene.smk"
  # The 2D panel needs a segmented document with frames: the generated room itself.
  $sm -q segment "$work/room/scene.smk"
  $sm -q save "$work/room/scene.smk"
  n=$($sm log "$work/scene.smk" | grep -c '^ *[0-9]')
  cat > "$work/app.txt" <<SCRIPT
expect-changes $n
expect-view-ready
stroke shift
expect-changes $((n + 1))
click-stroke-start
expect-selected
key 2
expect-changes $((n + 2))
ready $work/shot-regions
wait-file $work/shot-regions-done
color-by label
ready $work/shot-labels
wait-file $work/shot-labels-done
history-activate $n
expect-changes $((n + 4))
color-by region
ready $work/shot-history
wait-file $work/shot-history-done
color-by rgb
tab search
select-point 2.37,1.11,0.46
click-button Add selected
click-button Search
expect-searches 1
expect-proposals 1
ready $work/shot-search
wait-file $work/shot-search-done
open $work/room/scene.smk
expect-view-ready
tab frame
click-button Project
expect-masks 12
ready $work/shot-frame
wait-file $work/shot-frame-done
quit
SCRIPT
  DISPLAY=$display LIBGL_ALWAYS_SOFTWARE=1 GDK_BACKEND=x11 NO_AT_BRIDGE=1 \
    "$app" "$work/scene.smk" --size 1280x860 --self-test "$work/app.txt" &
  pid=$!
  for shot in regions labels history search frame; do
    while [ ! -e "$work/shot-$shot" ]; do kill -0 "$pid" || exit 1; sleep 0.2; done
    sleep 0.5  # the last repaint
    DISPLAY=$display import -window root "docs/images/app_$shot.png"
    touch "$work/shot-$shot-done"
  done
  wait "$pid"
fi
