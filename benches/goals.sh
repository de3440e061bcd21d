#!/usr/bin/env bash
# goals.sh: reads a table that benches/cross.sh printed (on stdin) and reports it against
# the goals of the measurement issue, one line per goal and host: the figure, then "met",
# "NOT MET" or "not in this table" (a case that was not run, or a cell with no time). A goal
# this table cannot measure says where it is measured instead. See benches/README.md.
#
#   bash benches/cross.sh | bash benches/goals.sh [MODULE.so ...]
#   bash benches/goals.sh target/modules/*/golog.so < saved-table.txt
#
# In: the table (its header names the columns, so any HOSTS work) and the line under it that
# gives TIMEOUT (a case that timed out is a lower bound: "at least"); MODULE.so files for the
# size goal. Out: the report on stdout. Exit status 0 whatever the verdicts (a goal not met is
# a measurement, not a failure), 2 when stdin holds no cross.sh table.
set -u
awk -F'|' -v modules="$*" '
function trim(s) { gsub(/^ +| +$/, "", s); return s }
function is_num(s) { return s ~ /^[0-9]+(\.[0-9]+)?$/ }
function times(r) { return r >= 10 ? sprintf("%.0fx", r) : sprintf("%.2gx", r) }
# how(r): "Nx faster", or "Nx slower" below 1.
function how(r) { return r >= 1 ? times(r) " faster" : times(1 / r) " slower" }
function verdict(ok) { return ok ? "met" : "NOT MET" }
# faster(who, slow, fast, goal): how many times faster native (`fast`) is than `who`
# (`slow`), against goal; a "timeout" for `slow` gives a lower bound (TIMEOUT / fast).
function faster(who, slow, fast, goal,    r) {
  if (!is_num(fast)) return "native " (fast == "" ? "missing" : fast) ": not in this table"
  if (is_num(slow)) { r = slow / fast; return how(r) ": " verdict(r >= goal) }
  if (slow == "timeout" && timeout != "") {
    r = timeout / fast
    return "at least " how(r) " (" who " passed the " timeout " s timeout): " (r >= goal ? "met" : "not decided")
  }
  return who " " (slow == "" ? "missing" : slow) ": not in this table"
}
/^\| case / {
  for (i = 2; i < NF; i++) { name = trim($i); col[name] = i; if (name ~ /^native / && name != "native peak MiB") hosts[++nh] = substr(name, 8) }
  header = 1; next
}
header && /^\|[- |]+$/ { next }
header && /^\| / {
  c = trim($2)
  for (name in col) cell[c, name] = trim($(col[name]))
  seen[c] = 1; next
}
/TIMEOUT=[0-9]+s/ { t = $0; sub(/.*TIMEOUT=/, "", t); sub(/s.*/, "", t); timeout = t }
END {
  if (!header) { print "goals.sh: no cross.sh table on stdin" > "/dev/stderr"; exit 2 }
  first = hosts[1]
  print "Goals of the measurement issue, from this table:"

  e = "elevator/first/1000"
  for (h = 1; h <= nh; h++)
    print "- elevator(1000), native >= 1000x faster than SWI-Prolog, " hosts[h] ": " \
      (seen[e] ? faster("SWI-Prolog", cell[e, "swipl cpu"], cell[e, "native " hosts[h]], 1000) : "not in this table")
  for (h = 1; h <= nh; h++)
    print "- elevator(1000), native >= 100x faster than the reference, " hosts[h] ": " \
      (seen[e] ? faster("the reference", cell[e, "ref " hosts[h]], cell[e, "native " hosts[h]], 100) : "not in this table")

  # Poss and effect calls linear in F: a line through the smallest and largest F, with every
  # other elevator(F) on it.
  n = 0
  for (c in seen) if (c ~ /^elevator\/first\/[0-9]+$/ && split(cell[c, "Poss / effect calls"], pe, " / ") == 2 && is_num(pe[1]) && is_num(pe[2])) {
    f = c; sub(/.*\//, "", f); n++; F[n] = f + 0; P[f + 0] = pe[1] + 0; E[f + 0] = pe[2] + 0
  }
  if (n < 3) print "- Poss and effect calls linear in F: fewer than three elevator(F) counts: not in this table"
  else {
    lo = F[1]; hi = F[1]
    for (i = 2; i <= n; i++) { if (F[i] < lo) lo = F[i]; if (F[i] > hi) hi = F[i] }
    ap = (P[hi] - P[lo]) / (hi - lo); bp = P[lo] - ap * lo
    ae = (E[hi] - E[lo]) / (hi - lo); be = E[lo] - ae * lo
    on_line = 1
    for (i = 1; i <= n; i++) {
      dp = P[F[i]] - (ap * F[i] + bp); de = E[F[i]] - (ae * F[i] + be)
      if (dp > 0.5 || dp < -0.5 || de > 0.5 || de < -0.5) on_line = 0
    }
    printf "- Poss and effect calls linear in F, %d sizes from F = %d to %d: Poss %gF%+g, effects %gF%+g, %s: %s\n",
      n, lo, hi, ap, bp, ae, be, (on_line ? "every size on the line" : "a size off the line"), verdict(on_line)
  }

  e = "elevator/first/10000"
  if (!seen[e]) print "- elevator(10000) completes under 32 MiB peak: not in this table"
  else {
    m = cell[e, "native peak MiB"]; done_ = is_num(cell[e, "native " first])
    if (!done_) print "- elevator(10000) completes under 32 MiB peak, " first ": native " cell[e, "native " first] ": " verdict(0)
    else if (!is_num(m)) print "- elevator(10000) completes under 32 MiB peak, " first ": no peak measured: not in this table"
    else print "- elevator(10000) completes under 32 MiB peak, " first ": completed, " m " MiB: " verdict(m < 32)
    for (h = 2; h <= nh; h++) print "- elevator(10000) peak memory, " hosts[h] ": not measured by cross.sh (benches/README.md, \"Memory\")"
  }

  e = "queens/first/20"
  for (h = 1; h <= nh; h++)
    print "- queens(20) first solution, native >= 20x faster than SWI-Prolog, " hosts[h] ": " \
      (seen[e] ? faster("SWI-Prolog", cell[e, "swipl cpu"], cell[e, "native " hosts[h]], 20) : "not in this table")

  # The paper elevator case is SIZE calls of Do: its time over SIZE is one call.
  for (c in seen) if (c ~ /^paper_elevator\/first\/[0-9]+$/) p = c
  for (h = 1; h <= nh; h++) {
    if (p == "") { print "- one paper-elevator Do under 20 us, " hosts[h] ": not in this table"; continue }
    calls = p; sub(/.*\//, "", calls); v = cell[p, "native " hosts[h]]
    if (!is_num(v)) { print "- one paper-elevator Do under 20 us, " hosts[h] ": native " v ": not in this table"; continue }
    us = v / calls * 1e6; s = is_num(cell[p, "swipl cpu"]) ? sprintf(" (SWI-Prolog %.1f us)", cell[p, "swipl cpu"] / calls * 1e6) : ""
    printf "- one paper-elevator Do under 20 us, %s: %.1f us%s: %s\n", hosts[h], us, s, verdict(us < 20)
  }

  nm = split(modules, mod, " ")
  if (nm == 0) print "- stripped golog.so under 1 MiB: no module given: not in this table"
  for (i = 1; i <= nm; i++) {
    cmd = "stat -c %s \"" mod[i] "\" 2>/dev/null"; size = ""; cmd | getline size; close(cmd)
    if (size == "") print "- stripped golog.so under 1 MiB, " mod[i] ": missing: not in this table"
    else printf "- stripped golog.so under 1 MiB, %s: %d bytes: %s\n", mod[i], size, verdict(size < 1048576)
  }
  print "- total time within 2x of axiom calls x one call: not measured by cross.sh (cargo bench --bench axiom_cost)"
}'
