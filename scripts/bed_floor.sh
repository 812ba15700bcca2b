#!/bin/bash
# What a bed made from a data file costs at best: re-run a bed's own relaxation or wetting deck from the
# bed's settled bed.data (its exact rest positions, but no contact history, which a data file cannot carry)
# and print the steps and CPU seconds it takes to pass the rest test again, beside the bed's own.
# Usage: scripts/bed_floor.sh BEDS_DIR BED_ID OUT_DIR   (BEDS_DIR: a workspace's beds/ or a bed store)
set -eu
src=$1/$2
out=$3/$2
grep -q '^read_data parent.data' "$src/in.bed" || { echo "$2: not made from a parent bed (no parent.data)" >&2; exit 2; }
rm -rf "$out"; mkdir -p "$out"; cd "$out"
cp "$src/in.bed" .; cp "$src/bed.data" parent.data
/usr/bin/time -f "%U" -o cpu.txt stdbuf -oL liggghts -in in.bed > out.txt 2>&1
last_step() { awk '$1 ~ /^[0-9]+$/ && NF==5' "$1" | tail -1 | awk '{print $1}'; }
own_cpu=$(python3 -c "import json,sys; print(round(json.load(open(sys.argv[1]))['cpu_time_s'], 2))" "$src/status.json")
settled=$(grep -c CAMPAIGN_SETTLED out.txt || true)
echo "$2 from_rest_steps $(last_step log.liggghts) from_rest_cpu_s $(cat cpu.txt) own_steps $(last_step "$src/log.liggghts") own_cpu_s $own_cpu settled $settled"
