-- Case: the paper's listings against the format (SPEC §13 items 2, 3, 4, 6, 11) on the elevator.
-- Why:
--  * §13.2: the paper's on.turnoff retracts tostring(N) from prev_val[1], the first tuple:
--    after turnoff(3) the value is {{}, {"5"}}, whose first tuple has length 0, not 1. §4 and
--    rule 21: a tuple of the wrong length is an error when the value is met; COMPATIBILITY
--    item 6: checked when computed. It is first needed by the while condition after
--    down(3) turnoff(3) open close, so Do raises, naming fluent on and the tuple's index [1]
--    (§11's "fluent on: value[2]" form; the text around the index is not fixed). The env overrides only `on` (rule 1: env is read with
--    ordinary indexing, so the rest comes from _G through __index).
--  * §13.3 / rule 2: an associative array {["3"] = true, ["5"] = true} is a list with no
--    elements: on is empty in S0, the while loop has no witness, park runs: down(0) open.
--    holds of some n on(n) is false and has_fval gives false for "none" (§10, §13.11).
--  * §13.4: has_fval({"on", {nil}}, {}) is {{"3"}, {"5"}}, tuples, not {{"3", "5"}}.
--  * §13.6: Do does not consume its program: calling it twice on the same table gives the
--    same trace twice (and the driver checks the program is unmodified after each check).
--  * §11's example places: an initially value whose second tuple has 2 terms for arity 1
--    raises naming "fluent on: value[2]" (when the while condition first needs on); a
--    turnoff table without Poss raises naming "D_act.turnoff" (static, so even for {}).
--  * §13.11 / §4: initially is called with no arguments (the paper wrote on.initially(N)):
--    a recording initially sees select("#", ...) == 0. It must be called at least once, since
--    the first Do in this file needs on's value in S0 (rule 20 fixes when, §12 allows more).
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

local paper_on = {name = "on", arity = 1}
function paper_on.initially(N) return {{"3"}, {"5"}} end
function paper_on.turnoff(N, prev_val)
  local list = Retract(tostring(N), prev_val[1])
  return prev_val
end
local E_paper = setmetatable({on = paper_on}, {__index = _G})

local assoc_on = {name = "on", arity = 1}
function assoc_on.initially() return {["3"] = true, ["5"] = true} end
function assoc_on.turnoff(N, prev_val) return Retract({N}, prev_val) end
local E_assoc = setmetatable({on = assoc_on}, {__index = _G})

init_nargs = {}
local counting_on = {name = "on", arity = 1, turnoff = on.turnoff}
function counting_on.initially(...)
  init_nargs[#init_nargs + 1] = select("#", ...)
  return {{"3"}, {"5"}}
end
local E_count = setmetatable({on = counting_on}, {__index = _G})

-- §11's own examples of places: "fluent on: value[2]" and "D_act.turnoff".
local bad2_on = {name = "on", arity = 1, initially = {{"3"}, {"5", "x"}}, turnoff = on.turnoff}
local E_bad2 = setmetatable({on = bad2_on}, {__index = _G})
local E_noposs = setmetatable({turnoff = {name = "turnoff"}}, {__index = _G})

return {
  {"do", program = {{"proc_control"}}, opts = {env = E_paper}, error = {"fluent on", "[1]"}},
  {"do", program = {{"proc_control"}}, opts = {env = E_assoc}, trace = "down(0) open", failure = false},
  {"holds", formula = {"some", {"n"}, {"on", {"n"}}}, opts = {env = E_assoc}, value = false},
  {"has_fval", atom = {"on", {nil}}, opts = {env = E_assoc}, value = false},
  {"has_fval", atom = {"on", {nil}}, s = {}, value = {{"3"}, {"5"}}},
  {"lua", run = function(g)
    local p = {{"proc_control"}}
    local s1 = g.Do(p, {})
    local s2 = g.Do(p, {})
    return {#s1, #s2, s1[10][1], s2[10][1], #p, p[1][1]}
  end, value = {10, 10, "open", "open", 1, "proc_control"}},
  {"do", program = {{"proc_control"}}, opts = {env = E_bad2}, error = {"fluent on: value[2]"}},
  {"do", program = {}, opts = {env = E_noposs}, error = {"D_act.turnoff"}},
  {"do", program = {{"proc_control"}}, opts = {env = E_count}, trace = T1, failure = false},
  {"lua", run = function(g)
    local max, n = -1, #init_nargs
    for i = 1, n do if init_nargs[i] > max then max = init_nargs[i] end end
    return {called = n >= 1, max_nargs = max}
  end, value = {called = true, max_nargs = 0}},
}
