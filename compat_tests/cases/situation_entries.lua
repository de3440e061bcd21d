-- Case: the situation an axiom is handed, as the search backtracks over one position with
-- actions of different argument counts (a native backend may write the entry tables it made
-- over, instead of making new ones): at every call, exactly the actions of that situation.
-- Why:
--  * §9: s is a list of {name, {args}} ({} for no arguments), oldest first, and nothing
--    else: each entry holds exactly the keys 1 and 2, its args table exactly 1..n.
--  * §8 `#`: branches are tried left to right; a failing Poss backtracks into the next
--    branch of the latest choice. The program is a choice of 4 actions (3, 1, 2, then 0
--    arguments: fewer than the one before, more, fewer), then a choice of b(1) or b(2), then
--    check: 8 situations in that order, check possible only in the last, a0() b(2). So
--    check's Poss sees the 8 situations in turn, and b's Poss sees each first action twice
--    (once for b(1), once for b(2)).
--  * Entry 2 of each situation is also shown by the arguments check was given: (x, y)
--    after b(1), (x) after b(2), a different count at the same position of the list.
--  * solutions: the executions of a choice of 3 branches, each a 2-action path ending in
--    show (every execution's s2 a fresh list with its own entries).
require "golog"

D_fluents = Set{}
D_act = Set{"a0", "a1", "a2", "a3", "b", "check", "show"}
D_proc = Set{}

-- Every key of t, in order: "1,2" for an entry; its args "1,2,3" (raw, with next).
local function keys(t)
  local list = {}
  for k in next, t do list[#list + 1] = tostring(k) end
  table.sort(list)
  return table.concat(list, ",")
end

-- The situation as written out: name(args) for each entry, and a mark after any entry that
-- is not exactly {name, args} or whose args are not exactly a list.
local function shown(s)
  local parts = {}
  for i = 1, #s do
    local a = s[i]
    local args = a[2]
    local part = a[1] .. "(" .. table.concat(args, ",") .. ")"
    if keys(a) ~= "1,2" then part = part .. "!entry:" .. keys(a) end
    local want = {}
    for j = 1, #args do want[j] = tostring(j) end
    table.sort(want)
    if keys(args) ~= table.concat(want, ",") then part = part .. "!args:" .. keys(args) end
    parts[i] = part
  end
  return table.concat(parts, " ")
end

local seen = {}
local function note(label, s) seen[#seen + 1] = label .. ": " .. shown(s) end

local yes = function(...) return true end
a0 = {name = "a0", Poss = yes}
a1 = {name = "a1", Poss = yes}
a2 = {name = "a2", Poss = yes}
a3 = {name = "a3", Poss = yes}
b = {name = "b", Poss = function(n, s) note("b" .. n, s) return true end}
check = {name = "check", Poss = function(...)
  local n = select("#", ...)
  local s = select(n, ...)
  note("check" .. (n - 1), s)
  return shown(s) == "a0() b(2)"
end}
show = {name = "show", Poss = function(s) note("show", s) return true end}

local firsts = {"#", {"a3", {"x", "y", "z"}}, {"a1", {1}}, {"a2", {1, 2}}, {"a0"}}
local program = {firsts, {"#", {{"b", {1}}, {"check", {"x", "y"}}}, {{"b", {2}}, {"check", {"x"}}}}}

local expected = {}
for _, first in ipairs({"a3(x,y,z)", "a1(1)", "a2(1,2)", "a0()"}) do
  expected[#expected + 1] = "b1: " .. first
  expected[#expected + 1] = "check2: " .. first .. " b(1)"
  expected[#expected + 1] = "b2: " .. first
  expected[#expected + 1] = "check1: " .. first .. " b(2)"
end

local three = {"#", {{"a2", {1, 2}}, {"show"}}, {{"a0"}, {"show"}}, {{"a3", {"x", "y", "z"}}, {"show"}}}

return {
  {"do", program = program, trace = "a0 b(2) check(x)", failure = false},
  {"lua", desc = "what b's and check's Poss saw, in order",
    run = function(golog)
      seen = {}
      golog.Do(program, {})
      return seen
    end, value = expected},
  {"solutions", program = {three}, count = 3,
    traces = {"a2(1,2) show", "a0 show", "a3(x,y,z) show"}},
  {"lua", desc = "every execution's s2 is its own list of its own entries",
    run = function(golog)
      seen = {}
      local kept, tables = {}, {}
      for s2 in golog.solutions({three}, {}) do
        kept[#kept + 1] = s2
        for _, a in ipairs(s2) do tables[#tables + 1] = a; tables[#tables + 1] = a[2] end
      end
      local distinct = {}
      for _, t in ipairs(tables) do distinct[t] = true end
      local n = 0
      for _ in pairs(distinct) do n = n + 1 end
      local shows = {}
      for i, s2 in ipairs(kept) do shows[i] = shown(s2) end
      return {n, shows, seen}
    end,
    value = {12, {"a2(1,2) show()", "a0() show()", "a3(x,y,z) show()"},
      {"show: a2(1,2)", "show: a0()", "show: a3(x,y,z)"}}},
}
