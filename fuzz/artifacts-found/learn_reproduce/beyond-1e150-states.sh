#!/usr/bin/env bash
# What fuzz/artifacts-found/learn_reproduce/beyond-1e150-states makes (CLAMP_FUZZ_SHOW=1),
# as clamp commands: `learn` writes a prior with |phi| = 8e150 and |u| = 3.9e156 from one
# demo; `reproduce` exits 0 (verdict valid) and writes out.csv with x = -7.6e158 at
# t = 888875, which `clamp inspect out.csv` (any trajectory reader) refuses: beyond 1e150.
# Fixed: `reproduce` refuses to write it (exit 1): "numerical failure: the trajectory
# reaches -7.6e155, beyond what clamp reads back (±1e150); nothing written"
# (clamp_api::io::check_readable).
set -e
printf 't,x,dx\n-13.875,15.0,1000000.0\n999986.125,1000000.0,1000000.0\n1999986.125,1000000.0,1000000.0\n2999986.125,1000000.0,1000000.0\n3999986.125,1000000.0,2.2250738585072014e-308\n' > demo.csv
clamp learn demo.csv --learner incremental:alpha=1e150,variance_floor=11.5 --align dtw --band 6 --velocity given --steps 9 -o p.json
clamp reproduce --prior p.json --solver gauss-newton:max_iterations=1 --coarse off --refine-passes 0 -o out.csv
clamp inspect out.csv
