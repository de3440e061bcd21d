#!/usr/bin/env bash
# goals_test.sh: checks benches/goals.sh on made-up cross.sh tables whose verdicts are known:
# a goal met, one missed, a lower bound from a timeout that decides and one that does not, a
# count off the line, a case not in the table, a module over and under 1 MiB, and stdin with
# no table. Prints each check; exits 1 when one fails. Run by scripts/test-all.sh.
set -u
cd "$(dirname "$0")/.." || exit 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0

# expect NAME FILE LINE: FILE (goals.sh's report) holds LINE exactly.
expect() {
  if grep -qxF -- "$3" "$2"; then echo "ok    $1"
  else echo "FAIL  $1: no line \"$3\" in:"; sed 's/^/        /' "$2"; failed=1; fi
}

head -c 1048575 /dev/zero >"$tmp/small.so"
head -c 1048576 /dev/zero >"$tmp/big.so"

# A table like cross.sh prints (columns as the header names them; the hosts are lua5.4 and
# luajit), with made-up figures.
cat >"$tmp/a.txt" <<'EOF'
| case                      | swipl    | swipl cpu | swipl proc | ref lua5.4 | ref luajit | native lua5.4 | native luajit | ref/swipl | native/ref | native/swipl | native peak MiB | Poss / effect calls |
|---------------------------|----------|-----------|------------|------------|------------|---------------|---------------|-----------|------------|--------------|-----------------|---------------------|
| paper_elevator/first/1000 | 0.021    | 0.022     | 0.04       | 0.34       | 0.15       | 0.0245        | 0.0195        | 16x       | 0.072x     | 1.1x         | 4.0             | 11 / 4              |
| elevator/first/10         | 0.0002   | 0.0002    | 0.02       | 0.0036     | 0.0017     | 0.00013       | 0.00008       | 21x       | 0.037x     | 0.75x        | 3.9             | 43 / 20             |
| elevator/first/100        | 0.07     | 0.07      | 0.09       | 1.8        | 0.55       | 0.0012        | 0.0009        | 26x       | 0.00069x   | 0.018x       | 4.2             | 403 / 200           |
| elevator/first/1000       | 50.0     | 50.0      | 50.1       | timeout    | 30.0       | 0.1           | 0.04          | -         | -          | 0.002x       | 6.3             | 4003 / 2000         |
| elevator/first/10000      | timeout  | timeout   | timeout    | timeout    | timeout    | 4.5           | 4.2           | -         | -          | -            | 33.0            | 40003 / 20000       |
| queens/first/20           | 14.0     | 14.0      | 14.1       | timeout    | timeout    | 0.5           | timeout       | -         | -          | 0.036x       | 4.3             | 3992510 / 199634    |

times in seconds: ... RUNS=3 TIMEOUT=60s, 2 cores,
EOF
bash benches/goals.sh "$tmp/small.so" "$tmp/big.so" "$tmp/none.so" <"$tmp/a.txt" >"$tmp/a.out"
expect "below 1000x is not met" "$tmp/a.out" \
  "- elevator(1000), native >= 1000x faster than SWI-Prolog, lua5.4: 500x faster: NOT MET"
expect "1000x and more is met" "$tmp/a.out" \
  "- elevator(1000), native >= 1000x faster than SWI-Prolog, luajit: 1250x faster: met"
expect "a timeout gives a lower bound that decides" "$tmp/a.out" \
  "- elevator(1000), native >= 100x faster than the reference, lua5.4: at least 600x faster (the reference passed the 60 s timeout): met"
expect "a measured reference time" "$tmp/a.out" \
  "- elevator(1000), native >= 100x faster than the reference, luajit: 750x faster: met"
expect "counts on one line" "$tmp/a.out" \
  "- Poss and effect calls linear in F, 4 sizes from F = 10 to 10000: Poss 4F+3, effects 2F+0, every size on the line: met"
