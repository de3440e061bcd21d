-- Case: nested nondeterminism that needs deep backtracking (SPEC §9 search order).
-- Why:
--  * §9: depth-first, left to right. A choice made by the first action fails only 21
--    actions later (the final test needs pick(right)): the search returns to it and takes
--    the second branch; on failure the longest situation is the left one (both have 21
--    actions, left is reached first).
--  * Five binary choices with an action between them: the test accepts only bits 1 0 1 1 0;
--    the first (and only) execution sets exactly those; with a test that always holds the
--    32 executions come in binary counting order (0 before 1, the last choice varies first).
--  * Deep backtracking into a while witness after several iterations: remove items until
--    none, and require that the last removed is i1: the first permutation (in witness order)
--    ending with i1 is i2 i3 i4 i1.
require "golog"

D_fluents = Set{"picked", "bits", "item", "lastrm"}
D_act = Set{"pick", "step", "bit", "remove"}
D_proc = Set{}

picked = {name = "picked", arity = 1, initially = {}}
function picked.pick(x, prev) return {{x}} end
bits = {name = "bits", arity = 2, initially = {}}
function bits.bit(i, v, prev) prev[#prev + 1] = {i, v}; return prev end
item = {name = "item", arity = 1, initially = {{"i1"}, {"i2"}, {"i3"}, {"i4"}}}
function item.remove(x, prev) return Retract({x}, prev) end
lastrm = {name = "lastrm", arity = 1, initially = {}}
function lastrm.remove(x, prev) return {{x}} end
local yes = function() return true end
pick = {name = "pick", Poss = yes}
step = {name = "step", Poss = yes}
bit = {name = "bit", Poss = yes}
remove = {name = "remove", Poss = function(x, s) return has_fval({"item", {x}}, s) end}

local long = {{"#", {"pick", {"left"}}, {"pick", {"right"}}}}
for i = 1, 20 do long[#long + 1] = {"step"} end
local long_ok = {long, {"?", {"picked", {"right"}}}}
local long_fail = {long, {"?", false}}
local tail = string.rep(" step", 20)

local function bit_program(test)
  local p = {}
  for i = 1, 5 do
    p[#p + 1] = {"#", {"bit", {i, 0}}, {"bit", {i, 1}}}
    p[#p + 1] = {"step"}
  end
  p[#p + 1] = {"?", test}
  return p
end
local pattern = {1, 0, 1, 1, 0}
local want = {"and"}
for i = 1, 5 do want[#want + 1] = {"bits", {i, pattern[i]}} end
local function bits_trace(b)
  local parts = {}
  for i = 1, 5 do parts[#parts + 1] = "bit(" .. i .. "," .. b[i] .. ") step" end
  return table.concat(parts, " ")
end
local all32 = {}
for k = 0, 31 do
  local b = {}
  for i = 1, 5 do b[i] = math.floor(k / 2 ^ (5 - i)) % 2 end
  all32[#all32 + 1] = bits_trace(b)
end

local drain = {{"while", {"some", {"X"}, {"item", {"X"}}}, {"remove", {"X"}}}, {"?", {"lastrm", {"i1"}}}}

return {
  {"do", program = long_ok, trace = "pick(right)" .. tail, failure = false},
  {"do", program = long_fail, trace = "pick(left)" .. tail, failure = true},
  {"do", program = bit_program(want), trace = bits_trace(pattern), failure = false},
  {"solutions", program = bit_program(want), count = 1, traces = {bits_trace(pattern)}},
  {"solutions", program = bit_program(true), count = 32, traces = all32},
  {"do", program = drain, trace = "remove(i2) remove(i3) remove(i4) remove(i1)", failure = false},
  {"solutions", program = drain, count = 6},
}
