-- Case: the paper's elevator (SPEC §14), its executions and its limits.
-- Why:
--  * §14: Do({{"proc_control"}}, {}) gives failure false and the trace T1 (down(3) turnoff(3)
--    open close up(5) turnoff(5) open close down(0) open). Derivation: the while condition's
--    witnesses in S0 are n = "3", "5" (§8, value order); serve(3): goFloor's test
--    currentFloor(3) fails (floor 4), up(3) is impossible (4 < 3 false), down(3) possible;
--    then turnoff/open/close; next iteration only n = "5": up(5); then no witness, park:
--    currentFloor(0) false, so the else branch down(0) open.
--  * The same statement given without the wrapping program (§9: "a program or a single
--    statement") gives the same result; the situation is deep-compared with string args as
--    they came from the fluent values and the program (§15 rule 14) and {} for no args.
--  * §9 solutions: 2 executions, T1 then T2 (witness n = "5" first in iteration 1).
--  * §9 failure: appending {"?", false} makes every execution fail; every situation reached
--    has at most 10 actions, both full executions have 10, the first reached is T1 -> T1, true.
--  * Rule 25 and §15's note: reaches are counted before Poss: T1 needs 11 reaches
--    (up(3) and down(3) in iteration 1, turnoff, open, close, up(5), turnoff, open, close,
--    down(0), open), so max_steps = 11 succeeds and 10 raises "max_steps (10) exhausted"
--    (COMPATIBILITY item 12). The whole enumeration takes 24 reaches: after T1, down(5)
--    (12, impossible at floor 3), then witness 5 in iteration 1: up(5) turnoff open close
--    (13-16), up(3) (17, impossible), down(3) turnoff open close (18-21), down(0) open
--    (22-23) = T2, then down(5) from floor 4 (24, impossible), exhausted. So max_steps = 24
--    yields 2 and ends; max_steps = 23 yields 2 and the next call raises.
--  * Rule 26: control (1) -> serve (2) -> goFloor (3): depth 3. max_depth 3 succeeds, 2
--    raises "max_depth (2) exceeded", 1 raises as well (serve is the 2nd nested call).
--  * Starting from s = {turnoff(3)} (§9: s's actions count for fluents, Poss not checked):
--    only button 5 is on: up(5) turnoff(5) open close down(0) open, after s's action.
--  * holds/has_fval in S0 (§10, §13.4): on = {{"3"},{"5"}}; "4" ~= 4 (§3).
require "golog"

-- SPEC §14, verbatim in the table format.
D_fluents = Set{"on", "currentFloor"}
D_act = Set{"up", "down", "turnoff", "open", "close"}
D_proc = Set{"proc_goFloor", "proc_serve", "proc_park", "proc_control"}

on = {name = "on", arity = 1}
function on.initially() return {{"3"}, {"5"}} end
function on.turnoff(N, prev_val, s) return Retract({N}, prev_val) end -- SPEC §13.2

currentFloor = {name = "currentFloor", arity = 1, initially = {{"4"}}}
function currentFloor.up(N, prev_val, s) return {{N}} end
function currentFloor.down(N, prev_val, s) return {{N}} end

local function floor_in(s) return tonumber(has_fval({"currentFloor", {nil}}, s)[1][1]) end
up = {name = "up"}
function up.Poss(N, s) return floor_in(s) < tonumber(N) end
down = {name = "down"}
function down.Poss(N, s) return floor_in(s) > tonumber(N) end
turnoff = {name = "turnoff"}
function turnoff.Poss(N, s) return has_fval({"on", {N}}, s) end
open = {name = "open"}
function open.Poss(s) return true end
close = {name = "close"}
function close.Poss(s) return true end

proc_goFloor = {name = "goFloor", {"N"},
  {{"#", {"#", {"?", {{"currentFloor", {"N"}}}}, {"up", {"N"}}}, {"down", {"N"}}}}}
proc_serve = {name = "serve", {"N"},
  {{"proc_goFloor", {"N"}}, {"turnoff", {"N"}}, {"open", {}}, {"close", {}}}}
proc_park = {name = "park", {},
  {{"if", {"currentFloor", {"0"}}, {"open"}, {{"down", {"0"}}, {"open"}}}}}
proc_control = {name = "control", {},
  {{"while", {"some", {"n"}, {"on", {"n"}}}, {{"proc_serve", {"n"}}}}, {"proc_park"}}}

-- The two serving orders (3 then 5, 5 then 3).
local T1 = "down(3) turnoff(3) open close up(5) turnoff(5) open close down(0) open"
local T2 = "up(5) turnoff(5) open close down(3) turnoff(3) open close down(0) open"

return {
  {"do", program = {{"proc_control"}}, trace = T1, failure = false},
  {"do", program = {"proc_control"}, trace = T1, failure = false},
  {"do", program = {{"proc_control"}}, failure = false, situation = {
    {"down", {"3"}}, {"turnoff", {"3"}}, {"open", {}}, {"close", {}},
    {"up", {"5"}}, {"turnoff", {"5"}}, {"open", {}}, {"close", {}},
    {"down", {"0"}}, {"open", {}}}},
  {"solutions", program = {{"proc_control"}}, count = 2, traces = {T1, T2}},
  {"do", program = {{"proc_control"}, {"?", false}}, trace = T1, failure = true},
  {"do", program = {{"proc_control"}}, opts = {max_steps = 11}, trace = T1, failure = false},
  {"do", program = {{"proc_control"}}, opts = {max_steps = 10}, error = {"max_steps (10) exhausted"}},
  {"solutions", program = {{"proc_control"}}, opts = {max_steps = 24}, count = 2, traces = {T1, T2}},
  {"solutions", program = {{"proc_control"}}, opts = {max_steps = 23}, count = 2,
    error = {"max_steps (23) exhausted"}},
  {"do", program = {{"proc_control"}}, opts = {max_depth = 3}, trace = T1, failure = false},
  {"do", program = {{"proc_control"}}, opts = {max_depth = 2}, error = {"max_depth (2) exceeded"}},
  {"do", program = {{"proc_control"}}, opts = {max_depth = 1}, error = {"max_depth (1) exceeded"}},
  {"solutions", program = {{"proc_control"}}, opts = {max_depth = 3}, count = 2},
  {"do", program = {{"proc_control"}}, s = {{"turnoff", {"3"}}}, failure = false,
    trace = "turnoff(3) up(5) turnoff(5) open close down(0) open"},
  {"holds", formula = {"on", {"3"}}, value = true},
  {"holds", formula = {"currentFloor", {"4"}}, value = true},
  {"holds", formula = {"currentFloor", {4}}, value = false},
  {"holds", formula = {"on", {"3"}}, s = {{"turnoff", {"3"}}}, value = false},
  {"has_fval", atom = {"on", {nil}}, value = {{"3"}, {"5"}}},
  {"has_fval", atom = {"currentFloor", {nil}}, s = {{"down", {"0"}}}, value = {{"0"}}},
}
