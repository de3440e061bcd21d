-- Case: regression found by the differential property tests (tests/differential.rs): a
-- tuple equal to one of the previous value, but of another number subtype, must come back
-- as the effect axiom gave it.
-- Why:
--  * SPEC §15 rule 14: every term that comes back (has_fval results included) is the very
--    value that was given, with its Lua 5.4 subtype. After a2, f2's value is exactly what
--    f2.a2 returned: {{"a", "a"}, {2.0, "a"}} (§4: the axiom returns the value after the
--    action). The tuple {2.0, "a"} equals the initial {2, "a"} (3 == 3.0, §3), but the value
--    holds the float 2.0, so has_fval returns 2.0, a float on Lua 5.3+ (the driver compares
--    number subtypes), not the integer 2 of the initial value. COMPATIBILITY.md item 21.
--  * The native backend once shared the unchanged-looking tuple with the parent value and
--    returned the integer 2.
--  * Before a2 the value is the initial one, so the integer 2 comes back there.
require "golog"

D_fluents = Set{"f2"}
D_act = Set{"a2"}
D_proc = Set{}

f2 = {name = "f2", arity = 2, initially = {{2, "a"}}}
function f2.a2(prev, s) return {{"a", "a"}, {2.0, "a"}} end
a2 = {name = "a2", Poss = function(s) return true end}

return {
  {"has_fval", atom = {"f2", {nil, nil}}, s = {{"a2", {}}}, value = {{"a", "a"}, {2.0, "a"}}},
  {"has_fval", atom = {"f2", {nil, "a"}}, s = {{"a2", {}}}, value = {{"a", "a"}, {2.0, "a"}}},
  {"has_fval", atom = {"f2", {nil, nil}}, s = {}, value = {{2, "a"}}},
  {"lua", run = function(golog)
    local v = golog.has_fval({"f2", {nil, "a"}}, {{"a2", {}}})
    return math.type and math.type(v[2][1]) or "float"
  end, value = "float"},
}
