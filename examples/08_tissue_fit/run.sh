#!/bin/sh
# Probe the ground-truth block (synthetic capture, 1 % noise), fit both Young's moduli from the
# guess, and print the fitted against the true values. Usage: examples/08_tissue_fit/run.sh [OUT]
set -e
here=$(dirname "$0")
sinew=${SINEW:-build/bin/sinew}
out=${1:-results/08_tissue_fit}
"$sinew" capture-synth "$here/truth.json" -o "$out/capture" --noise 0.01 --measurements 5 --markers 40 --seed 1
"$sinew" fit "$here/guess.json" "$out/capture/measurements.json" -o "$out/fit" --parameters per-region
echo "true: material_0 (matrix) E = 2e4 Pa, material_1 (ball) E = 1e5 Pa"
echo "per-marker residuals: $out/fit/residuals.csv; fitted field: $out/fit/fitted_parameters.vtu"
