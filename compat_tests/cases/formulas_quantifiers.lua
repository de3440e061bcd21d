-- Case: SPEC §7 some and all (in its implies form), the binding rules, nested quantifiers.
-- Why:
--  * §7 some: there are values for which the body holds; binding is Prolog-like
--    enumeration over the fluents' facts: an atom binds its unbound variables, a variable
--    twice must match the same value (pair(X, X) holds by (4, 4); e(X, X) has no such tuple),
--    and passes left to right ({"and", atom, comparison} filters), or tries its parts in order
--    (each part binding the same variables, rule 13).
--  * §7 all: {"all", vs, {"implies", f, g}} holds when g holds for every witness of f
--    (vacuously when f has none).
--  * §7: a some/all nested in the formula being enumerated is a check that binds nothing
--    outside itself; an inner variable shadows an outer one of the same name (§3).
--  * Strings that are not variables in scope are constants (§3): "z" and "w".
require "golog"

D_fluents = Set{"e", "c", "pair", "letters"}
D_act = {}
D_proc = {}
e = {name = "e", arity = 2, initially = {{1, "a"}, {2, "b"}, {3, "a"}}}
c = {name = "c", arity = 1, initially = {{"x"}, {"y"}}}
pair = {name = "pair", arity = 2, initially = {{1, 2}, {4, 4}}}
letters = {name = "letters", arity = 1, initially = {{"a"}, {"b"}, {"z"}}}

return {
  {"holds", formula = {"some", {"X"}, {"c", {"X"}}}, value = true},
  {"holds", formula = {"some", {"X", "Y"}, {"e", {"X", "Y"}}}, value = true},
  {"holds", formula = {"some", {"X"}, {"e", {"X", "z"}}}, value = false},
  {"holds", formula = {"some", {"X"}, {"pair", {"X", "X"}}}, value = true},
  {"holds", formula = {"some", {"X"}, {"e", {"X", "X"}}}, value = false},
  {"holds", formula = {"some", {"X"}, {"and", {"e", {"X", "a"}}, {">", "X", 1}}}, value = true},
  {"holds", formula = {"some", {"X"}, {"and", {"e", {"X", "a"}}, {">", "X", 3}}}, value = false},
  {"holds", formula = {"some", {"X"}, {"and", {"c", {"X"}}, {"not", {"=", "X", "x"}}}}, value = true},
  {"holds", formula = {"some", {"X"}, {"and", {"c", {"X"}}, {"not", {"c", {"X"}}}}}, value = false},
  {"holds", formula = {"some", {"X"}, {"or", {"and", {"c", {"X"}}, false}, {"e", {"X", "b"}}}}, value = true},
  {"holds", formula = {"some", {"X", "Y"}, {"and", {"e", {"X", "Y"}}, {"e", {"Y", "X"}}}}, value = false},
  {"holds", formula = {"some", {"X", "Y"}, {"and", {"pair", {"X", "Y"}}, {"e", {"Y", "b"}}}}, value = true},
  {"holds", formula = {"all", {"X", "Y"}, {"implies", {"e", {"X", "Y"}}, {">=", "X", 1}}}, value = true},
  {"holds", formula = {"all", {"X", "Y"}, {"implies", {"e", {"X", "Y"}}, {"=", "Y", "a"}}}, value = false},
  {"holds", formula = {"all", {"X"}, {"implies", {"c", {"X"}}, {"c", {"X"}}}}, value = true},
  {"holds", formula = {"all", {"X"}, {"implies", {"and", {"c", {"X"}}, {"=", "X", "w"}}, false}}, value = true},
  {"holds", formula = {"all", {"X"}, {"implies", {"c", {"X"}}, {"some", {"Y"}, {"e", {"Y", "a"}}}}}, value = true},
  {"holds", formula = {"some", {"L"}, {"and", {"letters", {"L"}},
    {"not", {"some", {"N"}, {"e", {"N", "L"}}}}}}, value = true},
  {"holds", formula = {"some", {"L"}, {"and", {"letters", {"L"}},
    {"all", {"N"}, {"implies", {"e", {"N", "L"}}, {">", "N", 1}}}}}, value = true},
  {"holds", formula = {"all", {"L"}, {"implies", {"letters", {"L"}},
    {"some", {"N"}, {"e", {"N", "L"}}}}}, value = false},
  {"holds", formula = {"some", {"X"}, {"and", {"c", {"X"}}, {"some", {"X"}, {"e", {"X", "a"}}}}}, value = true},
  {"holds", formula = {"some", {"X"}, {"and", {"c", {"X"}}, {"=", "X", "y"}}}, value = true},
  {"do", program = {{"?", {"some", {"X"}, {"and", {"letters", {"X"}}, {"=", "X", "z"}}}}}, trace = "", failure = false},
  {"do", program = {{"?", {"all", {"X"}, {"implies", {"letters", {"X"}}, {"c", {"X"}}}}}}, trace = "", failure = true},
}
