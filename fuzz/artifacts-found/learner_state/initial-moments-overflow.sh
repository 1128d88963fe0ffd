#!/usr/bin/env bash
# initial-moments-overflow.json is a learner state of two 1-D demos on 4 states whose
# posterior.initial.plain_mean[1] is 1.6e307 (finite: accepted on reading). Assimilating
# one more demo overflowed posterior.initial.plain_scatter[3] to inf, and the state
# written had `null` there: the next update failed ("wrong type: null, expected f64").
# Fixed: the demo is refused (exit 2), naming posterior.initial.plain_scatter[3], and
# nothing is written.
set -e
printf 't,x,dx\n0,0,0.1\n1,0.0333333333333,0.1\n2,0.0666666666667,0.1\n3,0.1,0.1\n' > d.csv
cp "$(dirname "$0")/initial-moments-overflow.json" s.json
clamp update --state s.json d.csv -o u.json --state-out s2.json || echo "exit $? (2: refused)"
