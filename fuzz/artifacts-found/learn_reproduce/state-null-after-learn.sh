#!/usr/bin/env bash
# What state-null-after-learn makes (CLAMP_FUZZ_SHOW=1), as clamp commands: one demo with
# x = -6.9e85 (accepted: below 1e150); the full-structure incremental learner's state
# overflows (V) and is written with `null`; `clamp update` then refuses it.
# Fixed: `learn` refuses the demo (exit 2, naming demo.csv): the incremental learner
# checks each state it would reach as a state file is checked on reading.
set -e
printf 't,x,y,dx,dy\n-4.643398383407494e-226,15.0,-12.375,0.403921568627451,0.6470588235294118\n0.40784313725490196,-6.899140975684784e85,-571442051.5137254,3.625,0.43529411764705883\n0.8431372549019608,0.43529411764705883,0.43529411764705883,0.45098039215686275,13.875\n4.4681372549019605,0.43529411764705883,3.625,0.43529411764705883,0.5647058823529412\n' > demo.csv
clamp learn demo.csv --learner incremental:structure=full,alpha=0.3333333333333333,variance_floor=0.43529411764705883 --align dtw --band 7 --steps 12 -o p.json --state s.json
clamp update --state s.json demo.csv -o p2.json --state-out s2.json   # invalid type: null, expected f64
