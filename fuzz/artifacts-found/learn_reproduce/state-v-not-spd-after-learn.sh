#!/usr/bin/env bash
# What state-v-not-spd-after-learn makes (CLAMP_FUZZ_SHOW=1), as clamp commands: one demo
# with coordinates near -6e8; the state the full-structure incremental learner writes is
# refused when read back: posterior.steps[0].blocks[0].v is not symmetric positive definite.
# Fixed: V is checked positive definite to rounding relative to its largest entry (it
# is I/β plus sums of e eᵀ near 1e17); `learn` and `update` exit 0.
set -e
printf 't,x,y,dx,dy\n3.916129990972674e-306,0.10196078431372549,-2.125,0.34901960784313724,0.3803921568627451\n0.7568627450980392,-595754915.5137254,-595821443.5080491,3.625,3.625\n1.192156862745098,0.43529411764705883,0.43529411764705883,0.43529411764705883,3.625\n1.3058823529411765,3.625,3.625,0.43529411764705883,0.43529411764705883\n' > demo.csv
clamp learn demo.csv --learner incremental:structure=full,alpha=0.3333333333333333,variance_floor=0.43529411764705883 --align dtw --band 7 --steps 12 -o p.json --state s.json
clamp update --state s.json demo.csv -o p2.json --state-out s2.json   # v: not symmetric positive definite
