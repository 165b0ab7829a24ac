#!/usr/bin/env bash
# Draws the golden case's charts, and the LRV example's wheel chart, into docs/charts/ (SVG and
# CSV, committed), and the same charts as PNG (bdtm's own rendering, with the bundled DejaVu
# Sans, 1920x1200 pixels) into a scratch folder, or the folder given, for a look.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --quiet -- chart all --out docs/charts
# The golden case has no rigid wheels: Wong and Reece's curves are the LRV's (named after its
# scenario file, lrv-lunar.wheel-vs-slip-lrv.svg).
cargo run --release --quiet -- chart wheel-vs-slip examples/lrv-lunar.toml --out docs/charts
png=${1:-$(mktemp -d)}
mkdir -p "$png"
cargo run --release --quiet -- chart all --out "$png" --format png > /dev/null
cargo run --release --quiet -- chart wheel-vs-slip examples/lrv-lunar.toml --out "$png" \
    --format png > /dev/null
echo "PNG renderings in $png"
