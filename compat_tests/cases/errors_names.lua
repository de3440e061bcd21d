-- Case: unknown names and keywords, wrong arity and argument counts (SPEC §2, §4, §6, §8,
-- §11): static errors whose message contains the name.
-- Why:
--  * §8: a statement head that is not a keyword is looked up in D_act and D_proc; a name in
--    neither is an error containing it (nosuch; flu_only, a fluent; "and", a formula
--    keyword). A fluent atom's name must be in D_fluents (nofl; "a" is an action; "if" is a
--    statement keyword).
--  * §6: a call's number of arguments must equal the parameters' (static, naming the call's
--    place program[1]).
--  * §4/§7: an atom {F, {t1..tk}} must have k = F's arity; {F} only for arity 0.
--  * §10: has_fval's atom is {F, {t1..tk}}: a non-table atom or argument list (false too), a keyword or a
--    number as F are errors; holds(nil) is no formula.
--  * §10/rule 24: holds and has_fval check their own formula/atom the same way.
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
  {"do", program = {{"nosuch"}}, error = {"program[1]", "nosuch"}},
  {"do", program = {{"a"}, {"nosuch2", {1}}}, error = {"program[2]", "nosuch2"}},
  {"do", program = {{"flu_only"}}, error = {"flu_only"}},
  {"do", program = {{"and", true}}, error = {"and"}},
  {"do", program = {{"?", {"nofl", {}}}}, error = {"nofl"}},
  {"do", program = {{"?", {"nofl2"}}}, error = {"nofl2"}},
  {"do", program = {{"?", {"act", {}}}}, error = {"act"}},
  {"do", program = {{"?", {"if", true}}}, error = {"if"}},
  {"holds", formula = {"nofl3", {1}}, error = {"nofl3"}},
  {"has_fval", atom = {"nofl4", {nil}}, error = {"nofl4"}},
  {"do", program = {{"proc_one"}}, error = {"program[1]"}},
  {"do", program = {{"proc_one", {1, 2}}}, error = {"program[1]"}},
  {"do", program = {{"proc_two", {1}}}, error = {"program[1]"}},
  {"do", program = {{"proc_one", {1}}}, trace = "act(1)", failure = false},
  {"do", program = {{"?", {"f", {1, 2}}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"f"}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"f", {}}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"p", {1}}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"e", {1}}}}, error = {"program[1][2]"}},
  {"holds", formula = {"f", {1, 2}}, error = {}},
  {"has_fval", atom = {"e", {nil, nil, 3}}, error = {}},
  {"has_fval", atom = {"f", {nil}}, value = {{1}}},
  {"do", program = {{"?", {"f", 1}}}, error = {"program[1][2]"}},
  {"has_fval", atom = {"f", 5}, error = {}},
  -- false is no list either (not a missing list, which leaves every argument free).
  {"has_fval", atom = {"f", false}, error = {"atom[2]", "arguments must be a list, got boolean"}},
  {"has_fval", atom = {"p", false}, error = {"atom[2]", "arguments must be a list, got boolean"}},
  {"has_fval", atom = "f", error = {}},
  {"has_fval", atom = {"and", {}}, error = {}},
  {"has_fval", atom = {5, {nil}}, error = {}},
  {"holds", formula = nil, error = {}},
  {"do", program = {{"?", {5, {1}}}}, error = {"program[1]"}},
}
