-- Case: raw reads and ignored keys (SPEC §15 rules 1 and 2).
-- Why:
--  * Rule 1: programs, formulas, situations, sets, domain tables and values are read raw
--    (rawget, raw length, next): metatables are ignored. A program whose elements exist
--    only through __index is empty (succeeds at once); __len claiming 3 does not add
--    statements; a statement's args supplied by __index are absent (act with no args); a
--    formula's parts through __index are absent ({"and"} empty: true); an s whose actions
--    come through __index is S0; a D_act whose key comes through __index does not declare
--    the name (unknown); a Poss or an arity through __index is missing (bad declaration);
--    a value whose tuples come through __index is empty.
--  * Rule 1: env and opts are read with ordinary indexing: max_steps through __index counts.
--  * Rule 2: a list is its elements 1..n; other keys are ignored: the paper's
--    {["3"] = true} reads as the empty value; string keys on programs, statements,
--    formulas and situations change nothing.
require "golog"

D_fluents = Set{"p", "viaidx", "assoc"}
D_act = Set{"a", "act"}
D_proc = Set{}
p = {name = "p", arity = 0, initially = true}
viaidx = {name = "viaidx", arity = 1, initially = function()
  return setmetatable({}, {__index = {{1}}})
end}
assoc = {name = "assoc", arity = 1, initially = {["3"] = true, ["5"] = true}}
a = {name = "a", Poss = function() return true end}
act = {name = "act", Poss = function() return true end}

local function env_with(f)
  local E = {D_fluents = {}, D_act = {a = true}, D_proc = {}, a = {name = "a", Poss = function() return true end}}
  f(E)
  return E
end

return {
  {"do", program = setmetatable({}, {__index = function() return {"a"} end}), trace = "", failure = false},
  {"do", program = setmetatable({{"a"}}, {__len = function() return 3 end, __index = {[2] = {"a"}, [3] = {"a"}}}),
    trace = "a", failure = false},
  {"do", program = {setmetatable({"act"}, {__index = {[2] = {1}}})}, trace = "act", failure = false},
  {"holds", formula = setmetatable({"and"}, {__index = {[2] = false}}), value = true},
  {"do", program = {{"?", setmetatable({"or"}, {__index = {[2] = true}})}}, trace = "", failure = true},
  {"do", program = {{"a"}}, s = setmetatable({}, {__index = {{"a"}}}), trace = "a", failure = false},
  {"do", program = {{"hidden"}}, opts = {env = env_with(function(E)
    E.D_act = setmetatable({a = true}, {__index = {hidden = true}})
    E.hidden = {name = "hidden", Poss = function() return true end}
  end)}, error = {"hidden"}},
  {"do", program = {}, opts = {env = env_with(function(E)
    E.a = setmetatable({name = "a"}, {__index = {Poss = function() return true end}})
  end)}, error = {"D_act.a"}},
  {"do", program = {}, opts = {env = env_with(function(E)
    E.D_fluents = {f = true}
    E.f = setmetatable({name = "f", initially = true}, {__index = {arity = 0}})
  end)}, error = {"D_fluents.f"}},
  {"holds", formula = {"viaidx", {1}}, value = false},
  {"has_fval", atom = {"viaidx", {nil}}, value = false},
  {"do", program = {{"a"}, {"a"}}, opts = setmetatable({}, {__index = {max_steps = 1}}),
    error = {"max_steps (1) exhausted"}},
  {"holds", formula = {"some", {"X"}, {"assoc", {"X"}}}, value = false},
  {"has_fval", atom = {"assoc", {nil}}, value = false},
  {"do", program = {{"a", n = 1, note = "x"}, {"act", {1, tag = "t"}}, comment = "ignored"},
    trace = "a act(1)", failure = false},
  {"holds", formula = {"not", false, comment = "x"}, value = true},
  {"do", program = {{"?", {"p", {}, why = "x"}}}, trace = "", failure = false},
}
