-- Workload: queens_scan(N), N = GOLOG_BENCH_F: queens(N) (benches/workloads/queens.lua)
-- with one difference, how place.Poss finds the placed queens: it walks the situation s
-- it is given (every action in s is a place(r, c)), as the Prolog domain's queen/3 walks
-- its situation term, instead of asking has_fval for the fluent queen (which builds a new
-- table per tuple on every call). Same search, same results; the fluent queen is kept.
--
-- queens(N), as in queens.lua:
-- place(r, c) puts a queen on row r, column c; Poss rejects a square that a placed queen
-- attacks (same column or diagonal; rows are distinct by construction). The fluent queen
-- holds the placed queens; col, lastRow and nextRow are rigid (no effect axioms). The
-- procedure rows(r) picks a column for row r by pi, then recurses on the next row, so
-- each solution is reached exactly once. The same domain as benches/prolog/queens.pl.
local golog = require "golog"
local Set = golog.Set

local N = assert(tonumber(GOLOG_BENCH_F), "queens.lua: set GOLOG_BENCH_F to the board size")

D_fluents = Set{"queen", "col", "lastRow", "nextRow"}
D_act     = Set{"place"}
D_proc    = Set{"proc_rows"}

queen = {name = "queen", arity = 2, initially = {}}
function queen.place(r, c, prev) prev[#prev + 1] = {r, c}; return prev end

col = {name = "col", arity = 1}
function col.initially()
  local value = {}
  for c = 1, N do value[c] = {c} end
  return value
end
lastRow = {name = "lastRow", arity = 1, initially = {{N}}}
nextRow = {name = "nextRow", arity = 2}
function nextRow.initially()
  local value = {}
  for r = 1, N - 1 do value[r] = {r, r + 1} end
  return value
end

place = {name = "place"}
function place.Poss(r, c, s)
  for i = 1, #s do
    local placed = s[i][2]
    local r1, c1 = placed[1], placed[2]
    if c1 == c or math.abs(r - r1) == math.abs(c - c1) then return false end
  end
  return true
end

proc_rows = {name = "rows", {"r"},
  {{"pi", {"c"}, {{"?", {"col", {"c"}}}, {"place", {"r", "c"}},
     {"if", {"lastRow", {"r"}}, {},
       {{"pi", {"r1"}, {{"?", {"nextRow", {"r", "r1"}}}, {"proc_rows", {"r1"}}}}}}}}}}

-- Lexicographically first solutions, from an independent plain backtracking solver
-- (benches/lua/queens_oracle.lua, plain backtracking without Golog), as are 92 and 724.
local first_columns = {
  [8]  = {1, 5, 8, 6, 3, 7, 2, 4},
  [20] = {1, 3, 5, 2, 4, 13, 15, 12, 18, 20, 17, 9, 16, 19, 8, 10, 7, 14, 6, 11},
}
local counts = {[8] = 92, [10] = 724}

local first
if first_columns[N] then
  local parts = {}
  for r, c in ipairs(first_columns[N]) do parts[r] = "place(" .. r .. "," .. c .. ")" end
  first = table.concat(parts, " ")
end

return {
  name = "queens_scan",
  size = N,
  program = {{"proc_rows", {1}}},
  first = first,
  count = counts[N],
}
