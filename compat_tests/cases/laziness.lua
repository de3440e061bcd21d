-- Case: lazy evaluation and the axiom calls it allows (SPEC §15 rules 16, 17, 20).
-- Why:
--  * Rule 16: and/or stop as soon as the result is known: (p or boom) holds and (q and boom)
--    fails without needing boom's value, whose initially raises; (boom or p) must evaluate
--    boom first and raises with the prefix "golog: boom.initially(): " (§11).
--  * Rule 20: only the calls the lazy semantics needs may have visible effects: an untried
--    # branch, an untaken if branch, a Poss of an action never attempted (behind ?false,
--    or in a second branch after the first succeeds), and effect axioms of a fluent never
--    queried are not called; their errors are not raised.
--  * The next witness is computed only on backtracking (rule 16): pi over (c(X) or boom1(X))
--    runs with X = x at once; solutions yields c's 2 witnesses and only then needs boom1,
--    whose initially raises (count 2, then the error).
--  * Counting calls: only zero counts are forced (§12 lets a backend call axioms any number
--    of times, but not unneeded ones with visible effects): the counting initially, Poss and
--    effect axiom below are never needed in any check of this file, so each count stays 0.
require "golog"

D_fluents = Set{"p", "q", "boom", "boom1", "c", "fb", "counted"}
D_act = Set{"a", "boomact", "hitb", "cz_act"}
D_proc = Set{}
calls = {init = 0, poss = 0, eff = 0}

p = {name = "p", arity = 0, initially = true}
q = {name = "q", arity = 0, initially = false}
boom = {name = "boom", arity = 0, initially = function() error("boom!") end}
boom1 = {name = "boom1", arity = 1, initially = function() error("boom1!") end}
c = {name = "c", arity = 1, initially = {{"x"}, {"y"}}}
fb = {name = "fb", arity = 0, initially = true}
function fb.hitb(prev, s) error("effect should not run") end
counted = {name = "counted", arity = 0, initially = function() calls.init = calls.init + 1; return true end}
function counted.a(prev, s) calls.eff = calls.eff + 1; return prev end

a = {name = "a", Poss = function() return true end}
boomact = {name = "boomact", Poss = function() error("Poss should not run") end}
hitb = {name = "hitb", Poss = function() return true end}
cz_act = {name = "cz_act", Poss = function() calls.poss = calls.poss + 1; return true end}

local lazy_pi = {"pi", {"X"}, {{"?", {"or", {"c", {"X"}}, {"boom1", {"X"}}}}, {"a"}}}

return {
  {"holds", formula = {"or", {"p"}, {"boom"}}, value = true},
  {"holds", formula = {"and", {"q"}, {"boom"}}, value = false},
  {"holds", formula = {"or", {"boom"}, {"p"}}, error = {"golog: boom.initially(): ", "boom!"}},
  {"do", program = {{"?", {"or", true, {"boom"}}}}, trace = "", failure = false},
  {"do", program = {{"#", {"a"}, {"?", {"boom"}}}}, trace = "a", failure = false},
  {"do", program = {{"if", {"q"}, {"?", {"boom"}}, {"a"}}}, trace = "a", failure = false},
  {"do", program = {{"#", {"a"}, {"boomact"}}}, trace = "a", failure = false},
  {"do", program = {{"?", false}, {"boomact"}}, trace = "", failure = true},
  {"do", program = {{"hitb"}}, trace = "hitb", failure = false},
  {"do", program = {{"?", {"fb"}}, {"hitb"}}, trace = "hitb", failure = false},
  {"do", program = {{"hitb"}, {"?", {"fb"}}}, error = {"golog: fb.hitb(): ", "effect should not run"}},
  {"do", program = {lazy_pi}, trace = "a", failure = false},
  {"solutions", program = {lazy_pi}, count = 2, error = {"boom1.initially(): ", "boom1!"}},
  {"do", program = {{"a"}, {"a"}, {"?", false}, {"cz_act"}}, trace = "a a", failure = true},
  {"do", program = {{"#", {"a"}, {"cz_act"}}, {"?", {"p"}}}, trace = "a", failure = false},
  {"lua", run = function(g) return calls end, value = {init = 0, poss = 0, eff = 0}},
}
