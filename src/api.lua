-- api.lua: the Lua half of the native module, loaded once per Lua state by api.rs's
-- `register` with the Rust functions in `raw`. It holds the wrappers that raise the Rust
-- functions' errors at the caller's position; `Set`, `Retract` and `Member` (SPEC §10, §15
-- rule 30), which the domain's own Lua code calls element by element; and the helpers the
-- Rust side calls (an axiom error's message, the lowering check's Lua loop, how many
-- parameters an axiom can see). It returns the module table and the helpers table.
-- Runs unchanged on Lua 5.1, 5.4 and LuaJIT.
local raw = ...
local error, pcall, tostring, type, rawget, rawset, rawequal, getmetatable, next =
  error, pcall, tostring, type, rawget, rawset, rawequal, getmetatable, next
local rawlen = rawlen or function(t) return #t end
local retract_simple = raw.retract_simple
-- Raised when Lua had no memory left even for the message (api.rs, `message`): a constant,
-- made when this chunk loads.
local OUT_OF_MEMORY = "golog: not enough memory"
-- `holds` and `has_fval` take three arguments (SPEC §10; extra ones are ignored): named
-- parameters, not `...`, which Lua 5.4 copies twice per call (once into the frame, once out).
local function wrap1(f)
  return function(a1, a2, a3)
    local ok, a = f(a1, a2, a3)
    if not ok then error(a or OUT_OF_MEMORY, 2) end
    return a
  end
end
local M = {}
M.Do = function(...)
  local ok, a, b = raw.Do(...)
  if not ok then error(a or OUT_OF_MEMORY, 2) end
  return a, b
end
M.solutions = function(...)
  local ok, step = raw.solutions(...)
  if not ok then error(step or OUT_OF_MEMORY, 2) end
  -- pending: a call of step has not come back. Lua itself can raise at that call, before
  -- step runs (no memory to grow the stack); the next call then tells step so (`lost`), and
  -- step ends the iterator unless that call is still running, inside its own search, where
  -- step refuses the call (SPEC §15 rule 28: after an error the iterator gives nil). Only
  -- the outermost call clears the flag.
  local pending = false
  return function()
    local lost = pending
    pending = true
    local ok2, s2 = step(lost)
    if not lost then pending = false end
    if not ok2 then error(s2 or OUT_OF_MEMORY, 2) end
    return s2
  end
end
M.holds = wrap1(raw.holds)
M.has_fval = wrap1(raw.has_fval)

-- Set, Retract, Member (SPEC §10, §15 rule 30) run in Lua: they are called from the
-- domain's own Lua code, element by element, where a crossing into Rust would cost more
-- than the work. `equal` repeats the reference's `helper_equal` (lua/golog.lua) on
-- purpose: the module carries no part of the reference, and the compat cases that call
-- these helpers run on both backends to hold the two copies to the same results.
local function describe(v)
  if v ~= v then return "NaN" end
  return type(v)
end
local function check_list(t, name)
  local n = rawlen(t)
  for i = 1, n do
    if rawget(t, i) == nil then error("golog: " .. name .. "[" .. i .. "]: nil in a list", 3) end
  end
  return n
end
local function equal(a, b)
  local ta, tb = type(a) == "table", type(b) == "table"
  if not ta and not tb then return rawequal(a, b) end
  if ta and tb then
    local n = rawlen(a)
    if rawlen(b) ~= n then return false end
    for i = 1, n do
      if not rawequal(rawget(a, i), rawget(b, i)) then return false end
    end
    return true
  end
  if ta then return rawlen(a) == 1 and rawequal(rawget(a, 1), b) end
  return rawlen(b) == 1 and rawequal(rawget(b, 1), a)
end
function M.Set(list)
  if type(list) ~= "table" then
    error("golog: bad argument #1 to 'Set' (table expected, got " .. describe(list) .. ")", 2)
  end
  local n = check_list(list, "Set")
  local set = {}
  for i = 1, n do
    local v = rawget(list, i)
    if v ~= v then error("golog: Set[" .. i .. "]: NaN cannot be a set element", 2) end
    set[v] = true
  end
  return set
