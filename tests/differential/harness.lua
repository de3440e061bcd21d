-- Runs one generated case (tests/differential/domain_gen.rs) on two backends in this Lua
-- state and returns their outcomes side by side: { {label, ref, native, ref_detail,
-- native_detail}, ... }. An outcome is "ok <canonical result>", "error" (a golog: error,
-- whatever its text), "INCONCLUSIVE" (the reference ran out of host stack, SPEC §15 rule 29),
-- or a "BAD ..." string (a malformed error value, or a modified input). CANON is
-- tests/differential/canon.lua's table. With IN_COROUTINE, each backend's calls run inside a
-- coroutine, where the reference runs each call as a coroutine of its own (COMPATIBILITY.md
-- item 25).
local REF, NATIVE, N_SOLUTIONS, CANON, IN_COROUTINE = ...
local canon, error_outcome = CANON.canon, CANON.error_outcome

-- check(backend), inside a coroutine when IN_COROUTINE says so.
local function run_check(check, backend)
  if not IN_COROUTINE then return check(backend) end
  local co = coroutine.create(check)
  local ok, o, detail = coroutine.resume(co, backend)
  if not ok then return "BAD the check raised: " .. tostring(o), "" end
  if coroutine.status(co) ~= "dead" then return "BAD a yield escaped a golog call", "" end
  return o, detail
end

local function call(f, ...)
  local results = { pcall(f, ...) }
  if not results[1] then return error_outcome(results[2]) end
  return "ok " .. canon(results[2]) .. " " .. canon(results[3]), ""
end

local function use(backend)
  Do, holds, has_fval = backend.Do, backend.holds, backend.has_fval
  Set, Retract, Member = backend.Set, backend.Retract, backend.Member
end

local results = {}

-- Runs `check(backend)` on both and records the outcomes; the inputs must be unchanged.
local function both(label, inputs, check)
  local before = canon(inputs)
  local outcome = {}
  for i, backend in ipairs({ REF, NATIVE }) do
    use(backend)
    local o, detail = run_check(check, backend)
    if canon(inputs) ~= before then o, detail = "BAD modified input", "" end
    outcome[i], outcome[i + 2] = o, detail
  end
  results[#results + 1] = { label, outcome[1], outcome[2], outcome[3], outcome[4] }
end

local situations = { CASE_S, CASE_SITUATIONS[1], CASE_SITUATIONS[2] }

for i, s in ipairs(situations) do
  both("Do(CASE_PROGRAM, situation " .. i .. ", CASE_OPTS)", { CASE_PROGRAM, s, CASE_OPTS },
    function(b) return call(b.Do, CASE_PROGRAM, s, CASE_OPTS) end)
end

-- A second program in the same state, after the first: native lowers it on the domain lowering
-- the first call kept (src/lowering_cache.rs, Found::Domain) when that call lowered without error.
if CASE_PROGRAM2 ~= nil then
  both("Do(CASE_PROGRAM2, CASE_S, CASE_OPTS) after CASE_PROGRAM", { CASE_PROGRAM2, CASE_S, CASE_OPTS },
    function(b) return call(b.Do, CASE_PROGRAM2, CASE_S, CASE_OPTS) end)
end

both("golog.solutions(CASE_PROGRAM, CASE_S, CASE_OPTS), first " .. N_SOLUTIONS,
  { CASE_PROGRAM, CASE_S, CASE_OPTS }, function(b)
    local ok, iterator = pcall(b.solutions, CASE_PROGRAM, CASE_S, CASE_OPTS)
    if not ok then return error_outcome(iterator) end
    local seen = {}
    for _ = 1, N_SOLUTIONS do
      local ok_step, s2 = pcall(iterator)
      if not ok_step then
        local o, detail = error_outcome(s2)
        seen[#seen + 1] = o
        return table.concat(seen, " | "), detail
      end
      seen[#seen + 1] = canon(s2)
      if s2 == nil then break end
    end
    return table.concat(seen, " | "), ""
  end)

for i, f in ipairs(CASE_FORMULAS) do
  for j, s in ipairs(situations) do
    both("holds(CASE_FORMULAS[" .. i .. "], situation " .. j .. ")", { f, s },
      function(b) return call(b.holds, f, s) end)
  end
end

for i, atom in ipairs(CASE_ATOMS) do
  for j, s in ipairs(situations) do
    both("has_fval(CASE_ATOMS[" .. i .. "], situation " .. j .. ")", { atom, s },
      function(b) return call(b.has_fval, atom, s) end)
  end
end

use(REF)
return results
