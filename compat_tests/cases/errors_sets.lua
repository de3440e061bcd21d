-- Case: the D_* sets themselves (SPEC §2, rule 9): bad values, non-string keys, a name in
-- two sets, keywords as names, a set that is not a table.
-- Why:
--  * Rule 9: a missing set is empty; otherwise every key is a string and every value exactly
--    true; anything else is a static error naming the set and the key ("zap", 42, a table
--    or function as tostring writes it).
--  * §2: a name may stand in one set only ("dup" in D_act and D_proc), must not be a
--    keyword of §8 or §7 (if, while, ?, some, and, =): errors containing the name.
--  * A set that is not a table is an error naming it.
require "golog"

-- A small valid domain, built afresh in an env table for each check, so that a check can
-- break one declaration without breaking the others (opts.env, §2 and §9).
local function yes() return true end
local table_key = {}
local function domain(modify)
  local E = {
    D_fluents = {p = true, f = true},
    D_act = {a = true, act = true},
    D_proc = {proc_ok = true},
    p = {name = "p", arity = 0, initially = true},
    f = {name = "f", arity = 1, initially = {{1}}},
    a = {name = "a", Poss = yes},
    act = {name = "act", Poss = yes},
    proc_ok = {name = "ok", {}, {{"a"}}},
  }
  if modify then modify(E) end
  return {env = E}
end

return {
  {"do", program = {{"a"}}, opts = domain(function(E) E.D_proc = nil end), trace = "a", failure = false},
  {"do", program = {}, opts = domain(function(E) E.D_act.zap = 1; E.zap = {Poss = yes} end), error = {"D_act", "zap"}},
  {"do", program = {}, opts = domain(function(E) E.D_act.zap = "yes"; E.zap = {Poss = yes} end), error = {"D_act", "zap"}},
  {"do", program = {}, opts = domain(function(E) E.D_fluents.zap = false end), error = {"D_fluents", "zap"}},
  {"do", program = {}, opts = domain(function(E) E.D_act[42] = true end), error = {"D_act", "42"}},
  {"do", program = {}, opts = domain(function(E) E.D_proc[1] = "proc_ok" end), error = {"D_proc"}},
  -- A table or function key is written as tostring writes it: its type and address.
  {"do", program = {}, opts = domain(function(E) E.D_act[table_key] = true end),
    error = {"D_act[" .. tostring(table_key) .. "]:"}},
  {"do", program = {}, opts = domain(function(E) E.D_fluents[yes] = true end),
    error = {"D_fluents[" .. tostring(yes) .. "]:"}},
  -- The later set's entry is named, with the kind the earlier set gave the name.
  {"do", program = {}, opts = domain(function(E) E.D_proc.dup = true; E.D_act.dup = true; E.dup = {Poss = yes} end),
    error = {"golog: D_proc.dup: 'dup' is declared twice (also an action)"}},
  {"do", program = {}, opts = domain(function(E) E.D_fluents.dup2 = true; E.D_act.dup2 = true
    E.dup2 = {arity = 0, initially = true, Poss = yes} end),
    error = {"golog: D_act.dup2: 'dup2' is declared twice (also a fluent)"}},
  {"do", program = {}, opts = domain(function(E) E.D_act["if"] = true; E["if"] = {Poss = yes} end), error = {"if"}},
  {"do", program = {}, opts = domain(function(E) E.D_proc["while"] = true; E["while"] = {{}, {}} end), error = {"while"}},
  {"do", program = {}, opts = domain(function(E) E.D_act["?"] = true; E["?"] = {Poss = yes} end), error = {"?"}},
  {"do", program = {}, opts = domain(function(E) E.D_fluents.some = true; E.some = {arity = 0, initially = true} end),
    error = {"some"}},
  {"do", program = {}, opts = domain(function(E) E.D_act["and"] = true; E["and"] = {Poss = yes} end), error = {"and"}},
  {"do", program = {}, opts = domain(function(E) E.D_fluents["="] = true; E["="] = {arity = 0, initially = true} end),
    error = {"="}},
  {"do", program = {}, opts = domain(function(E) E.D_act = "a" end), error = {"D_act"}},
  {"do", program = {}, opts = domain(function(E) E.D_fluents = true end), error = {"D_fluents"}},
}
