#!/bin/bash
# Continued L = 50 d piles (docs/dem.md "L = 50 d continued piles"): L = 50 d piles continued from
# one grown R = 0 pile (INIT, e.g. `magpile pile --set time.duration=40 --out pile_R0.h5`), 30 s
# each, time averages from 10 s; R = 5 with and without multiple time stepping (k = 20).
# Usage: M=build/magpile INIT=pile_R0.h5 bench/report_runs.sh A & bench/report_runs.sh B   (two cores)
#        bench/report_runs.sh K 50 20   (R = 5 at MTS k = 50 and 20: R5_k50.h5, R5_k20.h5)
# then: magpile couple paired R0.h5 R2_mts.h5 R5_mts.h5 R10_mts.h5 -o L50_paired.h5
M=${M:-build/magpile}
INIT=${INIT:-pile_R0.h5}
COMMON="--initial $INIT --set time.duration=30 --set observables.average_from=10 --set observables.wait_for_outflow=false"
MTS="--set magnet.mts_every=20 --set magnet.mts_split=2.5 --set magnet.mts_switch=1"
run() { name=$1; shift; /usr/bin/time -f "%e s wall %U s user" -o $name.time env OMP_NUM_THREADS=1 $M pile $COMMON "$@" --out $name.h5 --json > $name.json 2> $name.err; }
if [ "$1" = K ]; then  # bench/report_runs.sh K 50 20: R = 5 with MTS at each outer step k given
  shift
  for k in "$@"; do run R5_k$k --set magnet.R=5 --set magnet.mts_every=$k --set magnet.mts_split=2.5 --set magnet.mts_switch=1; done
elif [ "$1" = A ]; then
  run R5_k1 --set magnet.R=5
  run R0 --set magnet.R=0
else
  run R2_mts --set magnet.R=2 $MTS
  run R5_mts --set magnet.R=5 $MTS
  run R10_mts --set magnet.R=10 $MTS
fi
