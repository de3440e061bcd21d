-- Case: SPEC §8 star: zero iterations first, then one more each time; an iteration must act.
-- Why:
--  * Rule 18: star(d) in s first succeeds with s, so {star inc} gives "" and its solutions
--    start "", "inc", "inc inc" (depth-first: more iterations before other choices).
--  * {star inc; ?cnt(2)}: zero and one iterations fail the test, two pass: "inc inc".
--  * §8: an iteration that performs no action fails: {star ?true; ?false} fails after
--    trying zero iterations only (no hang), and {star ?true} has exactly 1 execution.
--  * {star (# ?true inc); ?cnt(1)}: zero fails the test; the ?true iteration is refused;
--    inc, then zero more: "inc".
--  * {star never}: zero iterations succeed; the iteration is impossible: 1 execution.
--  * star of a choice: depth-first "", a, a a, a a a (limit 4).
--  * tick_a / tick_b are possible while cnt < 2: executions in order "", tick_a,
--    tick_a tick_a, tick_a tick_b, tick_b, tick_b tick_a, tick_b tick_b (7). Requiring
--    cnt(2) and log(b) (no effect of tick_* on log) fails everywhere: §9 returns the longest
--    situation reached, the first of length 2: tick_a tick_a.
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
  {"do", program = {{"star", {"inc"}}}, trace = "", failure = false},
  {"solutions", program = {{"star", {"inc"}}}, limit = 3, count = 3, traces = {"", "inc", "inc inc"}},
  {"do", program = {{"star", {"inc"}}, {"?", {"cnt", {2}}}}, trace = "inc inc", failure = false},
  {"do", program = {{"star", {"?", true}}, {"?", false}}, trace = "", failure = true},
  {"solutions", program = {{"star", {"?", true}}}, count = 1, traces = {""}},
  {"do", program = {{"star", {"#", {"?", true}, {"inc"}}}, {"?", {"cnt", {1}}}}, trace = "inc", failure = false},
  {"solutions", program = {{"star", {"never"}}}, count = 1, traces = {""}},
  {"solutions", program = {{"star", {"#", {"a"}, {"b"}}}}, limit = 4, count = 4,
    traces = {"", "a", "a a", "a a a"}},
  {"solutions", program = {{"star", {"#", {"tick_a"}, {"tick_b"}}}}, count = 7,
    traces = {"", "tick_a", "tick_a tick_a", "tick_a tick_b", "tick_b", "tick_b tick_a", "tick_b tick_b"}},
  {"do", program = {{"star", {"#", {"tick_a"}, {"tick_b"}}}, {"?", {"cnt", {2}}}, {"?", {"log", {"b"}}}},
    trace = "tick_a tick_a", failure = true},
  {"do", program = {{"star", {{"tick_a"}, {"tick_b"}}}, {"?", {"cnt", {2}}}}, trace = "tick_a tick_b", failure = false},
}
