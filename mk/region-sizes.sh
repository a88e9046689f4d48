#!/bin/sh
# Prints text, data and bss of a firmware per memory region, from its ELF and
# its linker map (the map's "Memory Configuration" names the regions), and
# fails when a region holds more than its length. The stack reserve
# (_stack_size) counts against RAM; .data counts in RAM and, as its initial
# image, in FLASH.
#   usage: region-sizes.sh FIRMWARE.elf FIRMWARE.map
set -eu
elf=$1 map=$2
stack=$(arm-none-eabi-nm "$elf" | awk '$3 == "_stack_size" { print $1 }')
arm-none-eabi-size -A -d "$elf" | awk -v stackhex="${stack:-0}" -v map="$map" -v elf="$elf" '
  # hexadecimal text (with or without 0x) to a number, in any awk
  function hex(s,   v, k, c) {
    sub(/^0x/, "", s); v = 0
    for (k = 1; k <= length(s); k++) { c = index("0123456789abcdef", tolower(substr(s, k, 1))); v = v * 16 + c - 1 }
    return v
  }
  BEGIN {
    stack = hex(stackhex)
    while ((getline line < map) > 0) {
      if (line ~ /^Memory Configuration/) on = 1
      else if (line ~ /^Linker script and memory map/) on = 0
      else if (on && split(line, f) >= 3 && f[2] ~ /^0x/ && f[1] != "*default*") {
        n++; name[n] = f[1]; org[n] = hex(f[2]); len[n] = hex(f[3])
      }
    }
    if (!n) { print "region-sizes: no memory regions in " map > "/dev/stderr"; exit 2 }
  }
  NF == 3 && $1 ~ /^\./ && $2 > 0 && $3 > 0 {
    for (r = 1; r <= n; r++) if ($3 >= org[r] && $3 < org[r] + len[r]) break
    if (r > n) next
    if ($1 ~ /bss/) bss[r] += $2
    else if ($1 == ".data") { data[r] += $2; for (q = 1; q <= n; q++) if (name[q] == "FLASH") data[q] += $2 }
    else text[r] += $2
  }
  END {
    printf "%s\n%-8s %10s %10s %10s %10s %10s %10s\n", elf, "region", "text", "data", "bss", "stack", "used", "length"
    bad = 0
    for (r = 1; r <= n; r++) {
      st = name[r] == "RAM" ? stack : 0
      used = text[r] + data[r] + bss[r] + st
      printf "%-8s %10d %10d %10d %10d %10d %10d%s\n", name[r], text[r], data[r], bss[r], st, used, len[r], (used > len[r] ? "  OVERFLOW" : "")
      if (used > len[r]) bad = 1
    }
    exit bad
  }'