expect "peak memory over 32 MiB" "$tmp/a.out" \
  "- elevator(10000) completes under 32 MiB peak, lua5.4: completed, 33.0 MiB: NOT MET"
expect "20x met" "$tmp/a.out" \
  "- queens(20) first solution, native >= 20x faster than SWI-Prolog, lua5.4: 28x faster: met"
expect "a native timeout is not a figure" "$tmp/a.out" \
  "- queens(20) first solution, native >= 20x faster than SWI-Prolog, luajit: native timeout: not in this table"
expect "one Do over 20 us" "$tmp/a.out" \
  "- one paper-elevator Do under 20 us, lua5.4: 24.5 us (SWI-Prolog 22.0 us): NOT MET"
expect "one Do under 20 us" "$tmp/a.out" \
  "- one paper-elevator Do under 20 us, luajit: 19.5 us (SWI-Prolog 22.0 us): met"
expect "a module under 1 MiB" "$tmp/a.out" \
  "- stripped golog.so under 1 MiB, $tmp/small.so: 1048575 bytes: met"
expect "a module of 1 MiB" "$tmp/a.out" \
  "- stripped golog.so under 1 MiB, $tmp/big.so: 1048576 bytes: NOT MET"
expect "a missing module" "$tmp/a.out" \
  "- stripped golog.so under 1 MiB, $tmp/none.so: missing: not in this table"

# A second table: SWI-Prolog timed out (the bound does not reach the goal), a count off its
# line, and cases that were not run.
cat >"$tmp/b.txt" <<'EOF'
| case                | swipl   | swipl cpu | swipl proc | ref lua5.4 | native lua5.4 | ref/swipl | native/ref | native/swipl | native peak MiB | Poss / effect calls |
|---------------------|---------|-----------|------------|------------|---------------|-----------|------------|--------------|-----------------|---------------------|
| elevator/first/10   | 0.0002  | 0.0002    | 0.02       | 0.0036     | 0.00013       | 21x       | 0.037x     | 0.75x        | 3.9             | 43 / 20             |
| elevator/first/100  | 0.07    | 0.07      | 0.09       | 1.8        | 0.0012        | 26x       | 0.00069x   | 0.018x       | 4.2             | 403 / 201           |
| elevator/first/1000 | timeout | timeout   | timeout    | timeout    | 0.1           | -         | -          | -            | 6.3             | 4003 / 2000         |
| queens/first/20     | 12.0    | 12.0      | 12.1       | timeout    | 15.0          | -         | -          | 1.25x        | 4.1             | 3992510 / 199634    |

times in seconds: ... RUNS=1 TIMEOUT=60s, 2 cores,
EOF
bash benches/goals.sh <"$tmp/b.txt" >"$tmp/b.out"
expect "a lower bound below the goal does not decide" "$tmp/b.out" \
  "- elevator(1000), native >= 1000x faster than SWI-Prolog, lua5.4: at least 600x faster (SWI-Prolog passed the 60 s timeout): not decided"
expect "a count off the line" "$tmp/b.out" \
  "- Poss and effect calls linear in F, 3 sizes from F = 10 to 1000: Poss 4F+3, effects 2F+0, a size off the line: NOT MET"
expect "slower is said so" "$tmp/b.out" \
  "- queens(20) first solution, native >= 20x faster than SWI-Prolog, lua5.4: 1.2x slower: NOT MET"
expect "a case not run" "$tmp/b.out" \
  "- one paper-elevator Do under 20 us, lua5.4: not in this table"
expect "no module given" "$tmp/b.out" \
  "- stripped golog.so under 1 MiB: no module given: not in this table"

if echo "no table here" | bash benches/goals.sh >/dev/null 2>&1; then
  echo "FAIL  stdin with no table exits 0"; failed=1
else
  [ $? -eq 2 ] && echo "ok    stdin with no table exits 2" || { echo "FAIL  stdin with no table: wrong exit status"; failed=1; }
fi
exit $failed
