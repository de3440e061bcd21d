-- Case: the helpers Set, Retract and Member (SPEC §10, rule 30).
-- Why:
--  * Set{v1, ...} is {[v1] = true, ...}; it reads its argument as a list (rule 2: other keys
--    ignored).
--  * COMPATIBILITY item 20: Set elements may be any value but nil and NaN; NaN is an error.
--  * Retract(v, list) removes in place every element equal to v, keeping the order, and
--    returns list itself; nil or false gives a new empty table.
--  * Rule 30 equality: equal non-tables ("3" ~= 3, 3 == 3.0); tables of equal raw length
--    whose elements are pairwise == (so nested tables compare by identity); a non-table t
--    equals a one-element table holding t, either way round.
--  * Member returns exactly true or false, with the same equality.
--  * The global names are the module's functions (§1): Set{...} here is golog.Set.
require "golog"

D_fluents = Set{}
D_act = Set{}

return {
  {"lua", run = function(g) return g.Set{"a", "b"} end, value = {a = true, b = true}},
  {"lua", run = function(g) return g.Set{} end, value = {}},
  {"lua", run = function(g) return g.Set{"a", extra = "b"} end, value = {a = true}},
  {"lua", run = function(g) return g.Set{1, "1"} end, value = {[1] = true, ["1"] = true}},
  {"lua", run = function(g) return g.Set{true, 1.5} end, value = {[true] = true, [1.5] = true}},
  {"lua", run = function(g) return g.Set{0 / 0} end, error = {}},
  {"lua", run = function(g)
    local l = {1, 3, 2, 3}
    local r = g.Retract(3, l)
    return {r == l, l}
  end, value = {true, {1, 2}}},
  {"lua", run = function(g) return g.Retract(1, nil) end, value = {}},
  {"lua", run = function(g) return g.Retract(1, false) end, value = {}},
  {"lua", run = function(g) return g.Retract({"3"}, {{"3"}, {"5"}}) end, value = {{"5"}}},
  {"lua", run = function(g) return g.Retract("3", {{"3"}, {"5"}}) end, value = {{"5"}}},
  {"lua", run = function(g) return g.Retract({"3"}, {"3", "5"}) end, value = {"5"}},
  {"lua", run = function(g) return g.Retract({3}, {{3.0}}) end, value = {}},
  {"lua", run = function(g) return g.Retract({"3"}, {{3}}) end, value = {{3}}},
  {"lua", run = function(g) return g.Retract({1, 2}, {{1, 2}, {1}, {2, 1}, {1, 2, 3}, {1, 2}}) end,
    value = {{1}, {2, 1}, {1, 2, 3}}},
  {"lua", run = function(g) return g.Retract({{1}}, {{{1}}}) end, value = {{{1}}}},
  {"lua", run = function(g)
    local t = {1}
    return g.Retract({t}, {{t}, {t, t}})
  end, value = {{{1}, {1}}}},
  {"lua", run = function(g) return g.Retract("x", {"a", "x", "b", {"x"}, "x", "c"}) end, value = {"a", "b", "c"}},
  {"lua", run = function(g) return g.Retract(9, {1, 2}) end, value = {1, 2}},
  {"lua", run = function(g) return g.Member(3, {{3}}) end, value = true},
  {"lua", run = function(g) return g.Member(3, {1, 2}) end, value = false},
  {"lua", run = function(g) return g.Member({1}, {1}) end, value = true},
  {"lua", run = function(g) return g.Member("x", {}) end, value = false},
  {"lua", run = function(g) return g.Member("3", {3}) end, value = false},
  {"lua", run = function(g) return g.Member(1, {1.0}) end, value = true},
  {"lua", run = function(g) return g.Member({1, "a"}, {{1}, {1, "a"}}) end, value = true},
  {"lua", run = function(g) return g.Member({{}}, {{{}}}) end, value = false},
  {"lua", run = function(g) return Set == g.Set and Retract == g.Retract and Member == g.Member end, value = true},
}
