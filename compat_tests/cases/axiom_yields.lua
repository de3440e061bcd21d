-- Case: an axiom that yields (coroutine.yield) is an error naming the axiom, inside a
-- coroutine or not, and the search does not go on when the coroutine is resumed
-- (COMPATIBILITY item 25).
-- Why:
--  * Do, solutions, holds and has_fval return their results (SPEC §9, §10): nothing of a
--    search can be suspended. Native calls axioms from C, where Lua refuses a yield
--    ("attempt to yield across ... C-call boundary"); outside a coroutine Lua refuses it too
--    ("attempt to yield from outside a coroutine" on Lua 5.4). Either way it is an error
--    raised in the axiom, so item 14 prefixes it: "golog: open.Poss(): ...", "golog:
--    on.initially(): ...". The messages' wording is Lua's and differs by host, so only the
--    origin and "yield" are checked.
--  * Item 13/§11: after the error the state is usable, also inside the same coroutine; a
--    coroutine may call Do and yield between calls (the yield is not from an axiom).
--  * Rule 28: an iterator whose step raised gives nil afterwards.
--  * A yield inside a coroutine the axiom runs itself does not leave the axiom: it is the
--    axiom's own control flow, and holds called from that coroutine answers as from the axiom
--    (rule 24, §10).
require "golog"

D_fluents = Set{"lit"}
D_act = Set{"open", "flip", "calm", "inner"}
D_proc = Set{}

lit = {name = "lit", arity = 0, initially = false}
function lit.flip() if YIELD_IN == "flip" then coroutine.yield("from flip") end return true end
open = {name = "open", Poss = function()
  if YIELD_IN == "open" then coroutine.yield("from open") end
  return true
end}
flip = {name = "flip", Poss = function() return true end}
calm = {name = "calm", Poss = function(s) return holds({"lit"}, s) end}
-- An axiom may run a coroutine of its own, which yields to it and calls holds meanwhile.
inner = {name = "inner", Poss = function(s)
  local co = coroutine.wrap(function()
    coroutine.yield(holds({"lit"}, s))
    return "done"
  end)
  local lit_now, finished = co(), co()
  return lit_now == true and finished == "done"
end}


-- Runs f inside a coroutine with YIELD_IN set; gives what a pcall of the coroutine gave
-- (its error message, or "no error: " and what it returned or yielded).
local function in_coroutine(where, f)
  YIELD_IN = where
  local ok, r = pcall(coroutine.wrap(f))
  YIELD_IN = nil
  if ok then return "no error: " .. tostring(r) end
  return r
end
local function names(message, origin)
  return type(message) == "string" and message:find("golog: " .. origin, 1, true) ~= nil
    and message:find("yield", 1, true) ~= nil
end

return {
  -- Outside a coroutine (the driver's call).
  {"lua", run = function(g)
    YIELD_IN = "open"
    local ok, e = pcall(g.Do, {{"open"}}, {})
    YIELD_IN = nil
    return {ok, names(e, "open.Poss()")}
  end, value = {false, true}},
  -- Inside a coroutine: Poss, then an effect axiom reached by a test, then holds.
  {"lua", run = function(g)
    return names(in_coroutine("open", function() return #g.Do({{"open"}}, {}) end), "open.Poss()")
  end, value = true},
  {"lua", run = function(g)
    return names(in_coroutine("flip", function() return #g.Do({{"flip"}, {"calm"}}, {}) end),
      "lit.flip()")
  end, value = true},
  {"lua", run = function(g)
    return names(in_coroutine("flip", function() return g.holds({"lit"}, {{"flip"}}) end),
      "lit.flip()")
  end, value = true},
  -- An iterator's step: an error, then nil.
  {"lua", run = function(g)
    local it = g.solutions({{"#", {"open"}, {"flip"}}}, {})
    local message = in_coroutine("open", function() return it() end)
    return {names(message, "open.Poss()"), it() == nil}
  end, value = {true, true}},
  -- A coroutine that yields between Do calls is fine, and so is the state after the errors.
  {"lua", run = function(g)
    local co = coroutine.wrap(function()
      local s = g.Do({{"open"}}, {})
      coroutine.yield(#s)
      return #g.Do({{"flip"}, {"calm"}}, s)
    end)
    return {co(), co()}
  end, value = {1, 3}},
  {"do", program = {{"flip"}, {"calm"}}, trace = "flip calm", failure = false},
  -- A yield inside the axiom's own coroutine is the axiom's business: inner is possible
  -- after flip (lit holds), not before; the same from inside a coroutine.
  {"do", program = {{"flip"}, {"inner"}}, trace = "flip inner", failure = false},
  {"do", program = {{"inner"}}, trace = "", failure = true},
  {"lua", run = function(g)
    return in_coroutine(nil, function() return #g.Do({{"flip"}, {"inner"}}, {}) end)
  end, value = "no error: 2"},
}
