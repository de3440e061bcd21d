-- Case: SPEC §8 witnesses of if/while `some` conditions, backtracking into them, and the
-- else branch only when there is no witness; rule 10 (a list condition binds nothing).
-- Why:
--  * §8 "Witnesses of conditions": a some condition of if binds its variables in d1; the
--    other witnesses are tried in order on backtracking (a later ?log(y) picks X = y); the
--    else branch runs only when there is no witness, so when every witness's continuation
--    fails the else branch is never tried: the if fails, Do returns act(x) (§9: first of the
--    equally long situations), and solutions has exactly the 3 witness executions.
--  * No witness: the else branch runs ("a"), or nothing when it is left out.
--  * while: item = i1, i2; remove(X) retracts it; the condition's witnesses give both
--    orders (2 executions), and a test on the last removal backtracks into iteration 1.
--  * Rule 10/17: a list {{"some", ...}} is not a single some formula: it binds nothing
--    ("X" stays a constant: act(X)) and succeeds once.
--  * A `not` of a some is not a some formula: it binds nothing either.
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

D_fluents.item = true
D_fluents.lastrm = true
D_act.remove = true
item = {name = "item", arity = 1, initially = {{"i1"}, {"i2"}}}
function item.remove(x, prev, s) return Retract({x}, prev) end
lastrm = {name = "lastrm", arity = 1, initially = {}}
function lastrm.remove(x, prev, s) return {{x}} end
remove = {name = "remove", Poss = function(x, s) return has_fval({"item", {x}}, s) end}

local if_c = {"if", {"some", {"X"}, {"c", {"X"}}}, {"act", {"X"}}, {"a"}}
local drain = {"while", {"some", {"X"}, {"item", {"X"}}}, {"remove", {"X"}}}

return {
  {"do", program = {if_c}, trace = "act(x)", failure = false},
  {"do", program = {if_c, {"?", {"log", {"y"}}}}, trace = "act(y)", failure = false},
  {"do", program = {if_c, {"?", false}}, trace = "act(x)", failure = true},
  {"solutions", program = {if_c}, count = 3, traces = {"act(x)", "act(y)", "act(z)"}},
  {"do", program = {{"if", {"some", {"X"}, {"and", {"c", {"X"}}, {"=", "X", "w"}}}, {"act", {"X"}}, {"a"}}},
    trace = "a", failure = false},
  {"do", program = {{"if", {"some", {"X"}, {"and", {"c", {"X"}}, {"=", "X", "w"}}}, {"act", {"X"}}}},
    trace = "", failure = false},
  {"solutions", program = {{"if", {"some", {"X"}, {"and", {"c", {"X"}}, {"=", "X", "w"}}}, {"act", {"X"}}}},
    count = 1, traces = {""}},
  {"do", program = {drain}, trace = "remove(i1) remove(i2)", failure = false},
  {"solutions", program = {drain}, count = 2, traces = {"remove(i1) remove(i2)", "remove(i2) remove(i1)"}},
  {"do", program = {drain, {"?", {"lastrm", {"i1"}}}}, trace = "remove(i2) remove(i1)", failure = false},
  {"do", program = {{"if", {{"some", {"X"}, {"c", {"X"}}}}, {"act", {"X"}}}}, trace = "act(X)", failure = false},
  {"solutions", program = {{"if", {{"some", {"X"}, {"c", {"X"}}}}, {"act", {"X"}}}}, count = 1},
  {"do", program = {{"if", {"not", {"some", {"X"}, {"c", {"X"}}}}, {"a"}, {"act", {"X"}}}},
    trace = "act(X)", failure = false},
  {"solutions", program = {{"while", {"some", {"X"}, {"and", {"item", {"X"}}, {"~=", "X", "i2"}}},
    {"remove", {"X"}}}}, count = 1, traces = {"remove(i1)"}},
}
