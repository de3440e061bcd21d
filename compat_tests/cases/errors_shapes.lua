-- Case: wrong shapes of statements and formulas (SPEC §8, §7, §11, rules 6, 7, 10,
-- COMPATIBILITY items 8, 9): static errors naming the place.
-- Why:
--  * Rule 6: every statement and formula has exactly the elements its row shows (only if's
--    d2 may be absent): {"?"}, {"?", f, g}, {"if", f}, {"if", f, d1, d2, d3}, {"while", f},
--    {"star"}, {"star", d, d}, {"pi", vs}, an action {A, args, extra}, {"not"},
--    {"not", f, g}, {"implies", f}, {"some", vs}, {"=", t}, {"=", t, u, v} are errors; the
--    path names the statement (program[2] when it is the second) or the formula
--    (program[1][2] inside the first statement's test). Paths below are checked as
--    prefixes, which a more precise path also contains.
--  * Rule 2: a nil among a list's elements 1..n is an error (a hole in a # statement, a
--    program, an and; these constructors have raw length 4, 3, 4 on every supported host).
--  * §8 row 1: an action's argument list must be a table (5, "x" are shape errors).
--  * Item 9: a statement starting with a number or boolean: "statement must start with a
--    name". Item 8 / rule 10: a string, number or nil is not a formula or list.
--  * Rule 7: variable lists are non-empty lists of distinct strings.
--  * Rule 6: all's body must be an implies.
--  * Every program is checked before the search, so the errors also come after a failing
--    test ({"?", false} first).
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
  {"do", program = {{"a"}, {"?"}}, error = {"program[2]"}},
  {"do", program = {{"?", true, true}}, error = {"program[1]"}},
  {"do", program = {{"if", true}}, error = {"program[1]"}},
  {"do", program = {{"if", true, {"a"}, {"a"}, {"a"}}}, error = {"program[1]"}},
  {"do", program = {{"while", true}}, error = {"program[1]"}},
  {"do", program = {{"star"}}, error = {"program[1]"}},
  {"do", program = {{"star", {"a"}, {"a"}}}, error = {"program[1]"}},
  {"do", program = {{"pi", {"X"}}}, error = {"program[1]"}},
  {"do", program = {{"a", {}, {}}}, error = {"program[1]"}},
  {"do", program = {{"act", 5}}, error = {"program[1]"}},
  {"do", program = {{"act", "x"}}, error = {"program[1]"}},
  {"do", program = {{"a"}, {1}}, error = {"program[2]", "statement must start with a name"}},
  {"do", program = {{true}}, error = {"program[1]", "statement must start with a name"}},
  {"do", program = {{"?", {"not"}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"not", true, true}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"implies", true}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"some", {"X"}}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"=", 1}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"=", 1, 2, 3}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", "p"}}, error = {"program[1]"}},
  {"do", program = {{"?", 3}}, error = {"program[1]"}},
  {"do", program = {{"if", "p", {"a"}}}, error = {"program[1]"}},
  {"holds", formula = "p", error = {}},
  {"holds", formula = 3, error = {}},
  {"do", program = {{"?", {"some", {}, true}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"some", {"X", "X"}, {"c", {"X"}}}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"some", {1}, true}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"some", "X", {"c", {"X"}}}}}, error = {"program[1][2]"}},
  {"do", program = {{"pi", {}, {"?", true}}}, error = {"program[1]"}},
  {"do", program = {{"pi", {"X", "X"}, {"?", {"c", {"X"}}}}}, error = {"program[1]"}},
  {"do", program = {{"?", {"all", {"X"}, {"c", {"X"}}}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", {"all", {"X"}, {"and", {"c", {"X"}}, true}}}}, error = {"program[1][2]"}},
  {"do", program = {{"?", false}, {"?"}}, error = {"program[2]"}},
  {"do", program = {{"#", {"a"}, {"while"}}}, error = {"program[1][3]"}},
  {"do", program = {{"#", {"a"}, nil, {"a"}}}, error = {"program[1]"}},
  {"do", program = {{"a"}, nil, {"a"}}, error = {}},
  {"do", program = {{"?", {"and", true, nil, true}}}, error = {"program[1][2]"}},
  {"do", program = 5, error = {}},
  {"do", program = "a", error = {}},
  {"do", program = nil, error = {}},
}
