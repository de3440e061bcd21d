-- Case: the elevator as Reiter's book writes it (serveAfloor = pi n. ?on(n); serve(n)).
-- Why:
--  * §9 and §13.10: the while condition {"some", {"n"}, {"on", {"n"}}} is a some formula, so
--    by §8 its witnesses are choices even though the body never uses n (it is used only as a
--    test), and the body's pi adds its own choices (its test binds the pi variable, §8 ?
--    row). Iteration 1: while witness 3 or 5 (outer), pi n = 3 or 5 (inner); iteration 2:
--    one each. Depth-first: (w3,pi3) T1, (w3,pi5) T2, (w5,pi3) T1, (w5,pi5) T2: 4 = (2!)^2
--    executions, each order twice, as Vanilla Golog. Do returns the first: T1.
--  * Rule 26: control (1) -> serveAfloor (2) -> serve (3) -> goFloor (4): max_depth 4 works,
--    3 raises "max_depth (3) exceeded".
--  * Rule 10/17: written as a list {{"some", ...}} the condition is a conjunction, not a
--    single some formula: it binds nothing and succeeds at most once, so only the pi choices
--    remain: 2 executions T1, T2.
--  * The same list condition with §14's body {"proc_serve", {"n"}}: n is not bound, so "n"
--    is a constant (§3); serve("n") -> goFloor("n"): the test currentFloor("n") fails, then
--    up("n") is attempted and its Poss compares 4 < tonumber("n") = nil, raising inside the
--    axiom: "golog: up.Poss(n): ..." (§11, COMPATIBILITY item 14, trace notation).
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

D_proc.proc_serveAfloor = true
D_proc.proc_control_book = true
D_proc.proc_control_list = true
D_proc.proc_control_list_n = true
proc_serveAfloor = {name = "serveAfloor", {},
  {{"pi", {"n"}, {{"?", {"on", {"n"}}}, {"proc_serve", {"n"}}}}}}
proc_control_book = {name = "control", {},
  {{"while", {"some", {"n"}, {"on", {"n"}}}, {{"proc_serveAfloor"}}}, {"proc_park"}}}
proc_control_list = {name = "control", {},
  {{"while", {{"some", {"n"}, {"on", {"n"}}}}, {{"proc_serveAfloor"}}}, {"proc_park"}}}
proc_control_list_n = {name = "control", {},
  {{"while", {{"some", {"n"}, {"on", {"n"}}}}, {{"proc_serve", {"n"}}}}, {"proc_park"}}}

return {
  {"do", program = {{"proc_control_book"}}, trace = T1, failure = false},
  {"solutions", program = {{"proc_control_book"}}, count = 4, traces = {T1, T2, T1, T2}},
  {"solutions", program = {{"proc_control_book"}}, limit = 3, count = 3, traces = {T1, T2, T1}},
  {"do", program = {{"proc_control_book"}}, opts = {max_depth = 4}, trace = T1, failure = false},
  {"do", program = {{"proc_control_book"}}, opts = {max_depth = 3}, error = {"max_depth (3) exceeded"}},
  {"solutions", program = {{"proc_control_list"}}, count = 2, traces = {T1, T2}},
  {"do", program = {{"proc_control_list_n"}}, error = {"up.Poss(n): "}},
  -- the §14 form still gives 2
  {"solutions", program = {{"proc_control"}}, count = 2, traces = {T1, T2}},
}
