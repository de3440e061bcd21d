-- An iterator of golog.solutions whose call raised before its step even ran gives nil
-- afterwards (SPEC §15 rule 28: after an error it returns nil), on either backend; a call
-- from inside its own search is still refused, and the outer call still gives its situation.
--
-- Lua itself raises at such a call when it has no memory to grow the stack for the function
-- the iterator calls first: the native module's step (src/api.lua's `step`) or the
-- reference's `protect` (lua/golog.lua). The debug library stands in for that: a call hook
-- raises at that call, once. So this runs on stock interpreters only (the embedded Lua of
-- `cargo test` has no debug library); scripts/test-all.sh runs it on lua5.1, lua5.4 and
-- luajit, with `-e` putting the module or the reference first on the path:
--
--   lua5.4 -e 'package.path = "lua/?.lua;" .. package.path' tests/stock/iterator_error_before_step.lua
--
-- Prints one line per check and exits with 1 at the first that fails.
local golog = require "golog"
dofile("examples/elevator.lua")

local FIRST = "down(3) turnoff(3) open close up(5) turnoff(5) open close down(0) open"
local function trace(s)
  if s == nil then return "nil" end
  local parts = {}
  for i = 1, #s do
    local args = s[i][2] or {}
    parts[i] = #args == 0 and s[i][1] or (s[i][1] .. "(" .. table.concat(args, ",") .. ")")
  end
  return table.concat(parts, " ")
end
local function check(what, got, expected)
  if got ~= expected then
    io.stderr:write(string.format("FAIL (%s): %s: got %s, expected %s\n",
      golog.backend, what, tostring(got), tostring(expected)))
    os.exit(1)
  end
  print(string.format("ok (%s): %s", golog.backend, what))
end

-- The function the iterator calls first, found among its upvalues by name.
local first_call = golog.backend == "native" and "step" or "protect"
local function upvalue(f, wanted)
  for i = 1, 255 do
    local name, value = debug.getupvalue(f, i)
    if name == nil then break end
    if name == wanted then return value end
  end
  io.stderr:write("FAIL (" .. golog.backend .. "): the iterator has no upvalue " .. wanted .. "\n")
  os.exit(1)
end

-- Calls it() with a hook that raises at its first call of `target`; returns pcall's results
-- and whether the hook raised.
local function call_failing_at(it, target)
  local armed, raised = true, false
  debug.sethook(function()
    if armed and debug.getinfo(2, "f").func == target then
      armed, raised = false, true
      error("injected: no memory to call the step", 0)
    end
  end, "c")
  local ok, message = pcall(it)
  debug.sethook()
  return ok, message, raised
end

-- A control: without an error, the first situation, then nil (the elevator has one).
local plain = golog.solutions({{"proc_control"}}, {})
check("an iterator's first situation", trace(plain()), FIRST)

-- The error before the first step: then nil, and nil again.
local it = golog.solutions({{"proc_control"}}, {})
local ok, message, raised = call_failing_at(it, upvalue(it, first_call))
check("the hook raised at the iterator's first call", raised, true)
check("the iterator's call failed", ok, false)
check("with the hook's error", message, "injected: no memory to call the step")
check("the iterator after that error", trace(it()), "nil")
check("and after that", trace(it()), "nil")

-- The same before a later step (the search has started): nil.
local nondet = golog.solutions({{"#", {"open"}, {"close"}}}, {})
check("a nondeterministic program's first situation", trace(nondet()), "open")
ok, message, raised = call_failing_at(nondet, upvalue(nondet, first_call))
check("the hook raised at the second call", raised and not ok, true)
check("the iterator after that error", trace(nondet()), "nil")

-- A call from inside its own search is refused, and the outer call goes on to its situation;
-- the iterator is not ended by the refused call.
local inner_error
local inner_domain = setmetatable({}, {__index = _G})
for k, v in pairs(_G) do inner_domain[k] = v end
inner_domain.open = {name = "open"}
local reentrant
function inner_domain.open.Poss()
  local ok_inner, err = pcall(reentrant)
  inner_error = (not ok_inner) and tostring(err) or "no error"
  return true
end
reentrant = golog.solutions({{"#", {"open"}, {"close"}}}, {}, {env = inner_domain})
check("the outer call's situation", trace(reentrant()), "open")
check("the inner call was refused",
  inner_error ~= nil and inner_error:find("from inside an axiom", 1, true) ~= nil, true)
check("the iterator goes on after the refused inner call", trace(reentrant()), "close")
check("and then ends", trace(reentrant()), "nil")

-- Do still runs.
check("a Do afterwards", trace((golog.Do({{"proc_control"}}, {}))), FIRST)
