-- Case: the situations Do and solutions return belong to the caller (SPEC §9).
-- Why:
--  * §9: s2 is a new table of new {name, {args}} entries. The situation tables handed to
--    axioms are valid during their call only, and a backend may reuse them; so whatever a
--    backend does with them, a caller that empties or rewrites a returned s2 cannot change
--    what the search does next, nor a later result.
--  * Here every Poss sees s (so the axioms are handed situation tables), and `golog.solutions`
--    yields a(x) b(y) for x, y in {1, 2, 3} in the order of the pi witnesses, where b's Poss
--    (reading x from s) wants y ~= x and not x = 1, y = 3: 5 executions. After each yield
--    the caller wipes the table and writes junk into it; the next executions are still the
--    expected ones, and a Do after that, whose s2 is then changed, does not change the next.
require "golog"

D_fluents = Set{"opt"}
D_act = Set{"a", "b"}
D_proc = Set{}

opt = {name = "opt", arity = 1, initially = {{1}, {2}, {3}}}
-- a(x) is possible when s is empty; b(y) when y differs from a's argument, which Poss reads
-- from s itself, and y is not 3 when x is 1.
a = {name = "a", Poss = function(x, s) return #s == 0 end}
b = {name = "b", Poss = function(y, s)
  local x = s[#s][2][1]
  return x ~= y and not (x == 1 and y == 3)
end}

local program = {{"pi", {"x"}, {{"?", {"opt", {"x"}}}, {"a", {"x"}},
  {"pi", {"y"}, {{"?", {"opt", {"y"}}}, {"b", {"y"}}}}}}}

local function trace(s)
  local out = {}
  for i, act in ipairs(s) do out[i] = act[1] .. "(" .. table.concat(act[2], ",") .. ")" end
  return table.concat(out, " ")
end

return {
  {"lua", run = function(g)
    local traces = {}
    for s2 in g.solutions(program, {}) do
      traces[#traces + 1] = trace(s2)
      for k in pairs(s2) do s2[k] = nil end
      s2[1] = {"b", {99}}
      s2.junk = true
    end
    local s2 = g.Do(program, {})
    traces[#traces + 1] = trace(s2)
    s2[1][2][1] = 42
    traces[#traces + 1] = trace(g.Do(program, {}))
    return traces
  end, value = {"a(1) b(2)", "a(2) b(1)", "a(2) b(3)", "a(3) b(1)", "a(3) b(2)",
                "a(1) b(2)", "a(1) b(2)"}},
}
