-- Case: non-terms and unbound variables (SPEC §3, §11, rules 2, 13, 14, 19).
-- Why:
--  * §3: a table, function or nil where a term is expected is an error; rule 14: NaN is not
--    a term; rule 2: a nil among a list's elements is an error ({nil, 2} has raw length 2 on
--    every supported host). Static: raised before the search, in programs, formulas, s.
--  * Rule 13: an atom binds its unbound variables; and passes left to right; every part of
--    an or must bind the same new variables; not, implies, comparisons and nested some/all
--    need all their variables bound (outer ones included). A some/all/pi whose formula does
--    not bind all its variables is a static error naming the variable (distinct names such
--    as Zq make the check meaningful).
--    Or parts binding different variables (X only vs X and Y; X vs none) are errors.
--  * Rule 19: pi's leading statement must be a test (an action or a procedure call first is
--    an error) whose formulas bind every pi variable.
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

local nan = 0 / 0

return {
  {"do", program = {{"act", {nan}}}, error = {"program[1]"}},
  {"do", program = {{"act", {{}}}}, error = {"program[1]"}},
  {"do", program = {{"act", {print}}}, error = {"program[1]"}},
  {"do", program = {{"act", {io.stdout}}}, error = {"program[1]"}},
  {"do", program = {{"act", {nil, 2}}}, error = {"program[1]"}},
  {"do", program = {{"?", {"f", {nan}}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"=", {}, 1}}}, error = {"program[1][2]"}},
  {"do", program = {{"proc_one", {{1}}}}, error = {"program[1]"}},
  {"holds", formula = {"=", nan, 1}, error = {}},
  {"holds", formula = {"f", {print}}, error = {}},
  {"has_fval", atom = {"f", {{}}}, error = {}},
  {"do", program = {{"?", false}, {"act", {{}}}}, error = {"program[2]"}},
  {"do", program = {{"?", {"some", {"Zq"}, {"=", "Zq", 1}}}}, error = {"Zq"}},
  {"do", program = {{"pi", {"Zp"}, {{"?", true}, {"act", {"Zp"}}}}}, error = {"Zp"}},
  {"do", program = {{"?", {"some", {"Zx", "Zy"}, {"c", {"Zx"}}}}}, error = {"Zy"}},
  {"do", program = {{"?", {"some", {"Zo"}, {"or", {"c", {"Zo"}}, true}}}}, error = {"Zo"}},
  {"do", program = {{"?", {"some", {"Zn"}, {"not", {"c", {"Zn"}}}}}}, error = {"Zn"}},
  {"do", program = {{"?", {"some", {"Zs"}, {"some", {"Zt"}, {"e", {"Zs", "Zt"}}}}}}, error = {"Zs"}},
  {"do", program = {{"?", {"some", {"Zi"}, {"implies", {"c", {"Zi"}}, true}}}}, error = {"Zi"}},
  {"do", program = {{"?", {"all", {"Za"}, {"implies", true, {"c", {"Za"}}}}}}, error = {"Za"}},
  {"do", program = {{"?", {"some", {"Zc"}, {"and", {"=", "Zc", "x"}, {"c", {"Zc"}}}}}}, error = {"Zc"}},
  {"do", program = {{"?", {"some", {"Zl"}, {"and", {"<", "Zl", 3}, {"f", {"Zl"}}}}}}, error = {"Zl"}},
  {"do", program = {{"if", {"some", {"Zf"}, {"not", {"c", {"Zf"}}}}, {"a"}}}, error = {"Zf"}},
  {"do", program = {{"while", {"some", {"Zw"}, {"=", "Zw", 1}}, {"a"}}}, error = {"Zw"}},
  {"do", program = {{"pi", {"Zr", "Zu"}, {{"?", {"c", {"Zr"}}}, {"act", {"Zr", "Zu"}}}}}, error = {"Zu"}},
  {"do", program = {{"pi", {"X"}, {{"act", {1}}, {"?", {"c", {"X"}}}}}}, error = {"program[1]"}},
  {"do", program = {{"pi", {"X"}, {{"proc_one", {1}}, {"?", {"c", {"X"}}}}}}, error = {"program[1]"}},
  {"do", program = {{"pi", {"X"}, {}}}, error = {"program[1]"}},
  {"do", program = {{"pi", {"X"}, {{"if", {"c", {"X"}}, {"a"}}}}}, error = {"program[1]"}},
  {"do", program = {{"?", {"some", {"Zm", "Zk"}, {"or", {"c", {"Zm"}}, {"e", {"Zm", "Zk"}}}}}}, error = {}},
  {"do", program = {{"pi", {"Zg"}, {{"?", {"or", {"c", {"Zg"}}, {"f", {1}}}}, {"act", {"Zg"}}}}}, error = {}},
  -- the good forms of the same shapes
  {"do", program = {{"?", {"some", {"Zq"}, {"and", {"f", {"Zq"}}, {"=", "Zq", 1}}}}}, trace = "", failure = false},
  {"do", program = {{"?", {"some", {"Zo"}, {"or", {"c", {"Zo"}}, {"f", {"Zo"}}}}}}, trace = "", failure = false},
}
