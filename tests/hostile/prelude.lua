-- Helpers for tests/hostile.rs: run before every hostile test, after the backend registered
-- itself. Everything here reads tables raw and iteratively (no recursion), so that the
-- 10^5-deep inputs of the tests do not exhaust the Lua or C stack of the checks themselves.

local H = {}

-- The Lua 5.4 functions the scripts use, on Lua 5.1 and LuaJIT (`#` on a table is raw there).
table.unpack = table.unpack or unpack
rawlen = rawlen or function(t) return #t end
if not pcall(load, "return 1") or load("return 1") == nil then
  local load_function = load
  load = function(chunk, ...)
    if type(chunk) == "string" then return loadstring(chunk, ...) end
    return load_function(chunk, ...)
  end
end

-- A list with holes that every host sees: H.holes{a, H.NIL, b} is {a, nil, b} with a raw
-- length of 3 on every host. A constructor with a nil in it, or nil written into a list, can
-- give LuaJIT a length of 1; its table.new(n, 0) makes a list part of exactly n slots, whose
-- length is n while the last slot holds a value. Lua 5.1 and 5.4 size a constructor's list
-- part exactly, so there the holes are written into it.
local has_new, table_new = pcall(require, "table.new")
if not has_new or type(table_new) ~= "function" then table_new = nil end
H.NIL = setmetatable({}, {__tostring = function() return "H.NIL" end})
function H.holes(t)
  local n = rawlen(t)
  local list = t
  if table_new then
    list = table_new(n, 0)
    for i = 1, n do rawset(list, i, rawget(t, i)) end
  end
  for i = 1, n do
    if rawequal(rawget(list, i), H.NIL) then rawset(list, i, nil) end
  end
  assert(rawlen(list) == n, "H.holes: this host gives the list a length of " .. rawlen(list))
  return list
end

H.ELEVATOR_TRACE = "down(3) turnoff(3) open close up(5) turnoff(5) open close down(0) open"

-- The paper's elevator (SPEC §14), installed into E (default: the global table) with tables of
-- its own, so that a test may break its copy without touching the others.
function H.elevator(E)
  E = E or _G
  E.D_fluents = Set{"on", "currentFloor"}
  E.D_act = Set{"up", "down", "turnoff", "open", "close"}
  E.D_proc = Set{"proc_goFloor", "proc_serve", "proc_park", "proc_control"}

  E.on = {name = "on", arity = 1}
  E.on.initially = function() return {{"3"}, {"5"}} end
  E.on.turnoff = function(N, prev_val) return Retract({N}, prev_val) end

  E.currentFloor = {name = "currentFloor", arity = 1}
  E.currentFloor.initially = function() return {{"4"}} end
  E.currentFloor.up = function(N) return {{N}} end
  E.currentFloor.down = function(N) return {{N}} end

  local function current_floor(s)
    return tonumber(has_fval({"currentFloor", {nil}}, s)[1][1])
  end
  E.up = {name = "up", Poss = function(N, s) return current_floor(s) < tonumber(N) end}
  E.down = {name = "down", Poss = function(N, s) return current_floor(s) > tonumber(N) end}
  E.turnoff = {name = "turnoff", Poss = function(N, s) return has_fval({"on", {N}}, s) end}
  E.open = {name = "open", Poss = function() return true end}
  E.close = {name = "close", Poss = function() return true end}

  E.proc_goFloor = {name = "goFloor", {"N"},
    {{"#", {"#", {"?", {{"currentFloor", {"N"}}}}, {"up", {"N"}}}, {"down", {"N"}}}}}
  E.proc_serve = {name = "serve", {"N"},
    {{"proc_goFloor", {"N"}}, {"turnoff", {"N"}}, {"open", {}}, {"close", {}}}}
  E.proc_park = {name = "park", {},
    {{"if", {"currentFloor", {"0"}}, {"open"}, {{"down", {"0"}}, {"open"}}}}}
  E.proc_control = {name = "control", {},
    {{"while", {"some", {"n"}, {"on", {"n"}}}, {{"proc_serve", {"n"}}}}, {"proc_park"}}}
  return E
end

-- A fresh env holding its own elevator (library functions come from _G through __index, which
-- env may use: SPEC §15 rule 1), changed by tweak(E) when given.
function H.domain(tweak)
  local E = setmetatable({}, {__index = _G})
  H.elevator(E)
  if tweak then tweak(E) end
  return E
end

