-- Case: the module table and the globals assigned by require (SPEC §1, §9, rule 31).
-- Why:
--  * §1: require "golog" returns a module with Do, solutions, holds, has_fval, Set, Retract,
--    Member (functions), version (a string) and backend ("native" or "reference").
--  * §1 / rule 31: require assigns the globals Do, holds, has_fval, Set, Retract, Member (the
--    module's functions) in the host's global table. (The driver also checks, before its own
--    first require, that existing globals are overwritten.)
--  * §9: solutions is a field of the module, not a global.
--  * A second require returns the same module table (package.loaded).
--  * The globals work the paper's way: Do(program, s) with a domain declared with Set.
local golog = require "golog"

D_fluents = Set{"p"}
D_act = Set{"a"}
p = {name = "p", arity = 0, initially = true}
a = {name = "a", Poss = function() return true end}

return {
  {"lua", run = function(g)
    local kinds = {}
    for _, k in ipairs({"Do", "solutions", "holds", "has_fval", "Set", "Retract", "Member"}) do
      kinds[k] = type(g[k])
    end
    return kinds
  end, value = {Do = "function", solutions = "function", holds = "function", has_fval = "function",
    Set = "function", Retract = "function", Member = "function"}},
  {"lua", run = function(g) return type(g.version) end, value = "string"},
  {"lua", run = function(g) return g.backend == "native" or g.backend == "reference" end, value = true},
  {"lua", run = function(g)
    return {Do == g.Do, holds == g.holds, has_fval == g.has_fval, Set == g.Set,
      Retract == g.Retract, Member == g.Member}
  end, value = {true, true, true, true, true, true}},
  {"lua", run = function(g) return rawget(_G, "solutions") == nil end, value = true},
  {"lua", run = function(g) return require("golog") == g and golog == g end, value = true},
  {"lua", run = function(g)
    local s2, failure = Do({{"?", {"p"}}, {"a"}}, {})
    return {#s2, s2[1][1], failure, holds({"p"}, s2)}
  end, value = {1, "a", false, true}},
}
