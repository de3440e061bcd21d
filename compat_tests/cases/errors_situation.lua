-- Case: bad situations given as s (SPEC §9, rule 11, §10, rule 24): static errors in Do,
-- solutions, holds and has_fval.
-- Why:
--  * §9 / rule 11: s is nil, {} or a list whose elements are {name} or {name, args}, name in
--    D_act, args a list of terms. A number or string s, an element that is not a table, a
--    name not in D_act (nosuch, flu_only a fluent), a non-table args, a non-term argument
--    (table, NaN), a non-string name, a third element are errors, checked before the search
--    (so even a program that fails at once raises). An unknown name's message contains it.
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

return {
  {"do", program = {}, s = 5, error = {}},
  {"do", program = {}, s = "a", error = {}},
  {"do", program = {}, s = {"a"}, error = {}},
  {"do", program = {}, s = {{"nosuch_s"}}, error = {"nosuch_s"}},
  {"do", program = {}, s = {{"flu_only"}}, error = {"flu_only"}},
  {"do", program = {}, s = {{"a", 5}}, error = {}},
  {"do", program = {}, s = {{"act", {{}}}}, error = {}},
  {"do", program = {}, s = {{"act", {0 / 0}}}, error = {}},
  {"do", program = {}, s = {{1}}, error = {}},
  {"do", program = {}, s = {{}}, error = {}},
  {"do", program = {}, s = {{"a", {}, "extra"}}, error = {}},
  {"do", program = {{"?", false}}, s = {{"nosuch_s2"}}, error = {"nosuch_s2"}},
  {"do", program = {}, s = {{"a"}, {"act", {1}}}, failure = false, situation = {{"a", {}}, {"act", {1}}}},
  {"solutions", program = {}, s = {{"nosuch_s3"}}, error = {"nosuch_s3"}},
  {"holds", formula = true, s = 5, error = {}},
  {"holds", formula = true, s = {{"nosuch_s4"}}, error = {"nosuch_s4"}},
  {"has_fval", atom = {"p"}, s = {{"act", {print}}}, error = {}},
  {"has_fval", atom = {"p"}, s = {{"a"}}, value = true},
}
