-- Case: the `s` argument and the returned s2 (SPEC §9, rule 11).
-- Why:
--  * §9: s is nil or {} for S0, else a list of actions already performed; they count for
--    fluent values (seen(7) holds after s = {act(7)}) and their Poss is not checked again
--    (never is in s, though never.Poss is false).
--  * §9 Success: s2 holds s's actions followed by those performed, every one a new
--    {name, {args}} table, none shared with s (lua checks on s2 ~= s, s2[1] ~= s[1],
--    s2[1][2] ~= s[1][2]); Do({}, s) returns a new table equal to s.
--  * Rule 11: an element {name} is read as no arguments and s2 writes {name, {}}.
--  * Extra keys in s and its actions are ignored (rule 2).
--  * Neither s nor its tables are modified (the driver's input check).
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

return {
  {"do", program = {{"?", {"seen", {7}}}}, s = {{"act", {7}}}, trace = "act(7)", failure = false},
  {"do", program = {{"act", {1}}}, s = {{"never"}}, trace = "never act(1)", failure = false},
  {"do", program = {}, s = {{"open"}}, failure = false, situation = {{"open", {}}}},
  {"do", program = {{"open"}}, s = {{"open"}, {"act", {"a", 2}}}, failure = false,
    situation = {{"open", {}}, {"act", {"a", 2}}, {"open", {}}}},
  {"do", program = {{"open"}}, nil_s = true, trace = "open", failure = false},
  {"do", program = {{"open"}}, s = {{"act", {3}, note = "ignored"}, tag = "ignored"}, trace = "act(3) open", failure = false},
  {"lua", run = function(g)
    local s = {{"act", {1}}, {"open", {}}}
    local s2, failure = g.Do({}, s)
    return {failure, s2 ~= s, s2[1] ~= s[1], s2[1][2] ~= s[1][2], s2[2] ~= s[2], s2[2][2] ~= s[2][2], #s2}
  end, value = {false, true, true, true, true, true, 2}},
  {"lua", run = function(g)
    local s = {{"act", {1}}}
    local s2, failure = g.Do({{"act", {2}}}, s)
    return {failure, s2 ~= s, s2[1] ~= s[1], s2[1][2] ~= s[1][2], #s, #s[1][2]}
  end, value = {false, true, true, true, 1, 1}},
  {"lua", run = function(g)
    local s2 = g.Do({{"open"}}, nil)
    local s3 = g.Do({{"open"}}, {})
    return {#s2, s2[1][1], #s2[1][2], #s3}
  end, value = {1, "open", 0, 1}},
}
