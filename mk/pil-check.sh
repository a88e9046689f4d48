#!/bin/sh
# The processor-in-the-loop check of `make pil-check`: a table learned by
# `evite explore --target epuck2` runs in closed loop with the firmware on
# QEMU and, with the same seed, in the host simulator; the per-epoch p1, p2
# and collisions must be the same bytes. Then the firmware must refuse an
# update whose CRC is wrong (and run on unchanged, so the bytes stay the
# same) and a table larger than it was built for, saying which size. The
# table must drive all three modes (babbling, curious, exploratory).
#   usage: pil-check.sh EVITE_CONTROLLER DIR ARENA EPOCHS STEPS SEED
#   (EVITE_PIL_FIRMWARE set, and EVITE_PIL_MAX_S, its n_s capacity, below 40)
set -eu
bin=$1 dir=$2 arena=$3 epochs=$4 steps=$5 seed=$6
max_s=${EVITE_PIL_MAX_S:?the n_s capacity of the firmware}
table=$dir/explore/tables.evtab
py=$(dirname "$bin")/python
fail() { echo "pil-check: $*" >&2; exit 1; }

run="--table $table --arena $arena --epochs $epochs --steps $steps --seed $seed"
"$bin" sim $run > "$dir/sim.csv"
"$bin" pil $run --icount > "$dir/pil.csv" 2> "$dir/pil.err" || { cat "$dir/pil.err" >&2; fail "the closed-loop run failed"; }
if ! cmp -s "$dir/sim.csv" "$dir/pil.csv"; then
  diff "$dir/sim.csv" "$dir/pil.csv" | head -20 >&2
  fail "QEMU closed loop differs from evite-controller sim"
fi
echo "pil-check: QEMU closed loop = host simulator, $epochs epochs x $steps steps: $(tr '\n' ' ' < "$dir/pil.csv")"
grep "^firmware:" "$dir/pil.err"
# the learned table must drive every mode, so that the comparison covers the curious and exploratory paths
for mode in curious exploratory; do
  grep -Eq "$mode [1-9][0-9]* steps" "$dir/pil.err" || fail "no $mode step in the closed loop: learn the table longer"
done

# an update with one payload byte flipped: refused for its CRC, the run goes on unchanged
"$py" - "$table" "$dir/bad-crc.evtab" <<'PY'
import sys
data = bytearray(open(sys.argv[1], "rb").read())
data[100] ^= 0x01
open(sys.argv[2], "wb").write(bytes(data))
PY
"$bin" pil $run --update "$dir/bad-crc.evtab" --update-epoch 1 > "$dir/pil-bad-update.csv" 2> "$dir/pil-bad-update.err" \
  || { cat "$dir/pil-bad-update.err" >&2; fail "the run with a bad update failed"; }
grep -q "update before epoch 1: refused table_bad_crc" "$dir/pil-bad-update.err" || { cat "$dir/pil-bad-update.err" >&2; fail "a bad CRC was not refused"; }
cmp -s "$dir/sim.csv" "$dir/pil-bad-update.csv" || fail "a refused update changed the controller"
echo "pil-check: update with a bad CRC refused, the run unchanged"

# a good update (the tables as exploration began) is taken: the epochs before it are unchanged
"$bin" pil $run --update "$dir/explore/tables-initial.evtab" --update-epoch 2 > "$dir/pil-update.csv" 2> "$dir/pil-update.err" \
  || { cat "$dir/pil-update.err" >&2; fail "the run with an update failed"; }
grep -q "update before epoch 2: ok slot=B" "$dir/pil-update.err" || { cat "$dir/pil-update.err" >&2; fail "a good update was not taken"; }
head -3 "$dir/sim.csv" > "$dir/sim-head.csv"  # the header and epochs 0, 1
head -3 "$dir/pil-update.csv" | cmp -s "$dir/sim-head.csv" - || fail "the epochs before an update differ from sim"
echo "pil-check: a good update taken before epoch 2: $(grep 'update before' "$dir/pil-update.err")"

# a table with more sensor clusters than the firmware holds: refused at boot, naming the size
"$py" - "$dir/too-large.evtab" <<'PY'
import sys
import numpy as np
from evite import tables
rng = np.random.default_rng(0)
t = tables.empty_tables(rng.uniform(0, 4095, (40, 8)).astype(np.float32), np.zeros((4, 2), np.float32),
                        np.full((4, 2), -10, np.float32), np.full((4, 2), 10, np.float32), lam=500, mu=60)
tables.write_tables(sys.argv[1], t)
PY
if "$bin" pil --table "$dir/too-large.evtab" --arena "$arena" --epochs 1 --steps 1 --seed 0 > /dev/null 2> "$dir/too-large.err"; then
  fail "a table of 40 sensor clusters was accepted"
fi
grep -q "table needs n_s = 40 > $max_s compiled" "$dir/too-large.err" || { cat "$dir/too-large.err" >&2; fail "no reason for the refusal"; }
echo "pil-check: $(cat "$dir/too-large.err")"
