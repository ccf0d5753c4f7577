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
# 2D masks (spec/frames2d.md): the ground truth projected into frame 4, aligned, by label.
$sm -q project "$work/room/ground_truth.smk" --depth-test
$sm -q mask overlay "$work/room/ground_truth.smk" --frame 4 --color-by label -o docs/images/frame4_masks.png
$sm -q project "$work/room/ground_truth.smk" --align --depth-test --frames 4
$sm -q mask overlay "$work/room/ground_truth.smk" --frame 4 --color-by label -o docs/images/frame4_masks_aligned.png
