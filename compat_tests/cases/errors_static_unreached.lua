-- Case: static errors are found in the whole program and in every procedure of D_proc,
-- reached or not (SPEC §11 "When errors are raised").
-- Why:
--  * §11: a wrong shape, unknown name, argument count, non-term, unbound variable are found
--    before the search starts, in the whole program and in every procedure of D_proc: an
--    unused procedure with an unknown statement, an unbound variable or a bad call makes
--    every Do raise, even Do({}, {}); so do errors after a failing test, in an untried #
--    branch, in the untaken if branch, in the body of a while whose condition is false, in
--    a star body (zero iterations suffice), and in a part of a formula that laziness would
--    never evaluate (the `or`'s second part after true).
--  * Rule 24 / COMPATIBILITY item 19: holds and has_fval check only opts, s (with the
--    declarations of the actions it names) and the fluents their formula names: a broken
--    procedure or an action without Poss that they do not name does not make them fail; an s
--    naming that action does. Do checks every declaration.
--  * Contrast (rule 20): the same positions with a dynamic error do not raise (laziness.lua).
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

local function with_proc(body, params)
  return setmetatable({D_proc = {proc_one = true, proc_two = true, proc_unused = true},
    proc_unused = {name = "unused", params or {}, body}}, {__index = _G})
end

local no_poss = setmetatable({act = {name = "act"}}, {__index = _G})

return {
  {"do", program = {}, opts = {env = with_proc({{"a"}})}, trace = "", failure = false},
  {"do", program = {}, opts = {env = with_proc({{"nosuch_u"}})}, error = {"nosuch_u"}},
  {"do", program = {{"a"}}, opts = {env = with_proc({{"nosuch_u"}})}, error = {"nosuch_u"}},
  {"do", program = {}, opts = {env = with_proc({{"?", {"some", {"Zu"}, {"not", {"c", {"Zu"}}}}}})}, error = {"Zu"}},
  {"do", program = {}, opts = {env = with_proc({{"proc_one", {1, 2}}})}, error = {}},
  {"do", program = {}, opts = {env = with_proc({{"act", {{}}}})}, error = {}},
  {"do", program = {}, opts = {env = with_proc({{"?"}})}, error = {}},
  {"holds", formula = true, opts = {env = with_proc({{"nosuch_u"}})}, value = true},
  {"holds", formula = {"p"}, opts = {env = no_poss}, value = true},
  {"has_fval", atom = {"f", {nil}}, opts = {env = no_poss}, value = {{1}}},
  {"holds", formula = {"p"}, s = {{"a"}}, opts = {env = no_poss}, value = true},
  {"holds", formula = {"p"}, s = {{"act", {1}}}, opts = {env = no_poss}, error = {"D_act.act"}},
  {"do", program = {}, opts = {env = no_poss}, error = {"D_act.act"}},
  {"do", program = {{"?", false}, {"nosuch1"}}, error = {"nosuch1"}},
  {"do", program = {{"#", {"a"}, {"nosuch2"}}}, error = {"nosuch2"}},
  {"do", program = {{"if", true, {"a"}, {"nosuch3"}}}, error = {"nosuch3"}},
  {"do", program = {{"while", false, {"nosuch4"}}}, error = {"nosuch4"}},
  {"do", program = {{"star", {"nosuch5"}}}, error = {"nosuch5"}},
  {"do", program = {{"#", {"a"}, {"proc_two", {1}}}}, error = {"program[1][3]"}},
  {"do", program = {{"?", {"or", true, {"nofl_u"}}}}, error = {"nofl_u"}},
  {"holds", formula = {"or", true, {"nofl_u2", {1}}}, error = {"nofl_u2"}},
  {"holds", formula = {"and", false, {"some", {"Zv"}, {"=", "Zv", 1}}}, error = {"Zv"}},
}
