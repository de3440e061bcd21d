-- Case: errors raised inside axioms propagate with a prefix naming the axiom and its
-- arguments; Do/solutions inside an axiom are refused (SPEC §11, rule 23, COMPATIBILITY
-- items 13, 14).
-- Why:
--  * §11 / item 14: "golog: turnoff.Poss(3): <the axiom's message>", "golog: on.turnoff(3):
--    ...", "golog: on.initially(): ..."; arguments in trace notation (no arguments: "()",
--    several joined by ","); a non-string error value is converted with tostring (42 ->
--    "42", a table -> "table: ..."; the 42 is raised with level 0, since Lua 5.1 would turn
--    a number into a string with a position at level 1).
--  * The same from holds (outside Do) when it needs the failing initially.
--  * Rule 23: Do or solutions called inside an axiom raise "golog: Do called from inside an
--    axiom" at the call (so with the axiom's position prefix, as error(msg, 2) adds); so does
--    resuming inside an axiom an iterator made outside one. Caught inside the axiom with
--    pcall, the message is exactly that (after an optional "chunk:line: ").
--  * Uncaught, it propagates out of the axiom with the axiom's prefix.
--  * §11: after an error the Lua state is usable: the next Do works.
require "golog"

D_fluents = Set{"fx", "fi", "fi42", "fitab"}
D_act = Set{"boom", "boom0", "boom2", "hit", "usesfi", "nested_do", "nested_sol", "catcher", "resumer", "a"}
D_proc = Set{}

fx = {name = "fx", arity = 1, initially = {{1}}}
function fx.hit(x, prev, s) error("ouch") end
fi = {name = "fi", arity = 0, initially = function() error("init failed") end}
fi42 = {name = "fi42", arity = 0, initially = function() error(42, 0) end}
fitab = {name = "fitab", arity = 0, initially = function() error({}) end}

local yes = function() return true end
a = {name = "a", Poss = yes}
hit = {name = "hit", Poss = yes}
boom = {name = "boom", Poss = function(x, s) error("kaboom") end}
boom0 = {name = "boom0", Poss = function(s) error("kaboom0") end}
boom2 = {name = "boom2", Poss = function(x, y, s) error("kaboom2") end}
usesfi = {name = "usesfi", Poss = function(x, s) return holds({"fi"}, s) end}
nested_do = {name = "nested_do", Poss = function(s) Do({}, {}); return true end}
nested_sol = {name = "nested_sol", Poss = function(s) golog_module.solutions({}, {}); return true end}
catcher = {name = "catcher", Poss = function(s)
  local ok, e = pcall(Do, {}, {})
  caught_msg = e
  return true
end}
resumer = {name = "resumer", Poss = function(s)
  local ok, e = pcall(pending_iter, pending_state, nil)
  resumed_msg = e
  return true
end}
golog_module = require "golog"

local function exact_refusal(m)
  return type(m) == "string" and (m:find("^golog: Do called from inside an axiom$") ~= nil
    or m:find("^[^\n]*:%d+: golog: Do called from inside an axiom$") ~= nil)
end

return {
  {"do", program = {{"boom", {"3"}}}, error = {"golog: boom.Poss(3): ", "kaboom"}},
  {"do", program = {{"boom0"}}, error = {"golog: boom0.Poss(): ", "kaboom0"}},
  {"do", program = {{"boom2", {1, "x"}}}, error = {"golog: boom2.Poss(1,x): ", "kaboom2"}},
  {"do", program = {{"hit", {"3"}}, {"?", {"fx", {1}}}}, error = {"golog: fx.hit(3): ", "ouch"}},
  {"do", program = {{"?", {"fi"}}}, error = {"golog: fi.initially(): ", "init failed"}},
  {"holds", formula = {"fi"}, error = {"golog: fi.initially(): ", "init failed"}},
  {"holds", formula = {"fi42"}, error = {"golog: fi42.initially(): 42"}},
  {"holds", formula = {"fitab"}, error = {"golog: fitab.initially(): table"}},
  {"do", program = {{"usesfi", {7}}}, error = {"usesfi.Poss(7): ", "init failed"}},
  {"do", program = {{"a"}}, trace = "a", failure = false},
  {"do", program = {{"nested_do"}}, error = {"nested_do.Poss(): ", "Do called from inside an axiom"}},
  {"do", program = {{"nested_sol"}}, error = {"Do called from inside an axiom"}},
  {"do", program = {{"catcher"}}, trace = "catcher", failure = false},
  {"lua", run = function(g) return exact_refusal(caught_msg) end, value = true},
  {"lua", run = function(g)
    local f, st = g.solutions({{"a"}}, {})
    pending_iter, pending_state = f, st
    local s2, failure = g.Do({{"resumer"}}, {})
    return {failure, exact_refusal(resumed_msg)}
  end, value = {false, true}},
  {"do", program = {{"a"}, {"a"}}, trace = "a a", failure = false},
}
