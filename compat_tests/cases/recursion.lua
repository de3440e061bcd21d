-- Case: recursive and mutually recursive procedures, with guards, and max_depth (SPEC §6,
-- rule 26).
-- Why:
--  * §6: procedures may call themselves and each other. proc_clear: if some X. item(X) then
--    remove(X); clear. Items i1, i2, i3 (remove retracts, keeping order): first execution
--    removes them in order; solutions has 3! = 6, in lexicographic order of the witness
--    choices (each level's witnesses in value order).
--  * Rule 26: a call is active until its body's last statement completes, tail position or
--    not: clear nests 4 deep (the 4th call finds no witness). max_depth 4 works, 3 raises.
--    The default max_depth (1000) stops an unguarded recursion that acts nothing
--    ("max_depth (1000) exceeded"); so does max_depth 50.
--  * Depth is restored on backtracking: a 3-deep call chain that fails, then a 1-deep call,
--    with max_depth 3. A tail call still counts: proc_tail (a; inner) needs depth 2.
--  * Mutual recursion: ping removes with rm_ping and calls pong, which removes with
--    rm_pong and calls ping: rm_ping(i1) rm_pong(i2) rm_ping(i3).
--  * Recursion on a parameter: chain(X) steps to the Y with link(X, Y) until none: chain(1)
--    gives step(2) step(3) step(4).
require "golog"

D_fluents = Set{"item", "link"}
D_act = Set{"remove", "rm_ping", "rm_pong", "step", "a"}
D_proc = Set{"proc_clear", "proc_ping", "proc_pong", "proc_loop", "proc_chain",
  "proc_d1", "proc_d2", "proc_d3", "proc_one", "proc_tail", "proc_inner"}

item = {name = "item", arity = 1, initially = {{"i1"}, {"i2"}, {"i3"}}}
local function retract(x, prev) return Retract({x}, prev) end
item.remove = function(x, prev) return retract(x, prev) end
item.rm_ping = function(x, prev) return retract(x, prev) end
item.rm_pong = function(x, prev) return retract(x, prev) end
link = {name = "link", arity = 2, initially = {{1, 2}, {2, 3}, {3, 4}}}

local function has_item(x, s) return has_fval({"item", {x}}, s) end
remove = {name = "remove", Poss = has_item}
rm_ping = {name = "rm_ping", Poss = has_item}
rm_pong = {name = "rm_pong", Poss = has_item}
step = {name = "step", Poss = function() return true end}
a = {name = "a", Poss = function() return true end}

local some_item = {"some", {"X"}, {"item", {"X"}}}
proc_clear = {name = "clear", {}, {{"if", some_item, {{"remove", {"X"}}, {"proc_clear"}}}}}
proc_ping = {name = "ping", {}, {{"if", some_item, {{"rm_ping", {"X"}}, {"proc_pong"}}}}}
proc_pong = {name = "pong", {}, {{"if", some_item, {{"rm_pong", {"X"}}, {"proc_ping"}}}}}
proc_loop = {name = "loop", {}, {{"proc_loop"}}}
proc_chain = {name = "chain", {"X"},
  {{"if", {"some", {"Y"}, {"link", {"X", "Y"}}}, {{"step", {"Y"}}, {"proc_chain", {"Y"}}}}}}
proc_d1 = {name = "d1", {}, {{"proc_d2"}}}
proc_d2 = {name = "d2", {}, {{"proc_d3"}}}
proc_d3 = {name = "d3", {}, {{"a"}}}
proc_one = {name = "one", {}, {{"a"}, {"a"}}}
proc_tail = {name = "tail", {}, {{"a"}, {"proc_inner"}}}
proc_inner = {name = "inner", {}, {{"a"}}}

local function r(a, b, c) return "remove(" .. a .. ") remove(" .. b .. ") remove(" .. c .. ")" end

return {
  {"do", program = {{"proc_clear"}}, trace = r("i1", "i2", "i3"), failure = false},
  {"solutions", program = {{"proc_clear"}}, count = 6, traces = {r("i1", "i2", "i3"), r("i1", "i3", "i2"),
    r("i2", "i1", "i3"), r("i2", "i3", "i1"), r("i3", "i1", "i2"), r("i3", "i2", "i1")}},
  {"do", program = {{"proc_clear"}}, opts = {max_depth = 4}, trace = r("i1", "i2", "i3"), failure = false},
  {"do", program = {{"proc_clear"}}, opts = {max_depth = 3}, error = {"max_depth (3) exceeded"}},
  {"do", program = {{"proc_loop"}}, opts = {max_depth = 50}, error = {"max_depth (50) exceeded"}},
  {"do", program = {{"proc_loop"}}, error = {"max_depth (1000) exceeded"}},
  {"do", program = {{"#", {{"proc_d1"}, {"?", false}}, {"proc_one"}}}, opts = {max_depth = 3},
    trace = "a a", failure = false},
  {"do", program = {{"#", {{"proc_d1"}, {"?", false}}, {"proc_one"}}}, opts = {max_depth = 2},
    error = {"max_depth (2) exceeded"}},
  {"do", program = {{"proc_tail"}}, opts = {max_depth = 2}, trace = "a a", failure = false},
  {"do", program = {{"proc_tail"}}, opts = {max_depth = 1}, error = {"max_depth (1) exceeded"}},
  {"do", program = {{"proc_ping"}}, trace = "rm_ping(i1) rm_pong(i2) rm_ping(i3)", failure = false},
  {"do", program = {{"proc_chain", {1}}}, trace = "step(2) step(3) step(4)", failure = false},
  {"do", program = {{"proc_chain", {3}}}, trace = "step(4)", failure = false},
  {"do", program = {{"proc_chain", {4}}}, trace = "", failure = false},
}
