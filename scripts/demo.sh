#!/usr/bin/env bash
# The main job on the bundled sample scene: installs what is needed, builds, generates the
# sample (a furnished room with RGB-D frames and ground truth), runs the pipeline as far as it
# exists, and writes PNG renders. Everything lands in out/sample/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target scenemark
sm=build/cli/scenemark
out=out/sample
mkdir -p out

echo "== generating the sample scene (seed 1) =="
$sm generate --seed 1 --vertices 150000 --frames 20 --depth-noise 1 --misregistration 2 -o "$out" --force

echo "== importing its mesh as an annotator would receive it =="
$sm import "$out/scene.ply" -o "$out/imported.smk" --force
if $sm --help | grep -q "^  segment"; then
  echo "== automatic segmentation =="
  $sm segment "$out/imported.smk"
  $sm eval oce "$out/imported.smk" --truth "$out/ground_truth.smk" --level supervertex
  $sm eval oce "$out/imported.smk" --truth "$out/ground_truth.smk" --level region
  $sm eval oce "$out/imported.smk" --truth "$out/ground_truth.smk" --level region --boundary-tolerance 1
  echo "== refinement: label the floor by a 3D point; what a simulated annotator still needs =="
  $sm labels create "$out/imported.smk" floor --nyu40 2
  $sm label "$out/imported.smk" floor --points "1.0,1.0,0.0"
  $sm eval effort "$out/imported.smk" --truth "$out/ground_truth.smk"
fi
$sm info "$out/imported.smk"
$sm verify "$out/imported.smk"

echo "== exports and pictures =="
$sm -q export ply "$out/imported.smk" --color-by region -o "$out/regions.ply"
$sm -q render "$out/scene.smk" --view iso --color-by rgb -o "$out/scene_iso.png"
$sm -q render "$out/scene.smk" --view top --color-by rgb -o "$out/scene_top.png"
$sm -q render "$out/ground_truth.smk" --view iso --color-by label -o "$out/ground_truth_labels.png"
$sm -q render "$out/imported.smk" --view iso --color-by region -o "$out/regions_iso.png"
$sm -q render "$out/imported.smk" --view iso --color-by label -o "$out/labels_iso.png"
$sm -q render "$out/scene.smk" --view frame:5 --color-by rgb -o "$out/frame5.png"

cat <<DONE

Outputs in $out/:
  scene.smk, ground_truth.smk   the generated scene and its ground truth (scenemark documents)
  imported.smk                  the mesh imported from scene.ply$($sm --help | grep -q "^  segment" && echo ", segmented")
  color/ depth/ instance/       RGB-D frames and ground-truth instance masks, trajectory.log
  regions.ply                   the mesh coloured by region
  scene_iso.png scene_top.png ground_truth_labels.png regions_iso.png labels_iso.png frame5.png
DONE
