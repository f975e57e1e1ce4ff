#!/usr/bin/env bash
# Render every SVG figure below DIR to PNG (1000 px wide): ./scripts/render_png.sh results/fig12a
set -euo pipefail
dir=${1:?usage: render_png.sh DIR}
command -v rsvg-convert >/dev/null || { echo "needs rsvg-convert (apt-get install librsvg2-bin)" >&2; exit 2; }
find "$dir" -name '*.svg' | while read -r f; do rsvg-convert -w 1000 "$f" -o "${f%.svg}.png"; echo "${f%.svg}.png"; done
