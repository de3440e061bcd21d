-- Workload: queens_scan(N), N = GOLOG_BENCH_F: queens(N) (benches/workloads/queens.lua)
-- with one difference, how place.Poss finds the placed queens: it walks the situation s
-- it is given (every action in s is a place(r, c)), as the Prolog domain's queen/3 walks
-- its situation term, instead of asking has_fval for the fluent queen (which builds a new
-- table per tuple on every call). Same search, same results; the fluent queen is kept.

local here = debug.getinfo(1, "S").source:match("^@(.*/)") or "./"
local workload = dofile(here .. "queens.lua")

function place.Poss(r, c, s)
  for i = 1, #s do
    local placed = s[i][2]
    local r1, c1 = placed[1], placed[2]
    if c1 == c or math.abs(r - r1) == math.abs(c - c1) then return false end
  end
  return true
end

workload.name = "queens_scan"
return workload
