#!/usr/bin/env bash
# The belt-speed calibration on the 633 chute, as a round trip (the seed's measured strip has
# no coordinates in the thesis): the impact zone that 2.6 m/s wears on the deflector plate is
# written as a strip mesh, then the search starts from 3.0 m/s and must come back to 2.6.
# Then the same from a plant bag whose belt speed sensor reads 10 % high: the search starts at
# the sensor's mean and says how far it is off.
# Usage (from the repository root): [DEVICE=cpu] [OUT=DIR] tools/belt_speed_633.sh
set -e
OUT=${OUT:-docs/reports/belt_speed_633}
DEVICE=${DEVICE:-cpu}
RUN="python3 -m dem_twin.cli calibrate belt-speed config/scenes/chute_633.yaml --device $DEVICE"
RUN="$RUN --warmup ${WARMUP:-1.5} --span ${SPAN:-1.0} --windows 4"
mkdir -p "$OUT"
(time $RUN --measure 2.6 --wall deflector_plate --write-strip "$OUT/strip_2.6.stl" \
    --out "$OUT/zone_2.6.json") 2>&1 | tee "$OUT/measure.log"
(time $RUN --strip "$OUT/strip_2.6.stl" --start 3.0 --step -0.3 --out "$OUT/search.json") 2>&1 \
    | tee "$OUT/search.log"
# From a plant's bag: its belt speed sensor reads 2.86 m/s (10 % over the 2.6 the wear says),
# 500 t/h and 5 wt % held from the bag.
python3 tools/make_plant_bag.py "$OUT/plant_inputs.mcap" --belt-speed 2.86 --feed-rate 500 \
    --moisture 5 --noise 0.01
(time $RUN --strip "$OUT/strip_2.6.stl" --bag "$OUT/plant_inputs.mcap" --step -0.3 \
    --out "$OUT/search_bag.json") 2>&1 | tee "$OUT/search_bag.log"
