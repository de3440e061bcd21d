-- The compat corpus driver (see compat_tests/README.md).
--
--   local run = dofile("compat_tests/driver.lua")
--   local passed, failed = run(impl, case_files [, opts])
--
-- impl: "reference", "native" or "preloaded" (accept whichever backend `require "golog"`
-- gives). opts (optional): a boolean (verbose) or a table {verbose = bool, out = function(line)}
-- (out defaults to print). Prints one line per failing check:
--   FAIL <file> #<i> (<kind>): <reason>
-- and, when verbose, one `ok <file> #<i> (<kind>)` line per passing check.
-- Runs unchanged on Lua 5.1, 5.4 and LuaJIT 2.1. It never calls os.exit.

local type, pairs, next, tostring, rawget, rawequal, select, pcall, error =
  type, pairs, next, tostring, rawget, rawequal, select, pcall, error
local format, find = string.format, string.find
local mtype = math.type -- nil on Lua 5.1 / LuaJIT
local loadfile = loadfile

local SOLUTIONS_CAP = 100000

-- ---------------------------------------------------------------------------
-- Values: exact-type deep comparison, memoized deep copy, printing

local function same_scalar(a, b)
  if type(a) ~= type(b) then return false end
  if type(a) == "number" then
    if mtype and mtype(a) ~= mtype(b) then return false end
    if a ~= a and b ~= b then return true end -- NaN vs NaN: same "value"
    return a == b
  end
  return rawequal(a, b)
end

-- Deep comparison with exact types; tables are compared raw, key by key, metatables are
-- ignored. `seen` memoizes pairs so shared and cyclic structures take linear time.
local function deep_equal(a, b, seen)
  if type(a) ~= "table" or type(b) ~= "table" then return same_scalar(a, b) end
  if rawequal(a, b) then return true end
  seen = seen or {}
  local sa = seen[a]
  if sa and sa[b] then return true end
  if not sa then sa = {}; seen[a] = sa end
  sa[b] = true
  for k, v in next, a do
    local w = rawget(b, k)
    if w == nil or not deep_equal(v, w, seen) then return false end
  end
  for k in next, b do
    if rawget(a, k) == nil then return false end
  end
  return true
end

local function deep_copy(v, memo)
  if type(v) ~= "table" then return v end
  memo = memo or {}
  local c = memo[v]
  if c then return c end
  c = {}
  memo[v] = c
  for k, x in next, v do c[k] = deep_copy(x, memo) end -- keys are kept by identity
  return c
end

local function show_scalar(v)
  if type(v) == "string" then return format("%q", v) end
  if type(v) == "number" and mtype and mtype(v) == "float" then
    local s = tostring(v)
    if not find(s, "[%.eEn]") then s = s .. ".0" end
    return s
  end
  return tostring(v)
end

