-- Case: SPEC §7 comparisons: = and ~= never fail; order comparisons are Lua's, errors
-- between a number and a string or on booleans (COMPATIBILITY item 5: dynamic errors).
-- Why:
--  * §3 and §7: {"=", "3", 3} is false, {"=", 3, 3.0} true (Lua's == without metamethods);
--    booleans compare with = and ~= only.
--  * §7 / rule 15: <, <=, >, >= as Lua: strings bytewise ("10" < "9", "B" < "a", "" < "a"),
--    numbers numerically (10 < 9 false, 2 < 2.5 true, 2 >= 2.0 true).
--  * §7: an order comparison between a number and a string, or of booleans, is an error; in
--    a program it is raised when evaluated, naming the formula's place:
--    "golog: program[1][2]: attempt to compare number with string" (item 5's example).
--  * Item 5: it is dynamic: behind a failing test, or in an untried second branch, or after
--    a false conjunct (rule 16), it is never evaluated and nothing is raised.
--  * With variables: X is bound by the atom first (and passes bindings left to right);
--    c's values are strings, so X < 1 is a string-number comparison error.
require "golog"

D_fluents = Set{"e", "c"}
D_act = Set{}
D_proc = Set{}
e = {name = "e", arity = 2, initially = {{1, "a"}, {2, "b"}, {3, "a"}}}
c = {name = "c", arity = 1, initially = {{"x"}, {"y"}}}

return {
  {"holds", formula = {"=", 3, 3}, value = true},
  {"holds", formula = {"=", "3", 3}, value = false},
  {"holds", formula = {"=", 3, 3.0}, value = true},
  {"holds", formula = {"~=", 3, 3.0}, value = false},
  {"holds", formula = {"~=", "3", 3}, value = true},
  {"holds", formula = {"=", "a", "a"}, value = true},
  {"holds", formula = {"=", true, true}, value = true},
  {"holds", formula = {"=", true, "true"}, value = false},
  {"holds", formula = {"~=", false, 0}, value = true},
  {"holds", formula = {"=", false, false}, value = true},
  {"holds", formula = {"=", 1, "x"}, value = false},
  {"holds", formula = {"<", 1, 2}, value = true},
  {"holds", formula = {"<", 2, 1}, value = false},
  {"holds", formula = {"<", 2, 2}, value = false},
  {"holds", formula = {"<=", 2, 2}, value = true},
  {"holds", formula = {"<=", 3, 2}, value = false},
  {"holds", formula = {">", 2.5, 2}, value = true},
  {"holds", formula = {">=", 2, 2.0}, value = true},
  {"holds", formula = {"<", 2, 2.5}, value = true},
  {"holds", formula = {"<", -1, 0}, value = true},
  {"holds", formula = {">", "b", "a"}, value = true},
  {"holds", formula = {">=", "a", "b"}, value = false},
  {"holds", formula = {"<", "10", "9"}, value = true},
  {"holds", formula = {"<", 10, 9}, value = false},
  {"holds", formula = {"<", "B", "a"}, value = true},
  {"holds", formula = {"<", "", "a"}, value = true},
  {"holds", formula = {"<=", "ab", "ab"}, value = true},
  {"holds", formula = {"<", 1, "2"}, error = {"attempt to compare number with string"}},
  {"holds", formula = {"<", "2", 1}, error = {"attempt to compare"}},
  {"holds", formula = {"<", true, false}, error = {"attempt to compare"}},
  {"holds", formula = {">=", 1, true}, error = {"attempt to compare"}},
  {"do", program = {{"?", {"<", 1, "2"}}}, error = {"program[1][2]", "attempt to compare number with string"}},
  {"do", program = {{"?", false}, {"?", {"<", 1, "2"}}}, trace = "", failure = true},
  {"do", program = {{"#", {"?", true}, {"?", {"<", 1, "2"}}}}, trace = "", failure = false},
  {"holds", formula = {"and", false, {"<", 1, "x"}}, value = false},
  {"holds", formula = {"or", true, {"<", true, true}}, value = true},
  {"holds", formula = {"some", {"X"}, {"and", {"e", {"X", "a"}}, {"<", "X", 2}}}, value = true},
  {"holds", formula = {"some", {"X"}, {"and", {"c", {"X"}}, {"<", "X", 1}}}, error = {"attempt to compare"}},
  {"holds", formula = {"some", {"X"}, {"and", {"c", {"X"}}, {"=", "X", 1}}}, value = false},
}
