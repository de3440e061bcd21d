-- Case: SPEC §9's failure result in several shapes.
-- Why:
--  * §9 Failure: s2 is the longest situation the search reached, the first reached among
--    equally long ones, s itself when no action was performed; failure is true.
--  * Longest: branches reach [1], [2, 3], [4]: act(2) act(3), though reached before act(4).
--  * First among equally long: [1, 2] before [3, 4].
--  * An attempted action whose Poss fails is not reached: act(1) then never gives act(1).
--  * Nothing performed: the empty trace; with a given s, s itself (its actions only).
--  * s2 includes the given s's actions before those performed, on failure and on success.
--  * The longest may come from a branch abandoned long before the search ended:
--    {# (act1 act2 act3 ?false) act4}; ?false  -> act(1) act(2) act(3).
--  * §9: failure tables are built "as on success": new tables (checked in the lua checks).
require "golog"

D_fluents = Set{"seen"}
D_act = Set{"act", "open", "never"}
D_proc = Set{}
-- seen: the arguments of act performed so far.
seen = {name = "seen", arity = 1, initially = {}}
function seen.act(x, prev, s) prev[#prev + 1] = {x}; return prev end
act = {name = "act", Poss = function(x, s) return true end}
open = {name = "open", Poss = function(s) return true end}
never = {name = "never", Poss = function(s) return false end}

local function A(x) return {"act", {x}} end

return {
  {"do", program = {{"#", {A(1), {"?", false}}, {A(2), A(3), {"?", false}}, {A(4)}}, {"?", false}},
    trace = "act(2) act(3)", failure = true},
  {"do", program = {{"#", {A(1), A(2)}, {A(3), A(4)}}, {"?", false}}, trace = "act(1) act(2)", failure = true},
  {"do", program = {A(1), {"never"}}, trace = "act(1)", failure = true},
  {"do", program = {{"never"}}, trace = "", failure = true},
  {"do", program = {{"?", false}}, s = {A(9)}, trace = "act(9)", failure = true},
  {"do", program = {{"never"}}, s = {A(8), {"open"}}, failure = true, situation = {{"act", {8}}, {"open", {}}}},
  {"do", program = {A(1), {"?", false}}, s = {A(0)}, trace = "act(0) act(1)", failure = true},
  {"do", program = {A(1)}, s = {A(0)}, trace = "act(0) act(1)", failure = false},
  {"do", program = {{"#", {A(1), A(2), A(3), {"?", false}}, A(4)}, {"?", false}},
    trace = "act(1) act(2) act(3)", failure = true},
  {"do", program = {{"#", A(1), A(2)}, {"#", A(3), A(4)}, {"?", {"seen", {5}}}},
    trace = "act(1) act(3)", failure = true},
  {"lua", run = function(g)
    local s = {{"act", {1}}}
    local s2, failure = g.Do({{"?", false}}, s)
    return {failure, s2 ~= s, s2[1] ~= s[1], s2[1][2] ~= s[1][2], #s2, s2[1][1], s2[1][2][1]}
  end, value = {true, true, true, true, 1, "act", 1}},
  {"lua", run = function(g)
    local s = {{"act", {1}}}
    local s2, failure = g.Do({{"act", {2}}, {"never"}}, s)
    return {failure, s2 ~= s, s2[1] ~= s[1], s2[1][2] ~= s[1][2], #s2}
  end, value = {true, true, true, true, 2}},
}