end
function M.Retract(v, list)
  if list == nil or list == false then return {} end
  if type(list) ~= "table" then
    error("golog: bad argument #2 to 'Retract' (table expected, got " .. describe(list) .. ")", 2)
  end
  -- x: the non-table that v is or holds alone; then an item equals v exactly when it is x
  -- or a one-element table holding x (rule 30), and == on a non-table is raw.
  local x, simple = v, type(v) ~= "table"
  if not simple and rawlen(v) == 1 then
    x = rawget(v, 1)
    simple = type(x) ~= "table"
  end
  if simple and retract_simple then
    -- The loop in Rust (raw_lua.rs): the first nil's index, or the list compacted.
    local hole = retract_simple(list, x)
    if hole then error("golog: Retract[" .. hole .. "]: nil in a list", 2) end
    return list
  end
  local n = check_list(list, "Retract")
  local kept = 0
  if simple and getmetatable(list) == nil then
    -- Without a metatable, indexing the list is raw; `item == x` is raw for a non-table x.
    for i = 1, n do
      local item = list[i]
      local same = item == x
      -- A table's first element is compared first: most differ, and then its length is
      -- not needed.
      if not same and type(item) == "table" then
        same = rawget(item, 1) == x and rawlen(item) == 1
      end
      if not same then
        kept = kept + 1
        list[kept] = item
      end
    end
    for i = kept + 1, n do list[i] = nil end
    return list
  end
  for i = 1, n do
    local item = rawget(list, i)
    local same
    if not simple then
      same = equal(item, v)
    elseif type(item) == "table" then
      same = rawget(item, 1) == x and rawlen(item) == 1
    else
      same = item == x
    end
    if not same then
      kept = kept + 1
      rawset(list, kept, item)
    end
  end
  for i = kept + 1, n do rawset(list, i, nil) end
  return list
end
function M.Member(v, list)
  if list == nil or list == false then return false end
  if type(list) ~= "table" then
    error("golog: bad argument #2 to 'Member' (table expected, got " .. describe(list) .. ")", 2)
  end
  local n = check_list(list, "Member")
  for i = 1, n do
    if equal(rawget(list, i), v) then return true end
  end
  return false
end

local helpers = {}
-- An axiom's error value as its message (LuaHost::call calls axioms with lua_pcall and
-- this only for an error that is not a string).
function helpers.message_of(r)
  return tostring(r)
