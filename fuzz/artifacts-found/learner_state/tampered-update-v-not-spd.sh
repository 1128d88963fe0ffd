#!/usr/bin/env bash
# tampered-update-v-not-spd.json is clamp learn --state's state of two 1-D demos with
# steps[1].blocks[0].l[1][0], v[1][1] and steps[2]'s l edited (and a plain_scatter of
# 1e-12). It passes the state's checks; after one more demo the state written has a V that
# is not SPD, so the next update refuses it.
# Fixed: the incremental learner refuses a demo that would leave a state that does not
# read back. (This file's pipeline.reference is also cut short, which `clamp update`
# refuses on reading; the fuzz target reads the posterior alone.)
set -e
printf 't,x\n0,0\n1,0.3\n2,0.7\n3,1\n' > c.csv
cp "$(dirname "$0")/tampered-update-v-not-spd.json" s.json
clamp update --state s.json c.csv -o u.json --state-out s2.json    # exit 0
clamp update --state s2.json c.csv -o u2.json --state-out s3.json  # exit 2: posterior.steps[1].blocks[0].v: not symmetric positive definite
