-- Case: static size limits (SPEC §15 rule 4, COMPATIBILITY items 1 and 2) and cycles
-- (§11, rule 3).
-- Why:
--  * Item 1: the program (and a procedure body, the formula of holds) is at depth 1, each
--    table inside at depth + 1. nest(n) below puts the innermost statement {"?", true} at
--    depth n: 200 is legal, 201 raises "tables nest more than 200 deep" with a path that
--    starts program[1][1]. For holds, n nested nots around true: 200 legal (an even number
--    of nots: true), 201 raises; an atom's argument list counts as a level too: 198 nots
--    around {"f", {1}} put its arguments at depth 200 (legal), 199 nots at 201 (error).
--    A procedure body nested 201 deep raises too (static, §11, even unreached).
--  * Item 2 / rule 4: at most 200 arguments per action, call or atom, parameter list or
--    variable list, and per action of s: 200 legal, 201 an error. Arity at most 200.
--  * A table that contains itself is a cycle: a static error, never a hang (§11), in a
--    program, a formula, a procedure body.
require "golog"

D_fluents = Set{"p", "f", "e", "c", "flu_only"}
D_act = Set{"a", "act"}
D_proc = Set{"proc_one", "proc_two"}
p = {name = "p", arity = 0, initially = true}
f = {name = "f", arity = 1, initially = {{1}}}
e = {name = "e", arity = 2, initially = {{1, "a"}}}
c = {name = "c", arity = 1, initially = {{"x"}, {"y"}}}
flu_only = {name = "flu_only", arity = 0, initially = false}
a = {name = "a", Poss = function() return true end}
act = {name = "act", Poss = function() return true end}
proc_one = {name = "one", {"X"}, {{"act", {"X"}}}}
proc_two = {name = "two", {"X", "Y"}, {{"act", {"X", "Y"}}}}

D_fluents.wide = true
wide = {name = "wide", arity = 200, initially = function()
  local t = {}
  for i = 1, 200 do t[i] = i end
  return {t}
end}

local function nest(n)
  local t = {"?", true}
  for i = 2, n do t = {t} end
  return t
end
local function nots(n, inner)
  local t = inner
  for i = 1, n do t = {"not", t} end
  return t
end
local function list(n, prefix)
  local t = {}
  for i = 1, n do t[i] = prefix and (prefix .. i) or i end
  return t
end

local cyc_prog = {{"?", true}}
cyc_prog[2] = cyc_prog
local cyc_f = {"and", true}
cyc_f[3] = cyc_f
local cyc_stmt = {"#", {"a"}}
cyc_stmt[3] = cyc_stmt

local deep_body = {name = "deep", {}, nest(201)}
local E_deep = setmetatable({D_proc = {proc_deep = true}, proc_deep = deep_body}, {__index = _G})
local E_params = setmetatable({D_proc = {proc_wide = true},
  proc_wide = {name = "wide", list(201, "P"), {{"a"}}}}, {__index = _G})
local E_params200 = setmetatable({D_proc = {proc_wide = true},
  proc_wide = {name = "wide", list(200, "P"), {{"act", {"P200"}}}}}, {__index = _G})
local E_arity201 = setmetatable({D_fluents = {f = true},
  f = {name = "f", arity = 201, initially = {}}}, {__index = _G})

local args200 = list(200)

return {
  {"do", program = nest(200), trace = "", failure = false},
  {"do", program = nest(201), error = {"program[1][1]", "tables nest more than 200 deep"}},
  {"holds", formula = nots(200, true), value = true},
  {"holds", formula = nots(201, true), error = {"tables nest more than 200 deep"}},
  {"holds", formula = nots(198, {"f", {1}}), value = true},
  {"holds", formula = nots(199, {"f", {1}}), error = {"tables nest more than 200 deep"}},
  {"do", program = {}, opts = {env = E_deep}, error = {"tables nest more than 200 deep"}},
  {"do", program = {{"act", args200}}, failure = false, situation = {{"act", list(200)}}},
  {"do", program = {{"act", list(201)}}, error = {"program[1]"}},
  {"do", program = {}, s = {{"act", list(201)}}, error = {}},
  {"do", program = {}, s = {{"act", list(200)}}, failure = false, situation = {{"act", list(200)}}},
  {"holds", formula = {"wide", list(200)}, value = true},
  {"holds", formula = {"some", list(200, "V"), {"wide", list(200, "V")}}, value = true},
  {"holds", formula = {"some", list(201, "V"), {"wide", list(200, "V")}}, error = {}},
  {"do", program = {}, opts = {env = E_params}, error = {"D_proc.proc_wide"}},
  {"do", program = {{"proc_wide", list(200)}}, opts = {env = E_params200}, trace = "act(200)", failure = false},
  {"do", program = {{"proc_wide", list(201)}}, opts = {env = E_params200}, error = {"program[1]"}},
  {"do", program = {}, opts = {env = E_arity201}, error = {"D_fluents.f"}},
  {"do", program = cyc_prog, error = {}},
  {"do", program = {{"?", cyc_f}}, error = {}},
  {"holds", formula = cyc_f, error = {}},
  {"do", program = {cyc_stmt}, error = {}},
}
