-- Case: bad declarations (SPEC §2, §4, §5, §6, §11, rules 5, 8, 9, COMPATIBILITY items 3,
-- 4, 7, 10) are static errors naming the place (D_act.<name>, D_fluents.<name>, ...).
-- Why:
--  * §2: a name's table must exist: D_act.ghost, D_fluents.ghostf, D_proc.proc_ghost with no
--    table, or a non-table, are errors naming the set and name.
--  * §5: every action needs a Poss function (item 10: a callable table is not one).
--  * §4 / rule 5: arity is a number with an integer value >= 0 (1.0 counts as 1); rule 4:
--    at most 200. initially is required; false is a value (empty).
--  * Item 3: a fluent field named after an action of D_act must be a function (message
--    "effect axiom 'a' is not a function"); fields named after no action are ignored.
--  * Item 4: an action named name/arity/initially is "D_act.initially: reserved name". These
--    checks declare no fluents: otherwise every fluent's own `initially` field would also be a
--    non-function field named after an action (item 3), and item 11 checks D_fluents first.
--  * Rule 8 / item 7: P[1] a table of parameters (required), P[2] present, nothing at 3 or
--    beyond (P[4] with P[3] nil too); rule 7: parameters are distinct strings; name optional.
--  * §11: static errors are raised before the search, so Do of {} raises too.
--  * The unmodified base domain works (sanity check first).
require "golog"

-- A small valid domain, built afresh in an env table for each check, so that a check can
-- break one declaration without breaking the others (opts.env, §2 and §9).
local function yes() return true end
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

local callable = setmetatable({}, {__call = function() return true end})

return {
  {"do", program = {{"a"}, {"proc_ok"}, {"?", {"f", {1}}}}, opts = domain(), trace = "a a", failure = false},
  {"do", program = {}, opts = domain(function(E) E.D_act.ghost = true end), error = {"D_act.ghost"}},
  {"do", program = {}, opts = domain(function(E) E.D_fluents.ghostf = true end), error = {"D_fluents.ghostf"}},
  {"do", program = {}, opts = domain(function(E) E.D_proc.proc_ghost = true end), error = {"D_proc.proc_ghost"}},
  {"do", program = {}, opts = domain(function(E) E.a = "not a table" end), error = {"D_act.a"}},
  {"do", program = {}, opts = domain(function(E) E.f = 5 end), error = {"D_fluents.f"}},
  {"do", program = {}, opts = domain(function(E) E.proc_ok = true end), error = {"D_proc.proc_ok"}},
  {"do", program = {}, opts = domain(function(E) E.a.Poss = nil end), error = {"D_act.a"}},
  {"do", program = {{"act"}}, opts = domain(function(E) E.a.Poss = true end), error = {"D_act.a"}},
  {"do", program = {}, opts = domain(function(E) E.a.Poss = callable end), error = {"D_act.a"}},
  {"do", program = {}, opts = domain(function(E) E.f.arity = nil end), error = {"D_fluents.f"}},
  {"do", program = {}, opts = domain(function(E) E.f.arity = 1.5 end), error = {"D_fluents.f"}},
  {"do", program = {}, opts = domain(function(E) E.f.arity = -1 end), error = {"D_fluents.f"}},
  {"do", program = {}, opts = domain(function(E) E.f.arity = "1" end), error = {"D_fluents.f"}},
  {"do", program = {}, opts = domain(function(E) E.f.arity = 201; E.f.initially = {} end), error = {"D_fluents.f"}},
  {"do", program = {{"?", {"f", {1}}}}, opts = domain(function(E) E.f.arity = 1.0 end), trace = "", failure = false},
  {"do", program = {}, opts = domain(function(E) E.f.initially = nil end), error = {"D_fluents.f"}},
  {"do", program = {{"?", {"f", {1}}}}, opts = domain(function(E) E.f.initially = false end), trace = "", failure = true},
  {"do", program = {}, opts = domain(function(E) E.f.a = 5 end),
    error = {"D_fluents.f", "effect axiom 'a' is not a function"}},
  {"do", program = {{"a"}}, opts = domain(function(E) E.f.helper = 5; E.f.notes = {} end), trace = "a", failure = false},
  {"do", program = {}, opts = domain(function(E) E.D_fluents = {}; E.D_act.initially = true; E.initially = {Poss = yes} end),
    error = {"D_act.initially: reserved name"}},
  {"do", program = {}, opts = domain(function(E) E.D_fluents = {}; E.D_act.arity = true; E.arity = {Poss = yes} end), error = {"D_act.arity"}},
  {"do", program = {}, opts = domain(function(E) E.D_fluents = {}; E.D_act.name = true; E.name = {Poss = yes} end), error = {"D_act.name"}},
  {"do", program = {}, opts = domain(function(E) E.proc_ok = {name = "ok"}; E.proc_ok[2] = {{"a"}} end), error = {"D_proc.proc_ok"}},
  {"do", program = {}, opts = domain(function(E) E.proc_ok = {"X", {{"a"}}} end), error = {"D_proc.proc_ok"}},
  {"do", program = {}, opts = domain(function(E) E.proc_ok = {{}} end), error = {"D_proc.proc_ok"}},
  {"do", program = {}, opts = domain(function(E) E.proc_ok = {{}, {{"a"}}, {{"a"}}} end), error = {"D_proc.proc_ok"}},
  {"do", program = {}, opts = domain(function(E) E.proc_ok = {{}, {{"a"}}}; E.proc_ok[4] = {"a"} end), error = {"D_proc.proc_ok"}},
  {"do", program = {}, opts = domain(function(E) E.proc_ok = {{"X", "X"}, {{"a"}}} end), error = {"D_proc.proc_ok"}},
  {"do", program = {}, opts = domain(function(E) E.proc_ok = {{1}, {{"a"}}} end), error = {"D_proc.proc_ok"}},
  {"do", program = {{"proc_ok"}}, opts = domain(function(E) E.proc_ok = {{}, {"a"}} end), trace = "a", failure = false},
  {"do", program = {{"proc_ok", {7}}}, opts = domain(function(E) E.proc_ok = {{"X"}, {{"act", {"X"}}}} end),
    trace = "act(7)", failure = false},
}
