-- Case: opts.env (SPEC §2, §9, rules 1, 24).
-- Why:
--  * §2: names resolve in env (default _G); the three sets are read from env too. A domain
--    living only in a local table E (none of its names are globals) runs with {env = E};
--    the global domain, with the same action name "go" but a Poss that is false, gives a
--    different result without env.
--  * Rule 24: holds/has_fval called by axioms without opts resolve in the calling Do's env
--    (E's go.Poss calls has_fval on E's fluent "ready", which is not a global); called
--    directly, they use opts.env or else the global table.
--  * COMPATIBILITY item 18: an axiom run by Do with env H resolves its holds in H; run by a
--    top-level holds with {env = H} it resolves in the global table (eflag is unknown there:
--    an error naming it; Hg's axiom asks for the global gflag and works).
--  * Rule 1: env is read with ordinary indexing: setmetatable({}, {__index = _G}) behaves as
--    _G; an env whose own fields override some names and inherit the rest through __index
--    mixes the two.
require "golog"

-- the global domain
D_fluents = Set{"gflag"}
D_act = Set{"go"}
D_proc = Set{}
gflag = {name = "gflag", arity = 0, initially = true}
go = {name = "go", Poss = function(s) return false end}

-- a domain only in E
local E = {
  D_fluents = {ready = true},
  D_act = {go = true, stop = true},
  D_proc = {proc_run = true},
  ready = {name = "ready", arity = 1, initially = {{"yes"}}},
  go = {name = "go", Poss = function(s) return has_fval({"ready", {"yes"}}, s) end},
  stop = {name = "stop", Poss = function(s) return holds({"ready", {"yes"}}, s) end},
  proc_run = {name = "run", {}, {{"go"}, {"stop"}}},
}
E.ready.stop = function(prev, s) return {} end

local G = setmetatable({}, {__index = _G})
-- overrides go only: D_act etc. come from _G
local M = setmetatable({go = {name = "go", Poss = function(s) return holds({"gflag"}, s) end}}, {__index = _G})

-- COMPATIBILITY item 18: holds inside an axiom resolves in the env of the Do/solutions call
-- running it; an axiom run by a top-level holds with opts.env does not pass that env on.
local H = {
  D_fluents = {outer = true, eflag = true},
  D_act = {},
  eflag = {name = "eflag", arity = 0, initially = true},
  outer = {name = "outer", arity = 0, initially = function() return holds({"eflag"}) end},
}
local Hg = {
  D_fluents = {outer = true},
  D_act = {},
  outer = {name = "outer", arity = 0, initially = function() return holds({"gflag"}) end},
}

return {
  {"do", program = {{"?", {"outer"}}}, opts = {env = H}, trace = "", failure = false},
  {"holds", formula = {"outer"}, opts = {env = Hg}, value = true},
  {"holds", formula = {"outer"}, opts = {env = H}, error = {"eflag"}},
  {"do", program = {{"proc_run"}}, opts = {env = E}, trace = "go stop", failure = false},
  {"do", program = {{"proc_run"}, {"go"}}, opts = {env = E}, trace = "go stop", failure = true},
  {"do", program = {{"go"}}, trace = "", failure = true},
  {"do", program = {{"proc_run"}}, error = {"proc_run"}},
  {"do", program = {{"go"}}, opts = {env = G}, trace = "", failure = true},
  {"do", program = {{"go"}}, opts = {env = M}, trace = "go", failure = false},
  {"solutions", program = {{"#", {"go"}, {"proc_run"}}}, opts = {env = E}, count = 2, traces = {"go", "go stop"}},
  {"holds", formula = {"ready", {"yes"}}, opts = {env = E}, value = true},
  {"holds", formula = {"ready", {"yes"}}, s = {{"stop"}}, opts = {env = E}, value = false},
  {"has_fval", atom = {"ready", {nil}}, opts = {env = E}, value = {{"yes"}}},
  {"holds", formula = {"ready", {"yes"}}, error = {"ready"}},
  {"holds", formula = {"gflag"}, value = true},
  {"holds", formula = {"gflag"}, opts = {env = G}, value = true},
  {"lua", run = function(g)
    -- a direct has_fval inside an axiom of a Do with env E, without opts: resolves in E
    local seen
    local E2 = setmetatable({check = {name = "check", Poss = function(s)
      seen = has_fval({"ready", {nil}}, s)
      return true
    end}, D_act = {check = true, go = true, stop = true}}, {__index = E})
    local s2, failure = g.Do({{"check"}}, {}, {env = E2})
    return {failure, seen}
  end, value = {false, {{"yes"}}}},
}
