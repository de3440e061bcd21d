-- Case: SPEC §8 primitive actions and procedure calls, and §6 procedures.
-- Why:
--  * §8 row 1: {A, {t..}} and {A} / {A, {}} for no arguments; possible when Poss holds,
--    then the situation grows (trace notation, COMPATIBILITY item 15); a sequence runs in
--    order; Poss false fails the program and Do returns the longest situation reached
--    (§9): "a" for {a, never, b}.
--  * §5: an action's arity is the number of arguments in the statement that performs it, so
--    act with 1, 2 and 0 arguments in one program is legal.
--  * §8: a single statement is accepted as the program; {} succeeds at once.
--  * §6 / §8 row 2: {P} and {P, {}} call a procedure; arguments are bound to the parameters
--    in order (act(Y, X) with X=1, Y=2 gives act(2,1)); a body may be a single statement
--    (rule 8); procedures call procedures; arguments are evaluated in the caller's scope.
--  * §2: a procedure is referred to by its set name, never by its `name` label: calling the
--    label "other_label" is an unknown name, an error containing it.
require "golog"

D_fluents = Set{"p", "q", "cnt", "log", "c"}
D_act = Set{"a", "b", "act", "pair", "inc", "never", "tick_a", "tick_b", "bad"}
p = {name = "p", arity = 0, initially = true}
q = {name = "q", arity = 0, initially = false}
-- cnt: a counter, {{0}} in S0; inc, tick_a and tick_b add one.
cnt = {name = "cnt", arity = 1, initially = {{0}}}
local function bump(prev) return {{prev[1][1] + 1}} end
cnt.inc = function(prev, s) return bump(prev) end
cnt.tick_a = function(prev, s) return bump(prev) end
cnt.tick_b = function(prev, s) return bump(prev) end
-- log: the names (a, b) and arguments (act) performed, in order (an ordered set).
log = {name = "log", arity = 1, initially = {}}
function log.a(prev, s) prev[#prev + 1] = {"a"}; return prev end
function log.b(prev, s) prev[#prev + 1] = {"b"}; return prev end
function log.act(x, prev, s) prev[#prev + 1] = {x}; return prev end
c = {name = "c", arity = 1, initially = {{"x"}, {"y"}, {"z"}}}

local function yes() return true end
a = {name = "a", Poss = yes}
b = {name = "b", Poss = yes}
act = {name = "act", Poss = yes}
pair = {name = "pair", Poss = yes}
inc = {name = "inc", Poss = yes}
never = {name = "never", Poss = function() return false end}
local function below2(s) return has_fval({"cnt", {nil}}, s)[1][1] < 2 end
tick_a = {name = "tick_a", Poss = below2}
tick_b = {name = "tick_b", Poss = below2}
bad = {name = "bad", Poss = function(x, s) return x ~= "x" end}

D_proc = Set{"proc_P", "proc_Q", "proc_S", "proc_R", "proc_T"}
proc_P = {name = "P", {}, {{"a"}, {"b"}}}
proc_Q = {name = "Q", {"X", "Y"}, {{"act", {"Y", "X"}}}}
proc_S = {name = "S", {"X"}, {"act", {"X"}}}
proc_R = {name = "R", {"Z"}, {{"proc_Q", {"Z", "k"}}, {"proc_P"}}}
proc_T = {name = "other_label", {}, {{"a"}}}

return {
  {"do", program = {{"a"}}, trace = "a", failure = false},
  {"do", program = {{"a", {}}}, trace = "a", failure = false, situation = {{"a", {}}}},
  {"do", program = {{"act", {1, "x", true}}}, trace = "act(1,x,true)", failure = false,
    situation = {{"act", {1, "x", true}}}},
  {"do", program = {{"a"}, {"b"}, {"a"}}, trace = "a b a", failure = false},
  {"do", program = {"a"}, trace = "a", failure = false},
  {"do", program = {}, trace = "", failure = false},
  {"do", program = {{"never"}}, trace = "", failure = true},
  {"do", program = {{"a"}, {"never"}, {"b"}}, trace = "a", failure = true},
  {"do", program = {{"proc_P"}}, trace = "a b", failure = false},
  {"do", program = {{"proc_P", {}}}, trace = "a b", failure = false},
  {"do", program = {"proc_P"}, trace = "a b", failure = false},
  {"do", program = {{"proc_Q", {1, 2}}}, trace = "act(2,1)", failure = false},
  {"do", program = {{"proc_S", {7}}}, trace = "act(7)", failure = false},
  {"do", program = {{"proc_R", {5}}}, trace = "act(k,5) a b", failure = false},
  {"do", program = {{"proc_T"}}, trace = "a", failure = false},
  {"do", program = {{"other_label"}}, error = {"other_label"}},
  {"do", program = {{"proc_P"}, {"proc_S", {"s"}}, {"proc_P"}}, trace = "a b act(s) a b", failure = false},
  {"do", program = {{"act", {1}}, {"act", {1, 2}}, {"act"}}, trace = "act(1) act(1,2) act", failure = false,
    situation = {{"act", {1}}, {"act", {1, 2}}, {"act", {}}}},
}
