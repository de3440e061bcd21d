-- Case: many witnesses backtracked into before one whose leading action is possible (a
-- native backend may ask `Poss` for several witnesses in one call into Lua): every witness
-- in turn is reached and asked once, in witness order, with its own arguments and the same
-- situation, and nothing past the possible one is asked.
-- Why:
--  * §8 pi, §15 rules 16-19: the witnesses of n(X) are 1..40 (the value's order); go's
--    Poss holds for 37 only. The first execution asks go's Poss for 1..37 and then runs
--    mark(37): trace "go(37) mark(37)". All executions: one, after asking for 1..40.
--  * Rule 25: that execution reaches go 37 times and mark once: max_steps = 38 succeeds,
--    37 raises at mark's reach (after all 37 Poss calls), and k < 37 raises at go's
--    (k + 1)-th reach, before its Poss: Poss was asked for 1..k exactly.
--  * §11, item 14: an error in a later witness's Poss (boom raises at 20) is raised named
--    with that witness's argument, after the Poss calls of 1..19 and its own.
--  * An action of 0, 2, 3 or 4 arguments, string arguments, Poss results that are truthy
--    but not true (0) or falsy but not false (nil): the same rule, one call per witness.
--  * `s` as Poss sees it: the actions performed before the pi (pre pre), the same table
--    contents for every witness.
--  * §11, item 14: an error that Poss raises at level 2 (`error(msg, 2)`: its caller's
--    position) carries no position of the backend's own code; the reference calls Poss
--    through pcall, which has none.
--  * A Poss that asks has_fval about the fluent being enumerated, in another situation
--    (S0, before dec removed 1): the enumeration at the current situation goes on with the
--    value there (2..40), not S0's.
require "golog"

D_fluents = Set{"n", "p", "q", "w", "m"}
D_act = Set{"go", "mark", "boom", "none", "two", "three", "four", "word", "odd", "pre",
  "seen", "dec", "peek", "far"}
D_proc = Set{}

local N = 40
n = {name = "n", arity = 1, initially = {}}
for i = 1, N do n.initially[i] = {i} end
-- p(X, Y): (i, 41 - i); q(X, Y, Z): (i, i + 1, i + 2); w(X): "a".."z".
p = {name = "p", arity = 2, initially = {}}
q = {name = "q", arity = 3, initially = {}}
for i = 1, N do p.initially[i] = {i, N + 1 - i}; q.initially[i] = {i, i + 1, i + 2} end
w = {name = "w", arity = 1, initially = {}}
for i = 1, 26 do w.initially[i] = {string.char(96 + i)} end
-- m: 1..40, and dec removes 1 from it.
m = {name = "m", arity = 1, initially = {}}
for i = 1, N do m.initially[i] = {i} end
function m.dec(prev) return Retract({1}, prev) end

-- Each Poss asked is noted here (reset by each check that reads it).
local asked = {}
local function note(x) asked[#asked + 1] = tostring(x) end

go = {name = "go", Poss = function(x, s) note(x); return x == 37 end}
mark = {name = "mark", Poss = function(x, s) return true end}
boom = {name = "boom", Poss = function(x, s)
  note(x)
  if x == 20 then error("no 20 here") end
  return false
end}
local calls = 0
none = {name = "none", Poss = function(s) calls = calls + 1; note(calls); return calls == 7 end}
two = {name = "two", Poss = function(x, y, s) note(x .. ":" .. y); return y == 12 end}
three = {name = "three", Poss = function(x, y, z, s)
  note(x .. ":" .. y .. ":" .. z); return z == 30
end}
four = {name = "four", Poss = function(a, b, c, d, s)
  note(a .. ":" .. d); return a == 25
end}
word = {name = "word", Poss = function(x, s) note(x); return x == "t" end}
odd = {name = "odd", Poss = function(x, s)
  note(x)
  if x == 9 then return 0 end
  return nil
end}
pre = {name = "pre", Poss = function(s) return true end}
seen = {name = "seen", Poss = function(x, s)
  note(#s .. "/" .. s[1][1] .. "/" .. s[2][1])
  return x == 11
end}
dec = {name = "dec", Poss = function(s) return true end}
far = {name = "far", Poss = function(x, s)
  if x == 10 then error("far", 2) end
  return false
end}
peek = {name = "peek", Poss = function(x, s)
  local at_s0 = has_fval({"m", {nil}}, {})
  note(x .. "/" .. #at_s0)
  return x == 23
end}

local function pick(fluent, vars, action, args)
  return {"pi", vars, {{"?", {fluent, vars}}, {action, args or vars}}}
end
local go_mark = {"pi", {"X"}, {{"?", {"n", {"X"}}}, {"go", {"X"}}, {"mark", {"X"}}}}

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

-- "1 2 ... k", and the same with a suffix per element.
local function upto(k, f)
  local parts = {}
  for i = 1, k do parts[i] = f and f(i) or tostring(i) end
  return table.concat(parts, " ")
end

local checks = {
  {"do", program = {go_mark}, trace = "go(37) mark(37)", failure = false},
  {"lua", desc = "go's Poss asked for 1..37 in order",
    run = function(golog)
      return asked_by(function() golog.Do({go_mark}, {}) end)
    end, value = upto(37)},
  {"solutions", program = {go_mark}, count = 1, traces = {"go(37) mark(37)"}},
  {"lua", desc = "every execution: go's Poss asked for every witness",
    run = function(golog)
      return asked_by(function() for _ in golog.solutions({go_mark}, {}) do end end)
    end, value = upto(40)},
  {"do", program = {go_mark}, opts = {max_steps = 38}, trace = "go(37) mark(37)",
    failure = false},
  {"do", program = {go_mark}, opts = {max_steps = 37}, error = {"max_steps (37) exhausted"}},
  {"do", program = {pick("n", {"X"}, "boom")}, error = {"boom.Poss(20)", "no 20 here"}},
  {"lua", desc = "boom's Poss asked for 1..20, the last raising",
    run = function(golog)
      return asked_by(function() pcall(golog.Do, {pick("n", {"X"}, "boom")}, {}) end)
    end, value = upto(20)},
  {"lua", desc = "an action without arguments: one Poss call per witness, until the 7th",
    run = function(golog)
      calls = 0
      local s
      local order = asked_by(function() s = golog.Do({pick("n", {"X"}, "none", {})}, {}) end)
      return {order, trace(s)}
    end, value = {upto(7), "none"}},
  {"lua", desc = "two arguments: (i, 41 - i) until y = 12",
    run = function(golog)
      local s
      local order = asked_by(function() s = golog.Do({pick("p", {"X", "Y"}, "two")}, {}) end)
      return {order, trace(s)}
    end, value = {upto(29, function(i) return i .. ":" .. (N + 1 - i) end), "two(29,12)"}},
  {"lua", desc = "three arguments: (i, i + 1, i + 2) until z = 30",
    run = function(golog)
      local s
      local order = asked_by(function()
        s = golog.Do({pick("q", {"X", "Y", "Z"}, "three")}, {})
      end)
      return {order, trace(s)}
    end, value = {upto(28, function(i) return i .. ":" .. (i + 1) .. ":" .. (i + 2) end),
      "three(28,29,30)"}},
  {"lua", desc = "four arguments: (i, 41 - i, i, 41 - i) until a = 25",
    run = function(golog)
      local s
      local program = {{"pi", {"X", "Y"}, {{"?", {"p", {"X", "Y"}}},
        {"four", {"X", "Y", "X", "Y"}}}}}
      local order = asked_by(function() s = golog.Do(program, {}) end)
      return {order, trace(s)}
    end, value = {upto(25, function(i) return i .. ":" .. (N + 1 - i) end),
      "four(25,16,25,16)"}},
  {"lua", desc = "string arguments a..t",
    run = function(golog)
      local s
      local order = asked_by(function() s = golog.Do({pick("w", {"X"}, "word")}, {}) end)
      return {order, trace(s)}
    end, value = {"a b c d e f g h i j k l m n o p q r s t", "word(t)"}},
  {"lua", desc = "Poss results nil (falsy) until 0 (truthy) at 9",
    run = function(golog)
      local s
      local order = asked_by(function() s = golog.Do({pick("n", {"X"}, "odd")}, {}) end)
      return {order, trace(s)}
    end, value = {upto(9), "odd(9)"}},
  {"lua", desc = "every witness's Poss sees the same situation: pre pre",
    run = function(golog)
      local s
      local order = asked_by(function()
        s = golog.Do({{"pre"}, {"pre"}, pick("n", {"X"}, "seen")}, {})
      end)
      return {order, trace(s)}
    end, value = {upto(11, function() return "2/pre/pre" end), "pre pre seen(11)"}},
  {"lua", desc = "a Poss that reads the enumerated fluent in S0: the witnesses are dec's 2..23",
    run = function(golog)
      local s
      local order = asked_by(function()
        s = golog.Do({{"dec"}, pick("m", {"X"}, "peek")}, {})
      end)
      return {order, trace(s)}
    end, value = {upto(22, function(i) return (i + 1) .. "/" .. N end), "dec peek(23)"}},
}

checks[#checks + 1] = {"lua",
  desc = "an error raised at level 2 in a later witness's Poss: no position added",
  run = function(golog)
    local ok, message = pcall(golog.Do, {pick("n", {"X"}, "far")}, {})
    local tail = "golog: far.Poss(10): far"
    return {ok, message:sub(-#tail) == tail}
  end, value = {false, true}}

-- max_steps = k below 37: raised at go's (k + 1)-th reach, after Poss was asked for 1..k
-- (k on both sides of every batch boundary a backend might have).
for _, k in ipairs({1, 2, 4, 5, 6, 12, 13, 14, 15, 16, 17, 28, 29, 30, 31, 32, 33, 36}) do
  checks[#checks + 1] = {"lua", desc = "max_steps = " .. k .. ": Poss asked for 1.." .. k,
    run = function(golog)
      local ok, message
      local order = asked_by(function()
        ok, message = pcall(golog.Do, {go_mark}, {}, {max_steps = k})
      end)
      return {order, ok, (message:find("max_steps (" .. k .. ") exhausted", 1, true)) ~= nil}
    end, value = {upto(k), false, true}}
end

return checks