-- The trace notation of COMPATIBILITY.md item 15.
function H.trace(s)
  local parts = {}
  for i = 1, rawlen(s) do
    local action = rawget(s, i)
    local args = rawget(action, 2)
    local words = {}
    for j = 1, rawlen(args) do words[j] = tostring(rawget(args, j)) end
    parts[i] = #words > 0 and (rawget(action, 1) .. "(" .. table.concat(words, ",") .. ")")
      or rawget(action, 1)
  end
  return table.concat(parts, " ")
end

-- {{ Snapshots: a raw, iterative deep copy, and a comparison of a live value against it.

local function is_nan(v) return v ~= v end

-- A snapshot of v: { root = copy, map = {original -> copy}, mt = {original -> metatable} }.
-- Keys that are tables are copied too; metatables are recorded by identity, not copied.
function H.snapshot(v)
  local map, mts = {}, {}
  local function visit(x, work)
    if type(x) ~= "table" then return x end
    local c = map[x]
    if c == nil then
      c = {}
      map[x] = c
      mts[x] = getmetatable(x)
      work[#work + 1] = x
    end
    return c
  end
  local work = {}
  local root = visit(v, work)
  while #work > 0 do
    local t = work[#work]
    work[#work] = nil
    local c = map[t]
    for k, x in next, t do
      rawset(c, visit(k, work), visit(x, work))
    end
  end
  return {root = root, map = map, mt = mts, value = v}
end

-- Whether the live value snap.value still equals its snapshot: the same tables (by identity)
-- reachable in the same places, with the same contents and metatables. Returns true, or false
-- and a description of the first difference found.
function H.unchanged(snap)
  local map, mts = snap.map, snap.mt
  if type(snap.value) ~= "table" then return true end
  local seen = {}
  local work = {{snap.value, "input"}}
  while #work > 0 do
    local item = work[#work]
    work[#work] = nil
    local t, where = item[1], item[2]
    if not seen[t] then
      seen[t] = true
      local c = map[t]
      if c == nil then return false, where .. ": a table that was not there before" end
      if getmetatable(t) ~= mts[t] then return false, where .. ": metatable changed" end
      local n_live = 0
      for k, x in next, t do
        n_live = n_live + 1
        local ck = k
        if type(k) == "table" then
          ck = map[k]
          if ck == nil then return false, where .. ": a new table key" end
        end
        local cx = rawget(c, ck)
        -- Paths stop growing at 200 characters, so that deep inputs stay linear.
        local label = #where < 200 and (where .. "[" .. tostring(k) .. "]") or where
        if type(x) == "table" then
          if map[x] == nil or map[x] ~= cx then return false, label .. ": a different table" end
          work[#work + 1] = {x, label}
        elseif not (rawequal(x, cx) or (is_nan(x) and is_nan(cx))) then
          return false, label .. ": was " .. tostring(cx) .. ", is " .. tostring(x)
        end
      end
      local n_copy = 0
      for _ in next, c do n_copy = n_copy + 1 end
      if n_copy ~= n_live then
        return false, where .. ": had " .. n_copy .. " entries, has " .. n_live
      end
    end
  end
  return true
end

-- }}

-- {{ Expectations

local function pack(...) return {n = select("#", ...), ...} end

local function fail(label, text)
  error(label .. ": " .. text, 0)
end

-- Each hostile call is announced on stderr, which the parent shows only when a test fails:
-- after a crash, the last line names the call that crashed.
local function announce(label)
  if io and io.stderr then io.stderr:write("hostile call: ", label, "\n") io.stderr:flush() end
end
H.announce = announce

local function check_inputs(label, snaps)
  for i = 1, #snaps do
    local ok, why = H.unchanged(snaps[i])
    if not ok then fail(label, "argument #" .. i .. " was modified (" .. why .. ")") end
  end
end

-- The elevator still gives its trace (the state is usable after whatever came before).
function H.usable(label)
  label = label or "usable"
  local ok, s, failure = pcall(Do, {{"proc_control"}}, {})
  if not ok then fail(label, "the elevator raised afterwards: " .. tostring(s)) end
  if failure ~= false then fail(label, "the elevator failed afterwards") end
  local got = H.trace(s)
  if got ~= H.ELEVATOR_TRACE then fail(label, "the elevator gave '" .. got .. "' afterwards") end
end

-- Calls f(...), which must raise a string error reading `golog: ...` that contains every
-- string of needles (plain find), and must leave its table arguments unmodified; afterwards
-- the elevator must still work. Returns the message.
function H.fails(label, needles, f, ...)
  announce(label)
  if type(needles) == "string" then needles = {needles} end
  local args = pack(...)
  local snaps = {}
  for i = 1, args.n do snaps[i] = H.snapshot(args[i]) end
  local results = pack(pcall(f, table.unpack(args, 1, args.n)))
  if results[1] then
    local shown = {}
    for i = 2, results.n do
      local v = results[i]
      shown[#shown + 1] = (type(v) == "table" and rawget(v, 1) ~= nil and type(rawget(v, 1)) == "table")
        and ("{" .. H.trace(v) .. "}") or tostring(v)
    end
    fail(label, "expected an error, got success (" .. table.concat(shown, ", ") .. ")")
  end
  local e = results[2]
  if type(e) ~= "string" then
    fail(label, "the error value is a " .. type(e) .. " (" .. tostring(e) .. "), not a string")
  end
  if not e:find("golog: ", 1, true) then fail(label, "message lacks 'golog: ': " .. e) end
  if e:find("internal error", 1, true) or e:find("panic", 1, true) then
    fail(label, "internal error: " .. e)
  end
  for _, needle in ipairs(needles) do
    if not e:find(needle, 1, true) then
      fail(label, "message lacks '" .. needle .. "': " .. e)
    end
  end
  check_inputs(label, snaps)
  H.usable(label .. " (afterwards)")
  return e
end

-- Calls f(...), which must succeed and leave its table arguments unmodified; afterwards the
-- elevator must still work. Returns f's results.
function H.ok(label, f, ...)
  announce(label)
  local args = pack(...)
  local snaps = {}
  for i = 1, args.n do snaps[i] = H.snapshot(args[i]) end
  local results = pack(pcall(f, table.unpack(args, 1, args.n)))
  if not results[1] then fail(label, "expected success, got error: " .. tostring(results[2])) end
  check_inputs(label, snaps)
  H.usable(label .. " (afterwards)")
  return table.unpack(results, 2, results.n)
end

-- Calls f(...), which may succeed or raise; an error must be a `golog: ` string. Inputs must
-- stay unmodified and the state usable. For axioms whose misbehaviour makes the result
-- unspecified (SPEC §15 rule 22). Returns ok, results...
function H.survives(label, f, ...)
  announce(label)
  local args = pack(...)
  local snaps = {}
  for i = 1, args.n do snaps[i] = H.snapshot(args[i]) end
  local results = pack(pcall(f, table.unpack(args, 1, args.n)))
  if not results[1] then
    local e = results[2]
    if type(e) ~= "string" then fail(label, "the error value is a " .. type(e) .. ", not a string") end
    if not e:find("golog: ", 1, true) then fail(label, "message lacks 'golog: ': " .. e) end
    if e:find("internal error", 1, true) or e:find("panic", 1, true) then
      fail(label, "internal error: " .. e)
    end
  end
  check_inputs(label, snaps)
  H.usable(label .. " (afterwards)")
  return table.unpack(results, 1, results.n)
end

function H.eq(label, got, want)
  if got ~= want then
    fail(label, "expected " .. tostring(want) .. ", got " .. tostring(got))
  end
end

-- }}

-- {{ Builders

-- A table nested n deep: inner wrapped n times by wrap(t) (a function returning the new table).
function H.nest(n, inner, wrap)
  local t = inner
  for _ = 1, n do t = wrap(t) end
  return t
end

-- A list of n copies of v (or of v(i) when v is a function).
function H.list(n, v)
  local t = {}
  for i = 1, n do
    if type(v) == "function" then t[i] = v(i) else t[i] = v end
  end
  return t
end

-- A metatable whose every metamethod counts its calls in counter[name] (and behaves as the
-- most misleading value it can).
function H.spy(counter, extra)
  local function bump(name) counter[name] = (counter[name] or 0) + 1 end
  local mt = {
    __index = function(_, k)
      bump("__index")
      if k == 1 then return "open" end
      return {"open"}
    end,
    __newindex = function() bump("__newindex") end,
    __len = function() bump("__len") return 3 end,
    __pairs = function(t) bump("__pairs") return next, {}, nil end,
    __eq = function() bump("__eq") return true end,
    __lt = function() bump("__lt") return true end,
    __le = function() bump("__le") return true end,
    __call = function() bump("__call") return true end,
    __concat = function() bump("__concat") return "x" end,
    __tostring = function() bump("__tostring") return "spy" end,
  }
  for k, v in pairs(extra or {}) do mt[k] = v end
  return mt
end

function H.count(counter)
  local n = 0
  for _, c in pairs(counter) do n = n + c end
  return n
end

-- }}

return H
