#!/usr/bin/env bash
# Draws the golden case's charts, and the LRV example's wheel chart, into docs/charts/ (SVG and CSV,
# committed) and renders each SVG to PNG in a scratch folder for a look (needs rsvg-convert:
# apt-get install librsvg2-bin).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --quiet -- chart all --out docs/charts
# The golden case has no rigid wheels: Wong and Reece's curves are the LRV's.
cargo run --release --quiet -- chart wheel-vs-slip examples/lrv-lunar.toml --out docs/charts
png=${1:-$(mktemp -d)}
mkdir -p "$png"
for svg in docs/charts/*.svg; do
    rsvg-convert "$svg" -o "$png/$(basename "${svg%.svg}").png"
done
echo "PNG renderings in $png"
