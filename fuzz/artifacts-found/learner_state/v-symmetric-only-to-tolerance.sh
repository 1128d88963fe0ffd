#!/usr/bin/env bash
# v-symmetric-only-to-tolerance.json: a state (from the fuzzer) one of whose V blocks,
# posterior.steps[2].blocks[0].v, is symmetric only to the reader's tolerance (1e-9 on
# entries of 1e-8: 20 % apart) and whose lower triangle alone is positive definite. It was
# accepted; `clamp update` then failed with "numerical failure: the learner state after
# assimilating the demos would not read back (... not symmetric ...)", exit 1 (nothing
# written). Fixed: V is made exactly symmetric when read and its definiteness checked on
# that: the state is refused on reading (exit 2), naming the field.
set -e
printf 't,x,dx\n0,0,0.1\n1,0.03333333333333333,0.1\n2,0.06666666666666667,0.1\n3,0.1,0.1\n' > c.csv
cp "$(dirname "$0")/v-symmetric-only-to-tolerance.json" s.json
clamp update --state s.json c.csv -o u.json --state-out s2.json || echo "exit $?"   # exit 2: s.json: field `posterior.steps[2].blocks[0].v`: ... not positive definite
