-- Case: an execution of 10 000 actions (SPEC §15 rule 29).
-- Why:
--  * Rule 29: the reference handles executions of at least 10 000 actions on every host
--    without its Lua stack growing with the length; native never fails here. A program of
--    10 000 {"tick"} statements (built with a loop; tick's Poss is trivial and no fluent is
--    queried, so this stays fast) succeeds with 10 000 ticks; the same body inside a
--    procedure; and with a failing test at the end, §9 returns the 10 000 ticks with
--    failure true; solutions yields it once.
--  * If a host limit were still reached the reference would raise "golog: host stack
--    exhausted" (rule 29), which this case would report as a failure.
require "golog"

D_fluents = Set{}
D_act = Set{"tick"}
D_proc = Set{"proc_long"}
tick = {name = "tick", Poss = function() return true end}

local N = 10000
local program = {}
for i = 1, N do program[i] = {"tick"} end
proc_long = {name = "long", {}, program}
local TRACE = string.rep("tick ", N - 1) .. "tick"

return {
  {"do", program = program, trace = TRACE, failure = false},
  {"do", program = {{"proc_long"}}, trace = TRACE, failure = false},
  {"do", program = {{"proc_long"}, {"?", false}}, trace = TRACE, failure = true},
  {"solutions", program = {{"proc_long"}}, count = 1, traces = {TRACE}},
  {"lua", run = function(g)
    local s2, failure = g.Do(program, {})
    return {#s2, failure, s2[N][1]}
  end, value = {N, false, "tick"}},
}
