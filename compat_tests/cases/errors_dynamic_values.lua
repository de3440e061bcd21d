-- Case: fluent values of the wrong shape are dynamic errors, raised when met (SPEC §4,
-- §11, rules 20, 21, COMPATIBILITY item 6).
-- Why:
--  * Rule 21: for arity >= 1 a value is nil, false (both empty) or a list of k-tuples of
--    terms; for arity 0 true, false or nil. Anything else (a tuple of the wrong length, an
--    empty tuple, a table or NaN inside a tuple, a number, a string, true for arity 1, a
--    table or number for arity 0) is an error when the value is met, naming the fluent
--    (§11's "fluent on: value[2]" form; the message contains the fluent's name).
--  * Met in Do's test, in holds, in has_fval, and inside a Poss through has_fval (then the
--    error carries the Poss prefix too, but still names the fluent).
--  * Not met, not raised (rule 20): a bad fluent never queried; an effect axiom returning
--    a bad value for an action performed when the fluent is not queried afterwards.
--  * Good values: false and an initially returning nil are empty; duplicates are ignored in
--    value order (§4 ordered set).
require "golog"

D_fluents = Set{"bad_len", "bad_empty", "bad_tab", "bad_nan", "bad_num", "bad_str", "bad_true",
  "bad0_num", "bad0_tab", "bad0_str", "g", "empty_false", "empty_nil", "dups"}
D_act = Set{"break_it", "probe", "a"}
D_proc = Set{}

bad_len = {name = "bad_len", arity = 1, initially = {{1, 2}}}
bad_empty = {name = "bad_empty", arity = 1, initially = {{}}}
bad_tab = {name = "bad_tab", arity = 1, initially = function() return {{{}}} end}
bad_nan = {name = "bad_nan", arity = 1, initially = function() return {{0 / 0}} end}
bad_num = {name = "bad_num", arity = 1, initially = 5}
bad_str = {name = "bad_str", arity = 1, initially = "x"}
bad_true = {name = "bad_true", arity = 1, initially = true}
bad0_num = {name = "bad0_num", arity = 0, initially = 1}
bad0_tab = {name = "bad0_tab", arity = 0, initially = {}}
bad0_str = {name = "bad0_str", arity = 0, initially = "true"}
g = {name = "g", arity = 1, initially = {{1}}}
function g.break_it(prev, s) return {{1, 2}} end
empty_false = {name = "empty_false", arity = 1, initially = false}
empty_nil = {name = "empty_nil", arity = 1, initially = function() return nil end}
dups = {name = "dups", arity = 1, initially = {{1}, {2}, {1}, {3}, {2}}}

local yes = function() return true end
break_it = {name = "break_it", Poss = yes}
a = {name = "a", Poss = yes}
probe = {name = "probe", Poss = function(s) return has_fval({"bad_len", {nil}}, s) end}

return {
  {"do", program = {{"?", {"bad_len", {1}}}}, error = {"bad_len"}},
  {"holds", formula = {"bad_len", {1}}, error = {"bad_len"}},
  {"has_fval", atom = {"bad_len", {nil}}, error = {"bad_len"}},
  {"holds", formula = {"bad_empty", {1}}, error = {"bad_empty"}},
  {"holds", formula = {"bad_tab", {1}}, error = {"bad_tab"}},
  {"holds", formula = {"bad_nan", {1}}, error = {"bad_nan"}},
  {"holds", formula = {"bad_num", {1}}, error = {"bad_num"}},
  {"holds", formula = {"bad_str", {1}}, error = {"bad_str"}},
  {"holds", formula = {"bad_true", {1}}, error = {"bad_true"}},
  {"holds", formula = {"bad0_num"}, error = {"bad0_num"}},
  {"holds", formula = {"bad0_tab"}, error = {"bad0_tab"}},
  {"holds", formula = {"bad0_str"}, error = {"bad0_str"}},
  {"do", program = {{"probe"}}, error = {"bad_len"}},
  {"do", program = {{"a"}}, trace = "a", failure = false},
  {"do", program = {{"break_it"}}, trace = "break_it", failure = false},
  {"do", program = {{"?", {"g", {1}}}, {"break_it"}}, trace = "break_it", failure = false},
  {"do", program = {{"break_it"}, {"?", {"g", {1}}}}, error = {"g"}},
  {"holds", formula = {"g", {1}}, s = {{"break_it"}}, error = {"g"}},
  {"holds", formula = {"some", {"X"}, {"empty_false", {"X"}}}, value = false},
  {"has_fval", atom = {"empty_nil", {nil}}, value = false},
  {"has_fval", atom = {"dups", {nil}}, value = {{1}, {2}, {3}}},
  {"solutions", program = {{"pi", {"X"}, {{"?", {"dups", {"X"}}}, {"a"}}}}, count = 3},
}
