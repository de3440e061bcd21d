-- Case: error positions and the places named by limit errors (COMPATIBILITY items 12, 13).
-- Why:
--  * Item 13: errors raised by Do, solutions (the call and the iterator), holds and has_fval
--    carry the caller's position as error(msg, 2) adds it: "<this file>:<line>: golog: ...",
--    the line of the call in this file (written next to each call; keep them in sync).
--  * Item 12: max_steps / max_depth errors are raised at the statement that crosses the limit
--    and name the place: with max_steps = 1 the second action, program[2]; with
--    max_depth = 0 the call at program[1].
--  * §11: errors from axioms keep the "golog: <axiom>(...): " part after the position.
require "golog"

D_fluents = Set{"p"}
D_act = Set{"a", "boom"}
D_proc = Set{"proc_one"}
p = {name = "p", arity = 0, initially = true}
a = {name = "a", Poss = function() return true end}
boom = {name = "boom", Poss = function() error("bang", 0) end}
proc_one = {name = "one", {}, {{"a"}}}

local function positioned(line, ok, msg)
  if ok then return "no error" end
  if type(msg) ~= "string" then return "not a string" end
  local want = "error_positions.lua:" .. line .. ": golog: "
  if msg:find(want, 1, true) and msg:find("^[^\n]*:%d+: golog: ") then return "ok" end
  return msg
end

return {
  {"lua", run = function(g)
    local ok, e = pcall(function()
      local s2 = g.Do({{"nosuch"}}, {}) -- line 31
      return s2
    end)
    return positioned(31, ok, e)
  end, value = "ok"},
  {"lua", run = function(g)
    local ok, e = pcall(function()
      local r = g.holds({"nofl"}, {}) -- line 38
      return r
    end)
    return positioned(38, ok, e)
  end, value = "ok"},
  {"lua", run = function(g)
    local ok, e = pcall(function()
      local r = g.has_fval({"nofl", {nil}}, {}) -- line 45
      return r
    end)
    return positioned(45, ok, e)
  end, value = "ok"},
  {"lua", run = function(g)
    local ok, e = pcall(function()
      local f = g.solutions({{"nosuch"}}, {}) -- line 52
      return f
    end)
    return positioned(52, ok, e)
  end, value = "ok"},
  {"lua", run = function(g)
    local f, st = g.solutions({{"a"}, {"a"}}, {}, {max_steps = 1})
    local ok, e = pcall(function()
      local s2 = f(st, nil) -- line 60
      return s2
    end)
    return positioned(60, ok, e)
  end, value = "ok"},
  {"lua", run = function(g)
    local ok, e = pcall(function()
      local s2 = g.Do({{"boom"}}, {}) -- line 67
      return s2
    end)
    return {positioned(67, ok, e), type(e) == "string" and e:find(": golog: boom.Poss(): bang", 1, true) ~= nil}
  end, value = {"ok", true}},
  {"do", program = {{"a"}, {"a"}}, opts = {max_steps = 1}, error = {"program[2]", "max_steps (1) exhausted"}},
  {"do", program = {{"proc_one"}}, opts = {max_depth = 0}, error = {"program[1]", "max_depth (0) exceeded"}},
}
