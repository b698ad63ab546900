#!/usr/bin/env bash
# The batch kernels are vectorised: in the built library, each AVX-512 clone of the control
# and physics loops does its arithmetic on zmm registers and each AVX2 clone on ymm
# registers, with no scatter store and no call to sqrt (the file's -fno-math-errno).
# Usage: batch_vectorised.sh OBJDUMP LIBRARY
set -euo pipefail
objdump=$1 library=$2
"$objdump" -d --no-show-raw-insn -C "$library" | awk '
  /^[0-9a-f]+ <.*>:$/ {
    name = $0; current = ""
    if (name ~ /detail::.*(control|physics)_(avx512|avx2)</) {
      match(name, /(control|physics)_(avx512|avx2)<(true|false)>/)
      current = substr(name, RSTART, RLENGTH)
      seen[current] = 1
    }
    next
  }
  current != "" {
    reg = (current ~ /avx512/) ? "%zmm" : "%ymm"
    if ($0 ~ /v(mul|add|sub|div|sqrt)pd/ && index($0, reg) > 0) arithmetic[current]++
    if ($0 ~ /vscatter/) scatter[current]++
    if ($0 ~ /call.*sqrt/) sqrt_calls[current]++
  }
  END {
    bad = 0
    n = 0
    for (f in seen) {
      n++
      printf "%-24s %5d vector arithmetic instructions, %d scatters, %d sqrt calls\n", f, arithmetic[f], scatter[f], sqrt_calls[f]
      if (arithmetic[f] < 200 || scatter[f] > 0 || sqrt_calls[f] > 0) bad = 1
    }
    if (n != 8) { print "expected 8 kernel clones, found " n; bad = 1 }
    exit bad
  }'
