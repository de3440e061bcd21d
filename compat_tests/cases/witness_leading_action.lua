-- Case: backtracking into a witness whose statement starts with a primitive action
-- (`pi X. ?c(X); go(X); ...`, an `if`/`while` on a `some` condition): each witness in turn
-- reaches the action, `Poss` is asked once per reach, in witness order, and the rest runs
-- only after the witness whose action is possible.
-- Why:
--  * §8 pi, §15 rules 16-19: the witnesses of c(X) are x, y, z, w (the value's order);
--    go's Poss holds for z only. The first execution asks go's Poss for x, y, z (w is never
--    reached) and then runs mark(z): trace "go(z) mark(z)". All executions: one (z), after
--    asking for x, y, z, w.
--  * Rule 25: that first execution reaches go three times and mark once, 4 reaches:
--    max_steps = 4 succeeds, 3 raises at mark's reach, 2 at go's third reach (before its
--    Poss is asked: Poss sees x and y only).
--  * §11, item 14: an error in a later witness's Poss is raised, named with that witness's
--    arguments (boom.Poss(y)), after the earlier witnesses' Poss calls (x).
--  * §8 if on a `some` condition: the then-branch runs in the condition's witnesses, and the
--    search backtracks into them: the first witness whose go is possible is z.
--  * §8 while on a `some` condition (the elevator's form): serve(X) removes X from todo and
--    is possible for y and z only, so x stays and the loop can never end: no execution.
--    The search serves y then z (x is asked each time), then z then y, and fails. The
--    longest situation, the first reached among the equally long ones (§9), is
--    serve(y) serve(z); Poss is asked, in order, for x y x z x z x y x.
require "golog"

D_fluents = Set{"c", "todo"}
D_act = Set{"go", "mark", "boom", "serve"}
D_proc = Set{}

c = {name = "c", arity = 1, initially = {{"x"}, {"y"}, {"z"}, {"w"}}}
todo = {name = "todo", arity = 1, initially = {{"x"}, {"y"}, {"z"}}}
function todo.serve(x, prev) return Retract({x}, prev) end

-- Each Poss asked is noted here, by its argument (reset by each check that reads it).
local asked = {}
local function note(x) asked[#asked + 1] = x end

go = {name = "go", Poss = function(x, s) note(x); return x == "z" end}
mark = {name = "mark", Poss = function(x, s) return true end}
boom = {name = "boom", Poss = function(x, s)
  note(x)
  if x == "y" then error("no y here") end
  return false
end}
serve = {name = "serve", Poss = function(x, s) note(x); return x ~= "x" end}

local pick = {"pi", {"X"}, {{"?", {"c", {"X"}}}, {"go", {"X"}}, {"mark", {"X"}}}}

local function trace(s)
  local parts = {}
  for i, a in ipairs(s) do
    parts[i] = #a[2] == 0 and a[1] or (a[1] .. "(" .. table.concat(a[2], ",") .. ")")
  end
  return table.concat(parts, " ")
end

-- Runs `call` with the notes reset; the notes it left, in order.
local function asked_by(call)
  asked = {}
  call()
  return table.concat(asked, " ")
end

local loop = {{"while", {"some", {"X"}, {"todo", {"X"}}}, {{"serve", {"X"}}}}}

return {
  {"do", program = {pick}, trace = "go(z) mark(z)", failure = false},
  {"lua", desc = "go's Poss asked for x, y, z in order",
    run = function(golog)
      return asked_by(function() golog.Do({pick}, {}) end)
    end, value = "x y z"},
  {"solutions", program = {pick}, count = 1, traces = {"go(z) mark(z)"}},
  {"lua", desc = "every execution: go's Poss asked for every witness",
    run = function(golog)
      return asked_by(function() for _ in golog.solutions({pick}, {}) do end end)
    end, value = "x y z w"},
  {"do", program = {pick}, opts = {max_steps = 4}, trace = "go(z) mark(z)", failure = false},
  {"do", program = {pick}, opts = {max_steps = 3}, error = {"max_steps (3) exhausted"}},
  {"lua", desc = "max_steps = 2: raised at go's third reach, before its Poss",
    run = function(golog)
      return asked_by(function() pcall(golog.Do, {pick}, {}, {max_steps = 2}) end)
    end, value = "x y"},
  {"do", program = {{"pi", {"X"}, {{"?", {"c", {"X"}}}, {"boom", {"X"}}}}},
    error = {"boom.Poss(y)", "no y here"}},
  {"lua", desc = "boom's Poss asked for x, then y, which raises",
    run = function(golog)
      return asked_by(function()
        pcall(golog.Do, {{"pi", {"X"}, {{"?", {"c", {"X"}}}, {"boom", {"X"}}}}}, {})
      end)
    end, value = "x y"},
  {"do", program = {{"if", {"some", {"X"}, {"c", {"X"}}}, {{"go", {"X"}}, {"mark", {"X"}}},
    {"mark", {"none"}}}}, trace = "go(z) mark(z)", failure = false},
  {"do", program = loop, trace = "serve(y) serve(z)", failure = true},
  {"lua", desc = "the while loop's serve Poss calls, in order",
    run = function(golog)
      local s, failure
      local order = asked_by(function() s, failure = golog.Do(loop, {}) end)
      return {order, trace(s), failure}
    end, value = {"x y x z x z x y x", "serve(y) serve(z)", true}},
}
