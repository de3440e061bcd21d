-- Case: every axiom receives every argument it can see, however it is declared.
-- Why:
--  * SPEC §4, §5: Poss is called as A.Poss(a1..an, s), effect axioms as F.A(a1..an, prev, s).
--  * Native does not build prev or the situation table for an axiom declared without
--    parameters for them (it cannot observe them; debug.getinfo tells, where the host has
--    it). This case has axioms that do see them: a vararg Poss and effect, and functions
--    that name all their parameters, next to ones that name fewer. Each records the shape
--    of what it got; every call of an axiom gets the same shape, on both backends.
require "golog"

D_fluents = Set{"f", "g"}
D_act = Set{"a", "b"}
D_proc = Set{}
f = {name = "f", arity = 1, initially = {{0}}}
g = {name = "g", arity = 0, initially = false}
seen = {}
local function note(name, text) seen[name] = text end
-- vararg: sees x, prev and s
function f.a(...)
  note("f.a", select("#", ...) .. " " .. type(select(2, ...)) .. " " .. #select(3, ...))
  return {{select("#", ...)}}
end
-- declared without prev and s
function g.a(x) note("g.a", tostring(x)); return true end
-- declared with prev and s
function f.b(prev, s) note("f.b", #prev .. " " .. #s .. " " .. s[1][1]); return prev end
a = {name = "a", Poss = function(...) note("a.Poss", select("#", ...) .. " " .. #select(2, ...)); return true end}
b = {name = "b", Poss = function(s) note("b.Poss", #s .. " " .. s[1][1]); return holds({"g"}, s) end}

local function shapes()
  local names = {}
  for name in pairs(seen) do names[#names + 1] = name end
  table.sort(names)
  local parts = {}
  for i, name in ipairs(names) do parts[i] = name .. "=" .. seen[name] end
  return table.concat(parts, "; ")
end

return {
  {"do", program = {{"a", {7}}, {"b"}, {"?", {"f", {3}}}}, trace = "a(7) b", failure = false},
  {"lua", run = function(g)
    seen = {}
    g.Do({{"a", {7}}, {"b"}, {"?", {"f", {3}}}, {"?", {"f", {1}}}}, {})
    return shapes()
  end, value = "a.Poss=2 0; b.Poss=1 a; f.a=3 table 0; f.b=1 1 a; g.a=7"},
}
