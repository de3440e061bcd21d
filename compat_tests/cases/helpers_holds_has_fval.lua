-- Case: holds and has_fval (SPEC §10, rule 24), also called inside axioms (rule 23).
-- Why:
--  * has_fval(atom, s): a nil argument is free. No free argument: true or false. Otherwise a
--    new list of the matching whole tuples, new tables, in value order, or false when none;
--    a missing atom[2] means all free; {F, {nil}} is the paper's form (§13.4). Arity 0:
--    {F} / {F, {}} give the boolean.
--  * Rule 24: a non-nil element beyond k is an error.
--  * The returned tuples are new tables, not those of the value given (lua check against the
--    initially table); two calls return distinct tables.
--  * holds(f, s) is true or false; nil and {} are S0; s counts (after del(1), e(1, a) no
--    longer holds); a free variable is an error naming it.
--  * Axioms may call holds and has_fval (rule 23): Poss of pick_e uses has_fval with a free
--    argument, the effect of del uses holds on s.
require "golog"

D_fluents = Set{"e", "p", "gone"}
D_act = Set{"del", "pick_e"}
D_proc = Set{}

local e_init = {{1, "a"}, {2, "b"}, {3, "a"}}
e = {name = "e", arity = 2, initially = e_init}
function e.del(x, prev, s)
  local out = {}
  for _, t in ipairs(prev) do if t[1] ~= x then out[#out + 1] = t end end
  return out
end
p = {name = "p", arity = 0, initially = true}
gone = {name = "gone", arity = 1, initially = {}}
function gone.del(x, prev, s)
  if holds({"e", {x, "a"}}, s) then prev[#prev + 1] = {x} end
  return prev
end
del = {name = "del", Poss = function(x, s) return true end}
pick_e = {name = "pick_e", Poss = function(y, s)
  local r = has_fval({"e", {nil, y}}, s)
  return r ~= false and #r == 2
end}

return {
  {"has_fval", atom = {"e", {nil, "a"}}, value = {{1, "a"}, {3, "a"}}},
  {"has_fval", atom = {"e", {nil, nil}}, value = {{1, "a"}, {2, "b"}, {3, "a"}}},
  {"has_fval", atom = {"e"}, value = {{1, "a"}, {2, "b"}, {3, "a"}}},
  {"has_fval", atom = {"e", {2, nil}}, value = {{2, "b"}}},
  {"has_fval", atom = {"e", {9, nil}}, value = false},
  {"has_fval", atom = {"e", {1, "a"}}, value = true},
  {"has_fval", atom = {"e", {1, "b"}}, value = false},
  {"has_fval", atom = {"p"}, value = true},
  {"has_fval", atom = {"p", {}}, value = true},
  {"has_fval", atom = {"e", {nil, "a"}}, s = {{"del", {1}}}, value = {{3, "a"}}},
  {"has_fval", atom = {"e", {1, "a", "x"}}, error = {}},
  {"lua", run = function(g)
    local r1 = g.has_fval({"e", {nil, nil}}, {})
    local r2 = g.has_fval({"e", {nil, nil}}, {})
    return {r1 ~= r2, r1[1] ~= r2[1], r1[1] ~= e_init[1], r1[3] ~= e_init[3], #e_init, e_init[1][1]}
  end, value = {true, true, true, true, 3, 1}},
  {"holds", formula = {"e", {1, "a"}}, nil_s = true, value = true},
  {"holds", formula = {"e", {1, "a"}}, s = {{"del", {1}}}, value = false},
  {"holds", formula = {"e", {2, "b"}}, s = {{"del", {1}}}, value = true},
  {"holds", formula = {"some", {"Zfree"}, {"not", {"e", {"Zfree", "a"}}}}, error = {"Zfree"}},
  {"do", program = {{"pick_e", {"a"}}}, trace = "pick_e(a)", failure = false},
  {"do", program = {{"pick_e", {"b"}}}, trace = "", failure = true},
  {"do", program = {{"del", {1}}, {"del", {2}}, {"?", {"gone", {1}}}, {"?", {"not", {"gone", {2}}}}},
    trace = "del(1) del(2)", failure = false},
  {"has_fval", atom = {"gone", {nil}}, s = {{"del", {3}}, {"del", {1}}, {"del", {2}}}, value = {{3}, {1}}},
  {"lua", run = function(g) return {g.holds({"p"}, {}), g.holds({"not", {"p"}}, nil)} end, value = {true, false}},
}
