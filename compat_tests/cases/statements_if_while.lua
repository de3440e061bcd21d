-- Case: SPEC §8 if (with and without else) and while, including iterations that act nothing.
-- Why:
--  * §8 if row: d1 when f holds, else d2; d2 may be left out (then nothing happens); the
--    branches may be programs; a list condition is a conjunction (rule 10; {} holds).
--  * Vanilla's if(P,E1,E2) is (?P;E1) # (?-P;E2) (paper §3.2): when P holds and E1 fails,
--    the else branch is not tried: {if p never a} fails with s (trace "", true).
--  * Backtracking into a branch: {if p (# a b) act(1)}; ?log(b) gives "b".
--  * §8 while row: repeat d while f holds (cnt 0 -> 3: inc inc inc); a false condition runs
--    nothing; an iteration that performs no action fails, so {while true ?true} and
--    {while p ?true} fail (no hang), and {while not cnt(2) (# ?true inc)} takes inc twice.
--  * A body that fails while the condition still holds fails the loop (no exit: the exit
--    needs the condition false).
--  * solutions: each of 2 iterations chooses inc or (a inc): 4 executions in depth-first
--    order.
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

return {
  {"do", program = {{"if", {"p"}, {"a"}, {"b"}}}, trace = "a", failure = false},
  {"do", program = {{"if", {"q"}, {"a"}, {"b"}}}, trace = "b", failure = false},
  {"do", program = {{"if", {"q"}, {"a"}}}, trace = "", failure = false},
  {"do", program = {{"if", {"p"}, {"a"}}}, trace = "a", failure = false},
  {"do", program = {{"if", {"q"}, {{"a"}}, {{"b"}, {"a"}}}}, trace = "b a", failure = false},
  {"do", program = {{"if", {{"p"}, {"q"}}, {"a"}, {"b"}}}, trace = "b", failure = false},
  {"do", program = {{"if", {}, {"a"}, {"b"}}}, trace = "a", failure = false},
  {"do", program = {{"if", {"p"}, {"never"}, {"a"}}}, trace = "", failure = true},
  {"do", program = {{"if", {"p"}, {"#", {"a"}, {"b"}}, {"act", {1}}}, {"?", {"log", {"b"}}}},
    trace = "b", failure = false},
  {"solutions", program = {{"if", {"or", {"p"}, {"p"}}, {"a"}, {"b"}}}, count = 1, traces = {"a"}},
  {"do", program = {{"while", {"not", {"cnt", {3}}}, {"inc"}}}, trace = "inc inc inc", failure = false},
  {"do", program = {{"while", {"q"}, {"a"}}}, trace = "", failure = false},
  {"do", program = {{"while", true, {"?", true}}}, trace = "", failure = true},
  {"do", program = {{"while", {"p"}, {"?", true}}}, trace = "", failure = true},
  {"do", program = {{"while", {"not", {"cnt", {2}}}, {"#", {"?", true}, {"inc"}}}}, trace = "inc inc", failure = false},
  {"do", program = {{"while", {"p"}, {"never"}}}, trace = "", failure = true},
  {"do", program = {{"while", {"not", {"cnt", {2}}}, {{"inc"}, {"a"}}}}, trace = "inc a inc a", failure = false},
  {"solutions", program = {{"while", {"not", {"cnt", {2}}}, {"#", {"inc"}, {{"a"}, {"inc"}}}}},
    count = 4, traces = {"inc inc", "inc a inc", "a inc inc", "a inc a inc"}},
  {"solutions", program = {{"while", true, {"?", true}}}, count = 0},
}
