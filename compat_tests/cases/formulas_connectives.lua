-- Case: SPEC §7 formulas: true/false, fluent atoms of arity 0 and k, and/or (also empty),
-- not, implies, and the list form of a test/holds (rule 10, COMPATIBILITY item 8).
-- Why:
--  * §7 row 1: true and false are the Lua booleans.
--  * §7 row 2 and §4: {F} and {F, {}} for arity 0 read the boolean value (p true, q false,
--    r's initially returns nil which rule 21 reads as the empty value, false); {F, {t..}}
--    holds when the tuple is in the value; "1" ~= 1 but 1 == 1.0 (§3).
--  * §7 row 3: and/or over their parts, empty and = true, empty or = false.
--  * §7 row 4: not, implies (false antecedent gives true).
--  * Rule 10: a list of formulas is their conjunction ({} holds); §8 ? row: {true, false} is
--    a list (its first element is not a string), so it does not hold.
--  * In a program, a test that fails makes Do fail with s itself (§9): trace "", true.
--  * D_act and D_proc are left undeclared: rule 9, a missing D_* set is empty.
require "golog"

D_fluents = Set{"p", "q", "r", "e", "c"}
p = {name = "p", arity = 0, initially = true}
q = {name = "q", arity = 0, initially = false}
r = {name = "r", arity = 0, initially = function() return nil end}
e = {name = "e", arity = 2, initially = {{1, "a"}, {2, "b"}, {3, "a"}}}
c = {name = "c", arity = 1, initially = function() return {{"x"}, {"y"}} end}

return {
  {"holds", formula = true, value = true},
  {"holds", formula = false, value = false},
  {"holds", formula = {"p"}, value = true},
  {"holds", formula = {"p", {}}, value = true},
  {"holds", formula = {"q"}, value = false},
  {"holds", formula = {"q", {}}, value = false},
  {"holds", formula = {"r"}, value = false},
  {"holds", formula = {"e", {1, "a"}}, value = true},
  {"holds", formula = {"e", {2, "a"}}, value = false},
  {"holds", formula = {"e", {"1", "a"}}, value = false},
  {"holds", formula = {"e", {3.0, "a"}}, value = true},
  {"holds", formula = {"c", {"y"}}, value = true},
  {"holds", formula = {"c", {"z"}}, value = false},
  {"holds", formula = {"and"}, value = true},
  {"holds", formula = {"or"}, value = false},
  {"holds", formula = {"and", {"p"}}, value = true},
  {"holds", formula = {"and", {"p"}, {"q"}}, value = false},
  {"holds", formula = {"and", {"p"}, true, {"c", {"x"}}}, value = true},
  {"holds", formula = {"or", {"q"}, false, {"c", {"y"}}}, value = true},
  {"holds", formula = {"or", {"q"}, {"r"}}, value = false},
  {"holds", formula = {"or", {"and", {"p"}, {"q"}}, {"and", {"p"}, {"not", {"q"}}}}, value = true},
  {"holds", formula = {"not", {"q"}}, value = true},
  {"holds", formula = {"not", {"p"}}, value = false},
  {"holds", formula = {"not", {"not", {"p"}}}, value = true},
  {"holds", formula = {"implies", {"q"}, {"p"}}, value = true},
  {"holds", formula = {"implies", {"q"}, false}, value = true},
  {"holds", formula = {"implies", {"p"}, {"q"}}, value = false},
  {"holds", formula = {"implies", {"p"}, {"c", {"x"}}}, value = true},
  {"holds", formula = {{"p"}, {"c", {"x"}}}, value = true},
  {"holds", formula = {{"p"}, {"q"}}, value = false},
  {"holds", formula = {}, value = true},
  {"holds", formula = {true, false}, value = false},
  {"holds", formula = {true}, value = true},
  {"holds", formula = {"p"}, nil_s = true, value = true},
  {"do", program = {{"?", {"not", {"q"}}}}, trace = "", failure = false},
  {"do", program = {{"?", {"q"}}}, trace = "", failure = true},
  {"do", program = {{"?", {{"p"}, {"e", {2, "b"}}}}}, trace = "", failure = false},
}