-- A readable, bounded rendering of a value: list part first, then other keys sorted.
local function show(v, limit)
  limit = limit or 400
  local out, n = {}, 0
  local function emit(s)
    n = n + 1; out[n] = s
  end
  local budget = limit
  local function walk(x, depth, onpath)
    if budget <= 0 then return end
    if type(x) ~= "table" then
      local s = show_scalar(x); budget = budget - #s; emit(s); return
    end
    if onpath[x] then emit("<cycle>"); return end
    if depth > 12 then emit("{...}"); return end
    onpath[x] = true
    emit("{"); budget = budget - 1
    local len = 0
    while rawget(x, len + 1) ~= nil do len = len + 1 end
    local first = true
    for i = 1, len do
      if budget <= 0 then break end
      if not first then emit(", ") end
      first = false
      walk(rawget(x, i), depth + 1, onpath)
    end
    local keys = {}
    for k in next, x do
      if not (type(k) == "number" and k >= 1 and k <= len and k % 1 == 0) then
        keys[#keys + 1] = k
      end
    end
    table.sort(keys, function(p, q)
      if type(p) == type(q) and (type(p) == "string" or type(p) == "number") then return p < q end
      return type(p) < type(q)
    end)
    for _, k in ipairs(keys) do
      if budget <= 0 then break end
      if not first then emit(", ") end
      first = false
      if type(k) == "string" and find(k, "^[%a_][%w_]*$") then emit(k) else
        emit("["); walk(k, depth + 1, onpath); emit("]")
      end
      emit(" = ")
      walk(rawget(x, k), depth + 1, onpath)
    end
    emit("}")
    onpath[x] = nil
  end
  walk(v, 0, {})
  local s = table.concat(out)
  if budget <= 0 then s = s .. "..." end
  return s
end

-- ---------------------------------------------------------------------------
-- Trace notation (COMPATIBILITY.md item 15)

local function term_text(t)
  if type(t) == "string" then return t end
  if type(t) == "number" or type(t) == "boolean" then return tostring(t) end
  return nil
end

-- Returns the trace string of a situation table, or nil and a reason.
local function trace_of(s)
  if type(s) ~= "table" then return nil, "situation is a " .. type(s) .. ", not a table" end
  local parts = {}
  local n = 0
  while rawget(s, n + 1) ~= nil do n = n + 1 end
  for i = 1, n do
    local a = rawget(s, i)
    if type(a) ~= "table" or type(rawget(a, 1)) ~= "string" then
      return nil, format("situation[%d] is not an action table: %s", i, show(a, 100))
    end
    local args = rawget(a, 2)
    if type(args) ~= "table" then
      return nil, format("situation[%d] has no argument table: %s", i, show(a, 100))
    end
    local texts = {}
    local k = 0
    while rawget(args, k + 1) ~= nil do
      k = k + 1
      local txt = term_text(rawget(args, k))
      if not txt then
        return nil, format("situation[%d] argument %d is not a term: %s", i, k, show(a, 100))
      end
      texts[k] = txt
    end
    if k == 0 then parts[i] = rawget(a, 1) else
      parts[i] = rawget(a, 1) .. "(" .. table.concat(texts, ",") .. ")"
    end
  end
  return table.concat(parts, " ")
end

-- ---------------------------------------------------------------------------
-- Error messages

local function golog_error_ok(msg, wanted)
  if type(msg) ~= "string" then
    return false, "error value is a " .. type(msg) .. " (" .. tostring(msg) .. "), not a string"
  end
  if not (find(msg, "^golog: ") or find(msg, "^[^\n]*:%d+: golog: ")) then
    return false, "error message does not read 'golog: ...': " .. show(msg, 300)
  end
  for _, sub in ipairs(wanted or {}) do
    if not find(msg, sub, 1, true) then
      return false, format("error message lacks %q: %s", sub, show(msg, 300))
    end
  end
  return true
end

-- ---------------------------------------------------------------------------
-- Calling the module. Each call goes through a Lua function (no tail call), so an error
-- raised with error(msg, 2) carries this file's position, as it would in user code.

local function pack(...) return { n = select("#", ...), ... } end

local function protected(f, a, b, c)
  -- returns ok, result-table-or-error
  local ok, res = pcall(function()
    local r = pack(f(a, b, c))
    return r
  end)
  return ok, res
end

-- ---------------------------------------------------------------------------
-- Check kinds

local function expect_error_result(ok, res, check)
  -- ok/res from protected(); check.error is the list of substrings
  if ok then
    return false, "expected an error (" .. table.concat(check.error, ", ") ..
      "), but the call succeeded with " .. show(res[1], 200)
  end
  return golog_error_ok(res, check.error)
end

local function compare_situation(s2, failure, check)
  if type(failure) ~= "boolean" then
    return false, "failure flag is " .. show(failure) .. ", not a boolean"
  end
  if check.trace ~= nil then
    local tr, why = trace_of(s2)
    if not tr then return false, why end
    if tr ~= check.trace then
      return false, format("trace: expected %s, got %s (failure=%s)",
        show(check.trace, 300), show(tr, 300), tostring(failure))
    end
  end
  if check.situation ~= nil and not deep_equal(check.situation, s2) then
    return false, format("situation: expected %s, got %s", show(check.situation), show(s2))
  end
  if failure ~= check.failure then
    local tr = trace_of(s2)
    return false, format("failure: expected %s, got %s (trace %s)", tostring(check.failure),
      tostring(failure), show(tr or s2, 300))
  end
  return true
end

local function input_s(check)
  if check.nil_s then return nil end
  if check.s == nil then return {} end
  return check.s
end

-- Snapshot the inputs so we can tell whether the implementation modified them. opts.env is
-- compared too, unless it is the global table itself.
local function snapshot(inputs)
  local snap = {}
  for i = 1, inputs.n do
    local v = inputs[i]
    if type(v) == "table" and v.env ~= nil and rawequal(rawget(v, "env"), _G) then
      local shallow = {}
      for k, x in next, v do if k ~= "env" then shallow[k] = x end end
      snap[i] = { skip_env = true, copy = deep_copy(shallow) }
    else
      snap[i] = { copy = deep_copy(v) }
    end
  end
  return snap
end

local function unmodified(inputs, snap, names)
  for i = 1, inputs.n do
    local v, sn = inputs[i], snap[i]
    local cmp = v
    if sn.skip_env then
      cmp = {}
      for k, x in next, v do if k ~= "env" then cmp[k] = x end end
    end
    if not deep_equal(sn.copy, cmp) then
      return false, format("input %s was modified: before %s, after %s", names[i],
        show(sn.copy, 200), show(cmp, 200))
    end
  end
  return true
end

local kinds = {}

function kinds.do_(golog, check)
  if check.error == nil and check.failure == nil then
    return false, "bad check: a do check needs `failure` (or `error`)"
  end
  local program, s, opts = check.program, input_s(check), check.opts
  local inputs = { n = 3, program, s, opts }
  local snap = snapshot(inputs)
  local ok, res = protected(golog.Do, program, s, opts)
  local good, why
  if check.error then
    good, why = expect_error_result(ok, res, check)
  elseif not ok then
    good, why = false, "unexpected error: " .. show(res, 400)
  else
    good, why = compare_situation(res[1], res[2], check)
  end
  if not good then return false, why end
  return unmodified(inputs, snap, { "program", "s", "opts" })
end

function kinds.solutions(golog, check)
  local program, s, opts = check.program, input_s(check), check.opts
  local inputs = { n = 3, program, s, opts }
  local snap = snapshot(inputs)
  local limit = check.limit
  local traces, sits, count = {}, {}, 0
  local err
  local ok, res = protected(golog.solutions, program, s, opts)
  if not ok then
    err = res
  else
    -- behave like a generic for: for v in f, st, ctl do ... end
    local f, st, ctl = res[1], res[2], res[3]
    if type(f) ~= "function" and type(f) ~= "table" and type(f) ~= "userdata" then
      return false, "solutions returned " .. show(f) .. ", not an iterator"
    end
    while true do
      if limit and count >= limit then break end
      if count >= SOLUTIONS_CAP then
        return false, "solutions did not end within " .. SOLUTIONS_CAP .. " executions"
      end
      local ok2, r = protected(f, st, ctl)
      if not ok2 then err = r; break end
      local v = r[1]
      if v == nil then break end
      ctl = v
      count = count + 1
      local tr, why = trace_of(v)
      traces[count] = tr or ("<" .. why .. ">")
      sits[count] = v
    end
  end
  if check.error then
    if err == nil then
      return false, format("expected an error (%s), but the enumeration ended after %d executions",
        table.concat(check.error, ", "), count)
    end
    local good, why = golog_error_ok(err, check.error)
    if not good then return false, why end
  elseif err ~= nil then
    return false, format("unexpected error after %d executions: %s", count, show(err, 400))
  end
  if check.count ~= nil and count ~= check.count then
    return false, format("count: expected %d, got %d (traces: %s)", check.count, count,
      show(traces, 600))
  end
  if check.traces ~= nil and not deep_equal(check.traces, traces) then
    return false, format("traces: expected %s, got %s", show(check.traces, 600), show(traces, 600))
  end
  if check.situations ~= nil and not deep_equal(check.situations, sits) then
    return false, format("situations: expected %s, got %s", show(check.situations, 600),
      show(sits, 600))
  end
  if check.error == nil and check.count == nil and check.traces == nil and check.situations == nil then
    return false, "bad check: a solutions check needs count, traces, situations or error"
  end
  return unmodified(inputs, snap, { "program", "s", "opts" })
end

local function value_kind(fname, argname)
  return function(golog, check)
    if check.error == nil and check.value == nil then
      return false, "bad check: needs `value` (or `error`)"
    end
    local x, s, opts = check[argname], input_s(check), check.opts
    local inputs = { n = 3, x, s, opts }
    local snap = snapshot(inputs)
    local ok, res = protected(golog[fname], x, s, opts)
    local good, why
    if check.error then
      good, why = expect_error_result(ok, res, check)
    elseif not ok then
      good, why = false, "unexpected error: " .. show(res, 400)
    elseif not deep_equal(check.value, res[1]) then
      good, why = false, format("value: expected %s, got %s", show(check.value), show(res[1]))
    else
      good = true
    end
    if not good then return false, why end
    return unmodified(inputs, snap, { argname, "s", "opts" })
  end
end

kinds.holds = value_kind("holds", "formula")
kinds.has_fval = value_kind("has_fval", "atom")

function kinds.lua(golog, check)
  if type(check.run) ~= "function" then return false, "bad check: lua check needs `run`" end
  if check.error == nil and check.value == nil then
    return false, "bad check: needs `value` (or `error`)"
  end
  local ok, res = protected(check.run, golog)
  if check.error then return expect_error_result(ok, res, check) end
  if not ok then return false, "unexpected error: " .. show(res, 400) end
  if not deep_equal(check.value, res[1]) then
    return false, format("value: expected %s, got %s", show(check.value), show(res[1]))
  end
  return true
end

-- ---------------------------------------------------------------------------
-- Isolation of the global table

local function snapshot_globals()
  local snap = {}
  for k, v in next, _G do snap[k] = v end
  return snap
end

local function restore_globals(snap)
  local remove = {}
  for k in next, _G do
    if snap[k] == nil then remove[#remove + 1] = k end
  end
  for _, k in ipairs(remove) do rawset(_G, k, nil) end
  for k, v in next, snap do
    if not rawequal(rawget(_G, k), v) then rawset(_G, k, v) end
  end
end

-- ---------------------------------------------------------------------------

local function run(impl, case_files, opts)
  if type(opts) ~= "table" then opts = { verbose = opts and true or false } end
  local out = opts.out or print
  local verbose = opts.verbose
  local passed, failed = 0, 0
  local function fail(file, i, kind, reason)
    failed = failed + 1
    out(format("FAIL %s #%s (%s): %s", file, tostring(i), kind, reason))
  end
  local function ok_(file, i, kind)
    passed = passed + 1
    if verbose then out(format("ok %s #%s (%s)", file, tostring(i), kind)) end
  end

  -- Rule 31: require assigns the six globals, overwriting existing ones. Testable only when
  -- the module has not been required yet in this state.
  local GLOBAL_NAMES = { "Do", "holds", "has_fval", "Set", "Retract", "Member" }
  local fresh = package.loaded.golog == nil
  local sentinel = "compat-driver-sentinel"
  if fresh then
    for _, k in ipairs(GLOBAL_NAMES) do rawset(_G, k, sentinel) end
  end
  local okreq, golog = pcall(require, "golog")
  if not okreq then
    fail("driver", 0, "require", "require \"golog\" failed: " .. tostring(golog))
    return passed, failed
  end
  if type(golog) ~= "table" then
    fail("driver", 0, "require", "require \"golog\" returned a " .. type(golog))
    return passed, failed
  end
  local backend = rawget(golog, "backend")
  if impl == "preloaded" then
    out("compat: preloaded backend is " .. tostring(backend))
    if backend == "reference" or backend == "native" then ok_("driver", 0, "backend")
    else fail("driver", 0, "backend", "golog.backend is " .. show(backend)) end
  elseif backend == impl then
    ok_("driver", 0, "backend")
  else
    fail("driver", 0, "backend", format("asked for %q, golog.backend is %s", tostring(impl),
      show(backend)))
  end
  if fresh then
    local bad = {}
    for _, k in ipairs(GLOBAL_NAMES) do
      local g = rawget(_G, k)
      if g == sentinel or g == nil or not rawequal(g, golog[k]) then bad[#bad + 1] = k end
    end
    if #bad == 0 then ok_("driver", 0, "globals")
    else fail("driver", 0, "globals", "require did not assign the globals " ..
      table.concat(bad, ", ") .. " to the module's functions") end
  end

  local gsnap = snapshot_globals()
  for _, file in ipairs(case_files) do
    local chunk, lerr = loadfile(file)
    if not chunk then
      fail(file, 0, "load", tostring(lerr))
    else
      local okc, checks = pcall(chunk)
      if not okc then
        fail(file, 0, "load", "case file raised: " .. tostring(checks))
      elseif type(checks) ~= "table" then
        fail(file, 0, "load", "case file returned a " .. type(checks) .. ", not a list of checks")
      else
        local nchecks = 0
        while checks[nchecks + 1] ~= nil do nchecks = nchecks + 1 end
        if nchecks == 0 then fail(file, 0, "load", "case file has no checks") end
        for i = 1, nchecks do
          local check = checks[i]
          local kind = type(check) == "table" and check[1] or "?"
          local f = kinds[kind == "do" and "do_" or kind]
          local good, why
          if not f then
            good, why = false, "unknown check kind " .. show(kind)
          else
            local okk, g, w = pcall(f, golog, check)
            if not okk then good, why = false, "driver error: " .. tostring(g)
            else good, why = g, w end
          end
          if good then ok_(file, i, kind)
          else
            if type(check) == "table" and check.desc then why = "[" .. check.desc .. "] " .. why end
            fail(file, i, kind, why)
          end
        end
      end
    end
    restore_globals(gsnap)
    collectgarbage()
  end
  return passed, failed
end

return run
