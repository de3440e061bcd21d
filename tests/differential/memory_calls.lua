-- The calls tests/differential_memory.rs makes under a memory limit, one backend at a time.
-- In: REF, NATIVE (the two backends' tables) and CANON (tests/differential/canon.lua's table),
-- in a state where a generated domain ran. Out: a table of helpers.
local REF, NATIVE, CANON = ...
local canon = CANON.canon
local backends = { reference = REF, native = NATIVE }
local H = {}

-- Makes the backend named `name` the one whose functions the domain's axioms call.
function H.use(name)
  local b = backends[name]
  Do, holds, has_fval = b.Do, b.holds, b.has_fval
  Set, Retract, Member = b.Set, b.Retract, b.Member
  Solutions = b.solutions
  LAST_ITERATOR = false
end

-- The calls, first program and second, then an iterator over the first and its first step:
-- nothing is allocated before golog's own functions run (LAST_ITERATOR and Solutions are
-- globals already, so setting them makes no new key).
H.calls = {
  function() return pcall(Do, CASE_PROGRAM, CASE_S, CASE_OPTS) end,
  function() return pcall(Do, CASE_PROGRAM2, CASE_S, CASE_OPTS) end,
  function()
    local ok, iterator = pcall(Solutions, CASE_PROGRAM, CASE_S, CASE_OPTS)
    if not ok then return false, iterator end
    LAST_ITERATOR = iterator
    return pcall(iterator)
  end,
}

-- After the iterator's step failed: what calling it again gives ("nil" is what SPEC §15 rule
-- 28 asks), or "no iterator" when making it failed.
function H.after_error()
  local iterator = LAST_ITERATOR
  if not iterator then return "no iterator" end
  local ok, s2 = pcall(iterator)
  if not ok then return "an error: " .. tostring(s2) end
  return canon(s2)
end

-- The canonical text of a call's results.
function H.result(s, flag) return canon(s) .. " " .. canon(flag) end

-- The canonical text of every input a call reads: the arguments, the declaration sets and
-- each table they name (an axiom function by its address, which a call cannot change).
function H.inputs()
  local named = {}
  for _, set in ipairs({ D_fluents, D_act, D_proc }) do
    for name in pairs(set) do
      if type(name) == "string" then named[name] = rawget(_G, name) end
    end
  end
  return canon({ CASE_PROGRAM, CASE_S, CASE_OPTS, CASE_PROGRAM2, D_fluents, D_act, D_proc, named })
end

return H
