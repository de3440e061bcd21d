-- Case: bad and edge-case options (SPEC §9, rules 5, 25, 26, 27, COMPATIBILITY item 12).
-- Why:
--  * Rule 27: opts is nil or a table (5, "x" are errors); unknown keys are ignored.
--  * Rule 5 / 25: max_steps is a number with an integer value >= 0: 1.5, "3", -1, true are
--    static errors naming max_steps; 1.0 counts as 1.
--  * Rule 25: each reach of a primitive action counts, before Poss, whatever Poss says: with
--    max_steps = 0 the first reach raises "max_steps (0) exhausted"; a program with no action
--    needs none; with max_steps = 1, {# never a} reaches never (1) and then a (2): raises;
--    the actions of s never count.
--  * Rule 26 / item 12: max_depth is an integer >= 0; 0 allows no procedure call at all,
--    raising "max_depth (0) exceeded" at the first call; sequential calls do not accumulate.
--  * -0.0 is an integer >= 0, the limit 0, written "0" in the message on every host (not
--    tostring's "-0" of Lua 5.1 and LuaJIT).
--  * holds and has_fval take opts too (rule 24): a non-table opts is an error.
require "golog"

D_fluents = Set{"p", "f", "e", "c", "flu_only"}
D_act = Set{"a", "act"}
D_proc = Set{"proc_one", "proc_two"}
p = {name = "p", arity = 0, initially = true}
f = {name = "f", arity = 1, initially = {{1}}}
e = {name = "e", arity = 2, initially = {{1, "a"}}}
c = {name = "c", arity = 1, initially = {{"x"}, {"y"}}}
flu_only = {name = "flu_only", arity = 0, initially = false}
a = {name = "a", Poss = function() return true end}
act = {name = "act", Poss = function() return true end}
proc_one = {name = "one", {"X"}, {{"act", {"X"}}}}
proc_two = {name = "two", {"X", "Y"}, {{"act", {"X", "Y"}}}}

D_act.never = true
never = {name = "never", Poss = function() return false end}

return {
  {"do", program = {{"a"}}, opts = 5, error = {}},
  {"do", program = {{"a"}}, opts = "x", error = {}},
  {"do", program = {{"a"}}, opts = {}, trace = "a", failure = false},
  {"do", program = {{"a"}}, opts = {unknown_key = 1, another = {}}, trace = "a", failure = false},
  {"do", program = {{"a"}}, opts = {max_steps = 1.5}, error = {"max_steps"}},
  {"do", program = {{"a"}}, opts = {max_steps = "3"}, error = {"max_steps"}},
  {"do", program = {{"a"}}, opts = {max_steps = -1}, error = {"max_steps"}},
  {"do", program = {{"a"}}, opts = {max_steps = true}, error = {"max_steps"}},
  {"do", program = {{"a"}}, opts = {max_steps = 0 / 0}, error = {"max_steps"}},
  {"do", program = {{"a"}}, opts = {max_steps = 1.0}, trace = "a", failure = false},
  {"do", program = {{"a"}, {"a"}}, opts = {max_steps = 1.0}, error = {"max_steps (1) exhausted"}},
  {"do", program = {{"?", true}}, opts = {max_steps = 0}, trace = "", failure = false},
  {"do", program = {{"a"}}, opts = {max_steps = 0}, error = {"max_steps (0) exhausted"}},
  -- -0.0 is the integer 0 (-0.0 >= 0), and the message says 0, not -0.
  {"do", program = {{"a"}}, opts = {max_steps = -0.0}, error = {"max_steps (0) exhausted"}},
  {"do", program = {{"never"}}, opts = {max_steps = 1}, trace = "", failure = true},
  {"do", program = {{"#", {"never"}, {"a"}}}, opts = {max_steps = 1}, error = {"max_steps (1) exhausted"}},
  {"do", program = {{"#", {"never"}, {"a"}}}, opts = {max_steps = 2}, trace = "a", failure = false},
  {"do", program = {{"a"}}, s = {{"a"}, {"a"}}, opts = {max_steps = 1}, trace = "a a a", failure = false},
  {"do", program = {{"a"}}, opts = {max_depth = -1}, error = {"max_depth"}},
  {"do", program = {{"a"}}, opts = {max_depth = 2.5}, error = {"max_depth"}},
  {"do", program = {{"a"}}, opts = {max_depth = "2"}, error = {"max_depth"}},
  {"do", program = {{"a"}}, opts = {max_depth = 0}, trace = "a", failure = false},
  {"do", program = {{"proc_one", {1}}}, opts = {max_depth = 0}, error = {"max_depth (0) exceeded"}},
  {"do", program = {{"proc_one", {1}}}, opts = {max_depth = -0.0}, error = {"max_depth (0) exceeded"}},
  {"do", program = {{"proc_one", {1}}, {"proc_one", {2}}, {"proc_one", {3}}}, opts = {max_depth = 1},
    trace = "act(1) act(2) act(3)", failure = false},
  {"do", program = {{"proc_one", {1}}}, opts = {max_depth = 1.0}, trace = "act(1)", failure = false},
  {"solutions", program = {{"a"}}, opts = {max_steps = -2}, error = {"max_steps"}},
  {"solutions", program = {{"a"}}, opts = 7, error = {}},
  {"holds", formula = true, opts = 5, error = {}},
  {"has_fval", atom = {"p"}, opts = "x", error = {}},
}