end
-- The first of n witnesses whose Poss holds (Host::first_possible, eval.rs's batches):
-- list[1] is the lowering's axiom table, which no Lua code but this has (no metatable), and
-- Poss is its element poss_id; list[3..] holds the witnesses' arguments, arity each, one
-- witness after the other; each is tried in turn, list[2] saying which (the host sets it to
-- 0 first). 0 for none. Poss is called directly, so that LuaJIT compiles the return from it
-- into this loop (through pcall, it cannot: "NYI: return to lower frame"). An error Poss
-- raises at level 2 would then name a line of this loop, where the reference names none:
-- the host does not pass this loop's error on, it calls that witness's Poss again on its
-- own (lua_host.rs, `first_possible`). Uses no upvalue and no global.
function helpers.first_possible(poss_id, list, n, arity, s)
  local poss = list[1][poss_id]
  if arity == 1 then
    for i = 1, n do
      list[2] = i
      if poss(list[i + 2], s) then return i end
    end
  elseif arity == 2 then
    for i = 1, n do
      list[2] = i
      local b = 2 * i + 1
      if poss(list[b], list[b + 1], s) then return i end
    end
  elseif arity == 3 then
    for i = 1, n do
      list[2] = i
      local b = 3 * i
      if poss(list[b], list[b + 1], list[b + 2], s) then return i end
    end
  else
    for i = 1, n do
      list[2] = i
      if poss(s) then return i end
    end
  end
  return 0
end
-- Whether every read a lowering made gives again what it gave (lowering_cache.rs: the
-- layout of `reads`): raw equality, and for numbers the same subtype and sign of zero (kind
-- 4: any table will do, its contents are read again). lowering_cache.rs, `Check`: when
-- this loop decides, and what does otherwise. A table without a metatable is read with
-- plain indexing and #, which are raw then.
local mtype = math.type or function() return nil end
local function same_number(v, e)
  return v == e and mtype(v) == mtype(e) and (v ~= 0 or 1 / v == 1 / e)
end
function helpers.unchanged(reads, env)
  local n_env, i, n = reads[1], 2, reads.n
  for _ = 1, n_env do
    local v, e = env[reads[i]], reads[i + 1]
    if not rawequal(v, e) then return false end
    if type(v) == "number" and not same_number(v, e) then return false end
    i = i + 2
  end
  while i <= n do
    local t, len, count, gets = reads[i], reads[i + 1], reads[i + 2], reads[i + 3]
    i = i + 4
    local plain = getmetatable(t) == nil
    if len and (plain and #t or rawlen(t)) ~= len then return false end
    if count then
      local c = 0
      for _ in next, t do c = c + 1 end
      if c ~= count then return false end
    end
    for _ = 1, gets do
      local k, kind, e = reads[i], reads[i + 1], reads[i + 2]
      i = i + 3
      local v
      if plain then v = t[k] else v = rawget(t, k) end
      if kind == 1 then
        -- e is a string, boolean, function or nil: ~= cannot call a metamethod.
        if v ~= e then return false end
      elseif kind == 2 then
        if not rawequal(v, e) then return false end
      elseif kind == 3 then
        if not (type(v) == "number" and same_number(v, e)) then return false end
      elseif type(v) ~= "table" then
        return false
      end
    end
  end
  return true
end
-- The read of an effect axiom's value on LuaJIT (lua_host.rs, `FAST_READ`), whose JIT
-- compiles these loops but not the C API's calls: `snapshot` copies, before the axiom runs,
-- the n tuple tables of its prev list and their a terms into one list (each table followed by
-- its terms), the list m when given (an earlier copy: what lies beyond is not read);
-- `ours_prefix`, after it returned v (prev's own list, raw length len, no
-- metatable), walks v with next as raw_lua.rs's `read_ours` does and takes its leading
-- elements that are still, unchanged, tuple tables of prev: the key read + 1, a table of the
-- snapshot after the last one taken, no metatable, its keys exactly 1..a holding the terms
-- copied (raw equality, the same subtype and sign of zero). It returns the snapshot position
-- after the last one taken, whether that was the end of v, and the positions passed over (nil
-- when none; every other position before it was taken); raw_lua.rs goes on from there with
-- the C API.
local ok_new, new_table = pcall(require, "table.new")
if not ok_new or type(new_table) ~= "function" then new_table = nil end
-- With the JIT off (jit.off(), luajit -joff) these loops run in the interpreter, slower than
-- the C API: no snapshot then, and the C API reads the value.
local jit_status = type(jit) == "table" and type(jit.status) == "function" and jit.status or nil
function helpers.snapshot(list, n, a, m)
  if jit_status and not jit_status() then return nil end
  local stride = a + 1
  m = m or (new_table and new_table(n * stride, 0)) or {}
  if a == 1 then
    for p = 1, n do
      local t = rawget(list, p)
      m[2 * p - 1], m[2 * p] = t, rawget(t, 1)
    end
  else
    for p = 1, n do
      local t = rawget(list, p)
      local at = (p - 1) * stride + 1
      m[at] = t
      for j = 1, a do m[at + j] = rawget(t, j) end
    end
  end
  return m
end
function helpers.ours_prefix(v, m, n, a, len)
  local stride = a + 1
  local read, p, passed, held = 0, 1, nil, 0
  local k, t = next(v)
  while k ~= nil do
    if k ~= read + 1 or read >= len or type(t) ~= "table" then break end
    local q, at = p, (p - 1) * stride + 1
    while q <= n and not rawequal(m[at], t) do q, at = q + 1, at + stride end
    if q > n or getmetatable(t) ~= nil then break end
    if a == 1 then
      -- The usual one term, without the loop below (4 % of elevator(1000)'s instructions).
      local key, x = next(t)
      if key ~= 1 or next(t, 1) ~= nil then break end
      local e = m[at + 1]
      if not (rawequal(x, e) and same_number(x, e)) then break end
    else
      local count, key, x = 0, next(t)
      while key ~= nil do
        if type(key) ~= "number" or key < 1 or key > a or key % 1 ~= 0 then break end
        local e = m[at + key]
        if not (rawequal(x, e) and same_number(x, e)) then break end
        count = count + 1
        key, x = next(t, key)
      end
      if key ~= nil or count ~= a then break end
    end
    for r = p, q - 1 do
      held = held + 1
      if held == 1 then passed = {} end
      passed[held] = r
    end
    p, read = q + 1, read + 1
    k, t = next(v, k)
  end
  return p, k == nil, passed
end
-- How many arguments each of the axioms 1..n can see: its declared parameters, or -1 for
-- a vararg or C function (or when the debug library cannot tell).
local getinfo = debug and debug.getinfo
function helpers.visible_params(axioms, n)
  local counts = {}
  for i = 1, n do
    local f = axioms[i] -- an axiom function, or an action's name (a string)
    local info = getinfo and type(f) == "function" and getinfo(f, "u")
    if info and info.nparams and info.isvararg == false then
      counts[i] = info.nparams
    else
      counts[i] = -1
    end
  end
  return counts
end
return M, helpers
