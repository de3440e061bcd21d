-- Case: regression found by the differential property tests (tests/differential.rs): an
-- effect axiom run by a top-level holds/has_fval may ask has_fval about a fluent the outer
-- call never named.
-- Why:
--  * SPEC §15 rule 24: holds/has_fval without opts.env, outside any Do, resolve names in the
--    global table; they check the fluents their formula or atom names. The outer
--    holds({"f2"}, s) names only f2, but f2's effect axiom for a1 calls
--    has_fval({"f3", {}}, s): that inner call names f3, which D_fluents declares, so it is
--    answered (f3 holds initially) and the effect makes f2 true.
--  * The native backend once answered the inner call from the outer call's partly read
--    domain and raised "unknown fluent 'f3'" (COMPATIBILITY.md items 18 and 19).
--  * Without a1 in the situation, f2 keeps its initial value, false.
require "golog"

D_fluents = Set{"f2", "f3"}
D_act = Set{"a1"}
D_proc = Set{}

f2 = {name = "f2", arity = 0}
function f2.initially() return nil end
function f2.a1(prev, s) if has_fval({"f3", {}}, s) then return true end return prev end
f3 = {name = "f3", arity = 0, initially = true}
a1 = {name = "a1", Poss = function(s) return true end}

return {
  {"holds", formula = {"f2"}, s = {{"a1", {}}}, value = true},
  {"has_fval", atom = {"f2", {}}, s = {{"a1", {}}}, value = true},
  {"holds", formula = {"f2"}, s = {}, value = false},
  {"do", program = {{"a1"}, {"?", {"f2"}}}, trace = "a1", failure = false},
}
