#!/bin/sh
# Renders the validation split (benchmarks/validation/specs) into build/validation (or $1) byte for byte, with
# models/ beside it, and checks it against benchmarks/validation/SHA256SUMS; does nothing when already rendered and identical.
set -e; cd "$(dirname "$0")/.."; out="${1:-build/validation}"; sums="$PWD/benchmarks/validation/SHA256SUMS"
if (cd "$out" 2>/dev/null && sha256sum --quiet --strict -c "$sums" >/dev/null 2>&1); then echo "$out: validation split up to date"; else build/modelseg synth --root "$out" --specs benchmarks/validation/specs && mkdir -p "$out/models" && cp models/*.ply models/models.json "$out/models/" && (cd "$out" && sha256sum --quiet --strict -c "$sums") && echo "$out: validation split rendered"; fi
