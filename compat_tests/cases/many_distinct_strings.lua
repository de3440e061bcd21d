-- Case: an execution whose actions carry 9 000 distinct strings.
-- Why:
--  * Native keeps Lua references to the strings and functions it hands to axioms; Lua 5.1
--    and LuaJIT let a C function hold only about 8 000 references, so native must not keep
--    one per distinct string (it keeps the first 1 024). The lowering of this program reads
--    more tables than the lowering cache records (it is not kept), and its Poss and effect
--    axioms see the situation table, which native moves along 9 000 actions.
--  * SPEC §15 rule 14: every string comes back as the very value given.
require "golog"

D_fluents = Set{"last"}
D_act = Set{"tick"}
D_proc = Set{}
last = {name = "last", arity = 1, initially = {}}
function last.tick(x, prev, s) return {{x}} end
tick = {name = "tick", Poss = function(x, s) return type(x) == "string" end}

local N = 9000
local program, names = {}, {}
for i = 1, N do
  names[i] = "tick(s" .. i .. ")"
  program[i] = {"tick", {"s" .. i}}
end
program[N + 1] = {"?", {"last", {"s" .. N}}}
local TRACE = table.concat(names, " ")

return {
  {"do", program = program, trace = TRACE, failure = false},
  {"lua", run = function(g)
    local s2 = g.Do(program, {})
    local distinct = {}
    for i = 1, #s2 do distinct[s2[i][2][1]] = true end
    local n = 0
    for _ in pairs(distinct) do n = n + 1 end
    return {#s2, n, s2[N][2][1]}
  end, value = {N, N, "s" .. N}},
}
