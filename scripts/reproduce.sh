#!/usr/bin/env bash
# Reproduce the paper's figures: ./scripts/reproduce.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release
./target/release/xwind reproduce "$@"
