#!/usr/bin/env bash
# Benchmark (SPEC §9) and keep the result with the revision: ./scripts/bench.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release
mkdir -p results
rev=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
out=$(./target/release/xwind bench)
echo "$out"
printf '{"rev":"%s","date":"%s","bench":%s}\n' "$rev" "$(date -u +%FT%TZ)" "$out" >> results/bench.jsonl
