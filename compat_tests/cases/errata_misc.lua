-- Case: SPEC §13 errata 1, 5, 7, 10 and the observable parts of 11, on a small domain.
-- Why:
--  * §13.1 / §2 / rule 9: names are strings; the paper's unquoted Set{up} puts a table into
--    the set: a non-string key is a static error naming the set.
--  * §13.5: pi is supported and # takes any number of branches (3 here).
--  * §13.7: an unknown statement raises an error containing its name (no failure flag).
--  * §13.10: ?(c(x) or c(x)) succeeds once: 1 execution where Vanilla would give 2.
--  * §13.11: = does not unify ({"some", {"X"}, {"=", "X", 3}} binds nothing: a static error
--    naming X, rule 13); not needs bound variables (static error naming the variable);
--    has_fval returns false for "none"; all exists only in its implies form (a shape error,
--    rule 6); a while or star iteration that performs no action fails (no hang); on failure
--    Do returns the longest situation reached.
require "golog"

D_fluents = Set{"c"}
D_act = Set{"act"}
D_proc = Set{}
c = {name = "c", arity = 1, initially = {{"x"}, {"y"}}}
act = {name = "act", Poss = function(x, s) return x ~= "y" end}

local E_table_name = {D_act = {[act] = true}, act = act}

return {
  {"do", program = {}, opts = {env = E_table_name}, error = {"D_act"}},
  {"do", program = {{"#", {"act", {"y"}}, {"?", false}, {"pi", {"X"}, {{"?", {"c", {"X"}}}, {"act", {"X"}}}}}},
    trace = "act(x)", failure = false},
  {"do", program = {{"act", {1}}, {"frobnicate", {2}}}, error = {"frobnicate"}},
  {"solutions", program = {{"?", {"or", {"c", {"x"}}, {"c", {"x"}}}}, {"act", {1}}}, count = 1},
  {"holds", formula = {"some", {"Xeq"}, {"=", "Xeq", 3}}, error = {"Xeq"}},
  {"holds", formula = {"some", {"Xnot"}, {"not", {"c", {"Xnot"}}}}, error = {"Xnot"}},
  {"has_fval", atom = {"c", {"w"}}, value = false},
  {"has_fval", atom = {"c", {nil}}, s = {}, value = {{"x"}, {"y"}}},
  {"holds", formula = {"all", {"X"}, {"c", {"X"}}}, error = {}},
  {"do", program = {{"while", true, {"?", true}}}, trace = "", failure = true},
  {"do", program = {{"star", {"?", true}}, {"?", false}}, trace = "", failure = true},
  {"do", program = {{"act", {"x"}}, {"act", {"y"}}}, trace = "act(x)", failure = true},
}
