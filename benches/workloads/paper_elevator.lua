-- Workload: paper_elevator(K), K = GOLOG_BENCH_F.
-- The paper's elevator exactly as SPEC section 14 gives it (floors as strings, on(3) and
-- on(5), floor 4), solved K times in a row by K calls of Do: the many-small-calls latency
-- workload. Every call's result is checked against the paper's trace.
local golog = require "golog"
local has_fval, Retract, Set = golog.has_fval, golog.Retract, golog.Set

local K = assert(tonumber(GOLOG_BENCH_F), "paper_elevator.lua: set GOLOG_BENCH_F to the number of calls")

D_fluents = Set{"on", "currentFloor"}
D_act     = Set{"up", "down", "turnoff", "open", "close"}
D_proc    = Set{"proc_goFloor", "proc_serve", "proc_park", "proc_control"}

on = {name = "on", arity = 1, initially = {{"3"}, {"5"}}}
function on.turnoff(n, prev) return Retract({n}, prev) end

currentFloor = {name = "currentFloor", arity = 1, initially = {{"4"}}}
function currentFloor.up(n) return {{n}} end
function currentFloor.down(n) return {{n}} end

local function floor_in(s) return tonumber(has_fval({"currentFloor", {nil}}, s)[1][1]) end

up      = {name = "up",      Poss = function(n, s) return floor_in(s) < tonumber(n) end}
down    = {name = "down",    Poss = function(n, s) return floor_in(s) > tonumber(n) end}
turnoff = {name = "turnoff", Poss = function(n, s) return has_fval({"on", {n}}, s) end}
open    = {name = "open",    Poss = function() return true end}
close   = {name = "close",   Poss = function() return true end}

proc_goFloor = {name = "goFloor", {"N"},
  {{"#", {"#", {"?", {{"currentFloor", {"N"}}}}, {"up", {"N"}}}, {"down", {"N"}}}}}
proc_serve   = {name = "serve", {"N"},
  {{"proc_goFloor", {"N"}}, {"turnoff", {"N"}}, {"open", {}}, {"close", {}}}}
proc_park    = {name = "park", {},
  {{"if", {"currentFloor", {"0"}}, {"open"}, {{"down", {"0"}}, {"open"}}}}}
proc_control = {name = "control", {},
  {{"while", {"some", {"n"}, {"on", {"n"}}}, {{"proc_serve", {"n"}}}}, {"proc_park"}}}

return {
  name = "paper_elevator",
  size = K,
  calls = K,  -- one run of the workload is K calls of Do (or of solutions)
  program = {{"proc_control"}},
  first = "down(3) turnoff(3) open close up(5) turnoff(5) open close down(0) open",
  count = 2,  -- the two serving orders (SPEC section 9; Vanilla Golog's book control gives 4)
}
