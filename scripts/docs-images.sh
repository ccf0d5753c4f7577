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
