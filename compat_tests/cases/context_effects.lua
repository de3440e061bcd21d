-- Case: effect axioms that read the situation `s` they are given (SPEC §4, §13.8, rule 23).
-- Why:
--  * §4: F.A(a1..an, prev, s) gets s, the situation in which A was performed (before it);
--    axioms may call holds and has_fval on it (rule 23, resolving in Do's env, rule 24).
--  * Light: toggle flips lit (S0 false). offs counts the toggles performed while lit was on
--    in s (turning it off). Three toggles: lit is on before the 2nd only, so offs = {{1}}
--    (had the axiom been handed the situation after the action it would be 2), lit is true.
--  * Carrying: move_to(l) moves the robot, and every object held in s moves with it;
--    pickup(o) requires the robot where o is; drop(o) requires holding o. pickup(box),
--    move_to(kitchen), drop(box), move_to(hall): the box ends in the kitchen, the ball,
--    never held, stays in the hall; the robot is in the hall.
--  * A program test on the context-dependent fluent, and a pi choosing what to carry: the
--    first object in the hall that can be taken to the kitchen and tested there is the box.
require "golog"

D_fluents = Set{"lit", "offs", "robot_at", "at_obj", "holding"}
D_act = Set{"toggle", "move_to", "pickup", "drop"}
D_proc = Set{}

lit = {name = "lit", arity = 0, initially = false}
function lit.toggle(prev, s) return not prev end
offs = {name = "offs", arity = 1, initially = {{0}}}
function offs.toggle(prev, s)
  if holds({"lit"}, s) then return {{prev[1][1] + 1}} end
  return prev
end

robot_at = {name = "robot_at", arity = 1, initially = {{"hall"}}}
function robot_at.move_to(l, prev, s) return {{l}} end
at_obj = {name = "at_obj", arity = 2, initially = {{"box", "hall"}, {"ball", "hall"}}}
function at_obj.move_to(l, prev, s)
  for _, t in ipairs(prev) do
    if has_fval({"holding", {t[1]}}, s) then t[2] = l end
  end
  return prev
end
holding = {name = "holding", arity = 1, initially = {}}
function holding.pickup(o, prev, s) prev[#prev + 1] = {o}; return prev end
function holding.drop(o, prev, s) return Retract({o}, prev) end

local yes = function() return true end
toggle = {name = "toggle", Poss = yes}
move_to = {name = "move_to", Poss = function(l, s) return not holds({"robot_at", {l}}, s) end}
pickup = {name = "pickup", Poss = function(o, s)
  local r = has_fval({"robot_at", {nil}}, s)[1][1]
  return has_fval({"at_obj", {o, r}}, s) and not has_fval({"holding", {o}}, s)
end}
drop = {name = "drop", Poss = function(o, s) return has_fval({"holding", {o}}, s) end}

local three = {{"toggle"}, {"toggle"}, {"toggle"}}
local carry = {{"pickup", {"box"}}, {"move_to", {"kitchen"}}, {"drop", {"box"}}, {"move_to", {"hall"}}}

return {
  {"has_fval", atom = {"offs", {nil}}, s = three, value = {{1}}},
  {"holds", formula = {"lit"}, s = three, value = true},
  {"do", program = {three, {"?", {"offs", {1}}}}, trace = "toggle toggle toggle", failure = false},
  {"do", program = {three, {"?", {"offs", {2}}}}, trace = "toggle toggle toggle", failure = true},
  {"do", program = carry, trace = "pickup(box) move_to(kitchen) drop(box) move_to(hall)", failure = false},
  {"has_fval", atom = {"at_obj", {nil, nil}}, s = carry, value = {{"box", "kitchen"}, {"ball", "hall"}}},
  {"has_fval", atom = {"robot_at", {nil}}, s = carry, value = {{"hall"}}},
  {"do", program = {carry, {"?", {"at_obj", {"box", "kitchen"}}}, {"?", {"not", {"holding", {"box"}}}}},
    trace = "pickup(box) move_to(kitchen) drop(box) move_to(hall)", failure = false},
  {"do", program = {{"pi", {"o"}, {{"?", {"at_obj", {"o", "hall"}}}, {"pickup", {"o"}}}},
    {"move_to", {"kitchen"}}, {"?", {"at_obj", {"box", "kitchen"}}}},
    trace = "pickup(box) move_to(kitchen)", failure = false},
  {"do", program = {{"pi", {"o"}, {{"?", {"at_obj", {"o", "hall"}}}, {"pickup", {"o"}}}},
    {"move_to", {"kitchen"}}, {"?", {"at_obj", {"ball", "kitchen"}}}},
    trace = "pickup(ball) move_to(kitchen)", failure = false},
}
