-- Workload: elevator(F), F = GOLOG_BENCH_F.
-- Call buttons on at floors 1..F, the elevator at floor F // 2; the control program of
-- SPEC section 14 (while some n on(n) serve(n); park). Floors are numbers. The first
-- execution serves floors 1..F in order, then parks: 4F+2 actions when the start floor
-- is not 1 (F = 1 or F >= 4). The same domain as benches/prolog/elevator.pl.
local golog = require "golog"
local has_fval, Retract, Set = golog.has_fval, golog.Retract, golog.Set

local F = assert(tonumber(GOLOG_BENCH_F), "elevator.lua: set GOLOG_BENCH_F to the number of floors")
local start = math.floor(F / 2)

D_fluents = Set{"on", "currentFloor"}
D_act     = Set{"up", "down", "turnoff", "open", "close"}
D_proc    = Set{"proc_goFloor", "proc_serve", "proc_park", "proc_control"}

on = {name = "on", arity = 1}
function on.initially()
  local value = {}
  for n = 1, F do value[n] = {n} end
  return value
end
function on.turnoff(n, prev) return Retract({n}, prev) end

currentFloor = {name = "currentFloor", arity = 1, initially = {{start}}}
function currentFloor.up(n) return {{n}} end
function currentFloor.down(n) return {{n}} end

local function floor_in(s) return has_fval({"currentFloor", {nil}}, s)[1][1] end

up      = {name = "up",      Poss = function(n, s) return floor_in(s) < n end}
down    = {name = "down",    Poss = function(n, s) return floor_in(s) > n end}
turnoff = {name = "turnoff", Poss = function(n, s) return has_fval({"on", {n}}, s) end}
open    = {name = "open",    Poss = function() return true end}
close   = {name = "close",   Poss = function() return true end}

proc_goFloor = {name = "goFloor", {"N"},
  {{"#", {"#", {"?", {{"currentFloor", {"N"}}}}, {"up", {"N"}}}, {"down", {"N"}}}}}
proc_serve   = {name = "serve", {"N"},
  {{"proc_goFloor", {"N"}}, {"turnoff", {"N"}}, {"open", {}}, {"close", {}}}}
proc_park    = {name = "park", {},
  {{"if", {"currentFloor", {0}}, {"open"}, {{"down", {0}}, {"open"}}}}}
proc_control = {name = "control", {},
  {{"while", {"some", {"n"}, {"on", {"n"}}}, {{"proc_serve", {"n"}}}}, {"proc_park"}}}

-- The expected first execution, computed from the description above.
local expected, current = {}, start
for n = 1, F do
  if n > current then expected[#expected + 1] = "up(" .. n .. ")"
  elseif n < current then expected[#expected + 1] = "down(" .. n .. ")" end
  current = n
  expected[#expected + 1] = "turnoff(" .. n .. ") open close"
end
if current ~= 0 then expected[#expected + 1] = "down(0)" end
expected[#expected + 1] = "open"
expected = table.concat(expected, " ")
do -- 4F+2 actions: F serve blocks of 4, then down(0) and open (3 actions to serve floor 1 if F // 2 == 1)
  local _, n_spaces = expected:gsub(" ", "")
  assert(n_spaces + 1 == 4 * F + 2 - ((start == 1) and 1 or 0), "elevator.lua: expected trace has the wrong length")
end

return {
  name = "elevator",
  size = F,
  program = {{"proc_control"}},
  first = expected,
  count = nil,  -- F! executions (the serving orders); not benched
}
