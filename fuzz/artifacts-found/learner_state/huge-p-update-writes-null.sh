#!/usr/bin/env bash
# huge-p-update-writes-null.json is clamp learn --state's state of two 1-D demos with one
# entry of posterior.steps[0].blocks[0].p set to 8.9e191. It is accepted; assimilating one
# more demo overflows V to inf, and the state written has `null` there: the next update fails.
# Fixed: the state is refused on reading (exit 2): `posterior.steps[0].blocks[0].p`
# is larger than the sums of squares of the states seen allow (Cauchy–Schwarz).
set -e
printf 't,x\n0,0\n1,0.3\n2,0.7\n3,1\n' > c.csv
cp "$(dirname "$0")/huge-p-update-writes-null.json" s.json
clamp update --state s.json c.csv -o u.json --state-out s2.json    # exit 0
clamp update --state s2.json c.csv -o u2.json --state-out s3.json  # exit 2: s2.json: wrong type: invalid type: null, expected f64
