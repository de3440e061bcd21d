-- golog.lua: the pure-Lua reference implementation of the golog table format.
--
-- In: programs, formulas and situations as the nested Lua tables of SPEC.md, and a domain
-- declared by the sets D_fluents, D_act, D_proc and the tables they name. Out: Do's situation
-- and failure flag, the executions of golog.solutions, holds, has_fval and the helpers.
--
-- This is the oracle the native backend is measured against, so it is written for obvious
-- correctness, not speed: each call reads and checks the domain and the program afresh
-- (lowering them into small tagged node tables), the search is an explicit machine with a
-- continuation list and a choice-point stack (so no Lua stack grows with an execution), and
-- a fluent's value is found by regression: its initial value folded through the effect
-- axioms of the history, oldest first, every time it is needed. Nothing is cached.
--
-- Invariant: no table the caller gave is written to (Retract excepted, by design).
--
-- Runs unchanged on Lua 5.1, Lua 5.4 and LuaJIT 2.1.

local type, next, ipairs, rawget, rawset, rawequal, tostring, error, pcall =
  type, next, ipairs, rawget, rawset, rawequal, tostring, error, pcall
local setmetatable, getmetatable = setmetatable, getmetatable
local string_format, table_concat, table_sort = string.format, table.concat, table.sort
local coroutine_create, coroutine_resume, coroutine_yield, coroutine_status =
  coroutine.create, coroutine.resume, coroutine.yield, coroutine.status
local math_floor, math_huge = math.floor, math.huge
local unpack = table.unpack or unpack -- luacheck: ignore
-- On Lua 5.1 and LuaJIT, `#` on a table ignores __len, so it is the raw length.
local rawlen = rawlen or function(t) return #t end -- luacheck: ignore
local GLOBALS = _G

local M = {}
M.version = "0.1.0"
M.backend = "reference"

local MAX_NESTING = 200 -- SPEC §15 rule 4
local MAX_ARGS = 200
local DEFAULT_MAX_DEPTH = 1000

local STATEMENT_KEYWORDS = { ["?"] = true, ["#"] = true, ["if"] = true, ["while"] = true,
  ["star"] = true, ["pi"] = true }
local FORMULA_KEYWORDS = { ["and"] = true, ["or"] = true, ["not"] = true, ["implies"] = true,
  ["some"] = true, ["all"] = true, ["="] = true, ["~="] = true, ["<"] = true, ["<="] = true,
  [">"] = true, [">="] = true }
local COMPARISONS = { ["="] = true, ["~="] = true, ["<"] = true, ["<="] = true, [">"] = true,
  [">="] = true }
local RESERVED_FIELDS = { name = true, arity = true, initially = true }

-- {====================================================================
-- Errors
-- =====================================================================
-- Inside the interpreter an error is a GologError object; the public functions turn it into
-- a string with the caller's position (error(msg, 2)).

local GologError = {}
GologError.__index = GologError
GologError.__tostring = function(e) return e.msg end

local function raise(msg)
  error(setmetatable({ msg = "golog: " .. msg }, GologError), 0)
end

local function raise_at(path, fmt, ...)
  raise(path .. ": " .. string_format(fmt, ...))
end

-- tostring that cannot raise: an error object's __tostring may itself raise or return a
-- non-string.
local function safe_tostring(v)
  -- A string as it is: calling tostring could itself run out of memory on a host without an
  -- emergency collection (Lua 5.1), and Lua's own "not enough memory" is a string.
  if type(v) == "string" then return v end
  local ok, text = pcall(tostring, v)
  if ok and type(text) == "string" then return text end
  return "(an error object of type " .. type(v) .. ")"
end

-- Turns anything caught at the API edge into the message to raise.
local function message_of(e)
  if getmetatable(e) == GologError then return e.msg end
  local text = safe_tostring(e)
  if text:find("stack overflow", 1, true) then return "golog: host stack exhausted" end
  if text:find("not enough memory", 1, true) then return "golog: not enough memory" end
  return "golog: internal error: " .. text
end

-- Raises a caught error again, positioned at the caller of the public function that called
-- this one (level 1 is this function, 2 the public function, 3 its caller).
local function rethrow(e)
  error(message_of(e), 3)
end

local function describe(v)
  if v ~= v then return "NaN" end
  return type(v)
end

local function is_term(v)
  local t = type(v)
  return t == "string" or t == "boolean" or (t == "number" and v == v)
end

local function is_integer_number(v)
  return type(v) == "number" and v == v and v ~= math_huge and v ~= -math_huge
    and math_floor(v) == v
end

-- How an axiom call is named in messages: `on.turnoff(3)`, `turnoff.Poss(3)`, `on.initially()`.
local function format_call(owner, field, args)
  local parts = {}
  for i = 1, #args do parts[i] = tostring(args[i]) end
  return owner .. "." .. field .. "(" .. table_concat(parts, ",") .. ")"
end

-- }====================================================================

-- {====================================================================
-- Reading tables raw (SPEC §15 rules 1 and 2)
-- =====================================================================

-- The elements 1..n of a list, n its raw length; a nil among them is an error.
local function read_list(t, path)
  local n = rawlen(t)
  local items = {}
  for i = 1, n do
    local v = rawget(t, i)
    if v == nil then raise_at(path .. "[" .. i .. "]", "nil in a list") end
    items[i] = v
  end
  return items, n
end

-- A list of distinct strings: procedure parameters (may be empty) or quantified variables.
local function read_names(t, path, what, allow_empty, depth)
  if type(t) ~= "table" then
    raise_at(path, "%s must be a list of names, got %s", what, describe(t))
  end
  if depth > MAX_NESTING then
    raise_at(path, "tables nest more than %d deep", MAX_NESTING)
  end
  local names, n = read_list(t, path)
  if n == 0 and not allow_empty then raise_at(path, "%s must not be empty", what) end
  if n > MAX_ARGS then raise_at(path, "more than %d %s", MAX_ARGS, what) end
  local seen = {}
  for i = 1, n do
    local name = names[i]
    if type(name) ~= "string" then
      raise_at(path .. "[" .. i .. "]", "%s must be strings, got %s", what, describe(name))
    end
    if seen[name] then raise_at(path .. "[" .. i .. "]", "'%s' occurs twice in %s", name, what) end
    seen[name] = true
  end
  return names
end

-- }====================================================================

-- {====================================================================
-- Fluent values (SPEC §4, §15 rule 21)
-- =====================================================================
-- A value is held as a fresh list of fresh tuple tables without duplicates (arity >= 1), or
-- as true/false (arity 0). normalize checks a value as given by the domain and builds that.

local function normalize(value, arity, where)
  if arity == 0 then
    if value == nil or value == false then return false end
    if value == true then return true end
    raise(string_format("%s: value must be true, false or nil, got %s", where, describe(value)))
  end
  if value == nil or value == false then return {} end
  if type(value) ~= "table" then
    raise(string_format("%s: value must be a list of tuples, got %s", where, describe(value)))
  end
  -- seen: the tuples kept so far, as a tree of tables keyed by their terms in order (a
  -- term is a string, a boolean or a number other than NaN, so it can be a key, and two terms
  -- are the same key exactly when they are raw-equal); a linear scan of `result` made
  -- normalizing n tuples take n^2 / 2 comparisons.
  local result, n_result, seen = {}, 0, {}
  local n = rawlen(value)
  for i = 1, n do
    local tuple = rawget(value, i)
    local tuple_path = string_format("%s[%d]", where, i)
    if type(tuple) ~= "table" then
      raise(string_format("%s: a tuple must be a table, got %s", tuple_path, describe(tuple)))
    end
    if rawlen(tuple) ~= arity then
      raise(string_format("%s: tuple has %d elements, arity is %d", tuple_path, rawlen(tuple), arity))
    end
    local copy = {}
    for j = 1, arity do
      local term = rawget(tuple, j)
      if not is_term(term) then
        raise(string_format("%s[%d]: not a term (%s)", tuple_path, j, describe(term)))
      end
      copy[j] = term
    end
    local node = seen
    for j = 1, arity - 1 do
      local child = node[copy[j]]
      if child == nil then
        child = {}
        node[copy[j]] = child
      end
      node = child
    end
    if not node[copy[arity]] then
      node[copy[arity]] = true
      n_result = n_result + 1
      result[n_result] = copy
    end
  end
  return result
end

-- A new copy of a normalized value: what an effect axiom receives as `prev`.
local function copy_value(value, arity)
  if arity == 0 then return value end
  local result = {}
  for i = 1, #value do
    local tuple, copy = value[i], {}
    for j = 1, arity do copy[j] = tuple[j] end
    result[i] = copy
  end
  return result
end

-- }====================================================================

-- {====================================================================
-- Calling the domain's axioms
-- =====================================================================
-- Every call of Poss, initially or an effect axiom goes through call_axiom: it marks that an
-- axiom runs (so Do inside it is refused, SPEC §15 rule 23), makes the env of the Do call
-- the default for holds/has_fval inside it (rule 24), and prefixes an error with its origin.

local axiom_depth = 0
local axiom_env = nil -- the env of the Do/solutions whose axiom runs, or nil
-- The situation table the innermost running axiom was handed, with what it stands for:
-- { s = table, node = situation node, domain = the running call's domain }, or nil. A
-- holds/has_fval on that very table answers in that domain (the call's snapshot, rule 28),
-- as the native backend does.
local axiom_situation = nil

-- Nothing between the depth's increment and its decrement allocates (the axiom's one result
-- goes into a local, not a table), except the call of pcall itself, which may need Lua's
-- stack to grow: memory running out there raises before pcall protects anything, with the
-- depth raised, and `protect` below puts it back.
-- axiom_origin: the axiom running innermost, for `protect`'s message when it yields.
local axiom_origin = nil
local function call_axiom(origin, env, situation, fn, ...)
  local saved_env, saved_origin, saved_situation = axiom_env, axiom_origin, axiom_situation
  axiom_depth = axiom_depth + 1
  if env ~= nil then axiom_env = env end
  axiom_origin, axiom_situation = origin, situation
  local ok, result = pcall(fn, ...)
  axiom_depth = axiom_depth - 1
  axiom_env, axiom_origin, axiom_situation = saved_env, saved_origin, saved_situation
  if not ok then
    local text = getmetatable(result) == GologError and result.msg or safe_tostring(result)
    raise(origin .. ": " .. text)
  end
  return result
end

-- }====================================================================

-- {====================================================================
-- The domain (SPEC §2, §4, §5, §6)
-- =====================================================================
-- read_domain gives { env, fluents = {name -> decl}, actions = {name -> decl},
-- procs = {name -> decl}, kind = {name -> "fluent" | "action" | "proc"} }.
-- A fluent decl: { name, arity, initially_fn | initially_value, effects = {action -> fn} }.
-- An action decl: { name, poss }. A proc decl: { name, params, body_table, body (lowered) }.

local SET_NAMES = { "D_fluents", "D_act", "D_proc" }
local KIND_OF_SET = { D_fluents = "fluent", D_act = "action", D_proc = "proc" }

local function read_set(env, set_name)
  local set = env[set_name]
  if set == nil then return {} end
  if type(set) ~= "table" then
    raise_at(set_name, "must be a set of names (a table), got %s", describe(set))
  end
  local names = {}
  for key, value in next, set do
    if type(key) ~= "string" then
      raise_at(set_name .. "[" .. tostring(key) .. "]",
        "a name must be a string, got %s (build sets with Set{...})", describe(key))
    end
    if value ~= true then
      raise_at(set_name .. "." .. key, "a set's value must be true, got %s", describe(value))
    end
    names[#names + 1] = key
  end
  table_sort(names)
  return names
end

local function declared_table(env, set_name, name)
  local path = set_name .. "." .. name
  if STATEMENT_KEYWORDS[name] or FORMULA_KEYWORDS[name] then
    raise_at(path, "'%s' is a keyword and cannot be declared", name)
  end
  local t = env[name]
  if t == nil then raise_at(path, "no table named '%s'", name) end
  if type(t) ~= "table" then raise_at(path, "'%s' must be a table, got %s", name, describe(t)) end
  return t, path
end

-- A fluent declaration. effect_actions lists the action names whose fields are checked.
local function read_fluent(env, name, effect_actions)
  local t, path = declared_table(env, "D_fluents", name)
  local arity = rawget(t, "arity")
  if not is_integer_number(arity) or arity < 0 or arity > MAX_NESTING then
    raise_at(path, "arity must be an integer from 0 to %d, got %s", MAX_NESTING,
      type(arity) == "number" and tostring(arity) or describe(arity))
  end
  arity = math_floor(arity)
  local initially = rawget(t, "initially")
  if initially == nil then raise_at(path, "missing initially") end
  local decl = { name = name, arity = arity, effects = {} }
  if type(initially) == "function" then
    decl.initially_fn = initially
  else
    -- A value given directly is checked now, but its error is raised only when the value
    -- is needed (SPEC §15 rule 20); the check also takes the snapshot (rule 28).
    local ok, value = pcall(normalize, initially, arity, "fluent " .. name .. ": value")
    decl.initially_value, decl.initially_ok = value, ok
  end
  for _, action in ipairs(effect_actions) do
    local effect = rawget(t, action)
    if effect ~= nil then
      if type(effect) ~= "function" then
        raise_at(path, "effect axiom '%s' is not a function (%s)", action, describe(effect))
      end
      decl.effects[action] = effect
    end
  end
  return decl
end

local function read_action(env, name)
  local t, path = declared_table(env, "D_act", name)
  if RESERVED_FIELDS[name] then
    raise_at(path, "reserved name (name, arity and initially are fluent fields)")
  end
  local poss = rawget(t, "Poss")
  if poss == nil then raise_at(path, "missing Poss") end
  if type(poss) ~= "function" then raise_at(path, "Poss must be a function, got %s", describe(poss)) end
  return { name = name, poss = poss }
end

local function read_proc(env, name)
  local t, path = declared_table(env, "D_proc", name)
  local params_table = rawget(t, 1)
  if params_table == nil then raise_at(path .. "[1]", "missing parameter list") end
  local params = read_names(params_table, path .. "[1]", "parameters", true, 1)
  local body = rawget(t, 2)
  if body == nil then raise_at(path .. "[2]", "missing body") end
  for key in next, t do
    if type(key) == "number" and key >= 3 and math_floor(key) == key then
      raise_at(path .. "[" .. tostring(key) .. "]", "a procedure table holds only {params, body}")
    end
  end
  return { name = name, params = params, body_table = body, body_path = path .. "[2]" }
end

-- The whole domain of env, every declaration checked (SPEC §15 rule 11 order: sets, then
-- names in byte order within each set).
local function read_domain(env)
  local domain = { env = env, fluents = {}, actions = {}, procs = {}, kind = {} }
  local names_of = {}
  for _, set_name in ipairs(SET_NAMES) do
    names_of[set_name] = read_set(env, set_name)
    for _, name in ipairs(names_of[set_name]) do
      local other = domain.kind[name]
      if other then
        raise_at(set_name .. "." .. name, "'%s' is declared twice (also %s %s)", name,
          other == "action" and "an" or "a", other)
      end
      domain.kind[name] = KIND_OF_SET[set_name]
    end
  end
  for _, name in ipairs(names_of.D_fluents) do
    domain.fluents[name] = read_fluent(env, name, names_of.D_act)
  end
  for _, name in ipairs(names_of.D_act) do
    domain.actions[name] = read_action(env, name)
  end
  for _, name in ipairs(names_of.D_proc) do
    domain.procs[name] = read_proc(env, name)
  end
  domain.proc_names = names_of.D_proc
  return domain
end

-- The partial domain that holds and has_fval use: only the fluents and actions they name are
-- read (SPEC §15 rule 24), on demand.
local function lazy_domain(env)
  local domain = { env = env, fluents = {}, actions = {}, procs = {}, kind = {}, lazy = true }
  domain.effect_actions = {}
  return domain
end

local function set_has(env, set_name, name)
  local set = env[set_name]
  if set == nil then return false end
  if type(set) ~= "table" then
    raise_at(set_name, "must be a set of names (a table), got %s", describe(set))
  end
  local value = rawget(set, name)
  if value == nil then return false end
  if value ~= true then
    raise_at(set_name .. "." .. name, "a set's value must be true, got %s", describe(value))
  end
  return true
end

local function domain_fluent(domain, name)
  if not domain.lazy then return domain.fluents[name] end
  local decl = domain.fluents[name]
  if decl == nil and set_has(domain.env, "D_fluents", name) then
    decl = read_fluent(domain.env, name, domain.effect_actions)
    domain.fluents[name] = decl
  end
  return decl
end

local function domain_action(domain, name)
  if not domain.lazy then return domain.actions[name] end
  local decl = domain.actions[name]
  if decl == nil and set_has(domain.env, "D_act", name) then
    decl = read_action(domain.env, name)
    domain.actions[name] = decl
    domain.effect_actions[#domain.effect_actions + 1] = name
  end
  return decl
end

-- What a name is, for messages about unknown names.
local function kind_of(domain, name)
  if not domain.lazy then return domain.kind[name] end
  for _, set_name in ipairs(SET_NAMES) do
    local set = domain.env[set_name]
    if type(set) == "table" and rawget(set, name) == true then return KIND_OF_SET[set_name] end
  end
  return nil
end

-- }====================================================================

-- {====================================================================
-- Situations (SPEC §9, §15 rule 11)
-- =====================================================================
-- A situation is a node { parent, name, args, len }; the root S0 has len 0. Branches of the
-- search share their common prefix.

local function new_root()
  return { len = 0 }
end

local function extend(node, name, args)
  return { parent = node, name = name, args = args, len = node.len + 1 }
end

-- The actions from S0 to node, oldest first.
local function history(node)
  local actions = {}
  while node.parent do
    actions[node.len] = node
    node = node.parent
  end
  return actions
end

-- A new situation table laid out like Do's result.
local function situation_table(node)
  local actions, result = history(node), {}
  for i = 1, #actions do
    local args = {}
    for j = 1, #actions[i].args do args[j] = actions[i].args[j] end
    result[i] = { actions[i].name, args }
  end
  return result
end

-- Reads a situation table given by the caller into nodes.
local function read_situation(s, domain, path)
  local node = new_root()
  if s == nil then return node end
  local items, n = read_list(s, path)
  for i = 1, n do
    local item, item_path = items[i], path .. "[" .. i .. "]"
    if type(item) ~= "table" then
      raise_at(item_path, "an action must be a table {name, args}, got %s", describe(item))
    end
    local len = rawlen(item)
    if len < 1 or len > 2 then
      raise_at(item_path, "an action is {name} or {name, args}, got %d elements", len)
    end
    local name = rawget(item, 1)
    if type(name) ~= "string" then
      raise_at(item_path .. "[1]", "an action name must be a string, got %s", describe(name))
    end
    if not domain_action(domain, name) then
      raise_at(item_path .. "[1]", "unknown action '%s' (not in D_act)", name)
    end
    local args = {}
    local args_table = rawget(item, 2)
    if args_table ~= nil then
      if type(args_table) ~= "table" then
        raise_at(item_path .. "[2]", "arguments must be a list, got %s", describe(args_table))
      end
      local values, count = read_list(args_table, item_path .. "[2]")
      if count > MAX_ARGS then raise_at(item_path .. "[2]", "more than %d arguments", MAX_ARGS) end
      for j = 1, count do
        if not is_term(values[j]) then
          raise_at(item_path .. "[2][" .. j .. "]", "not a term (%s)", describe(values[j]))
        end
        args[j] = values[j]
      end
    end
    node = extend(node, name, args)
  end
  return node
end

-- }====================================================================

-- {====================================================================
-- Fluent values by regression (SPEC §4)
-- =====================================================================

local function initial_value(decl, env)
  if decl.initially_fn then
    local value = call_axiom(format_call(decl.name, "initially", {}), env, nil, decl.initially_fn)
    return normalize(value, decl.arity, "fluent " .. decl.name .. ": value")
  end
  if not decl.initially_ok then error(decl.initially_value, 0) end
  return copy_value(decl.initially_value, decl.arity)
end

-- The value of a fluent in the situation `node`: initially, folded through the effect axioms
-- of the actions since S0, oldest first. Each effect axiom gets a fresh `prev` and the
-- situation before its action, as a table built up along the fold.
local function fluent_value(decl, node, env, domain)
  local value = initial_value(decl, env)
  local actions = history(node)
  local before = {}
  for i = 1, #actions do
    local action = actions[i]
    local effect = decl.effects[action.name]
    if effect then
      local n = #action.args
      local call_args = {}
      for j = 1, n do call_args[j] = action.args[j] end
      call_args[n + 1] = copy_value(value, decl.arity)
      call_args[n + 2] = before
      local origin = format_call(decl.name, action.name, action.args)
      local handed = { s = before, node = action.parent, domain = domain }
      local result = call_axiom(origin, env, handed, effect, unpack(call_args, 1, n + 2))
      value = normalize(result, decl.arity,
        "fluent " .. decl.name .. ": value returned by " .. origin)
    end
    local args = {}
    for j = 1, #action.args do args[j] = action.args[j] end
    -- A raw write: the effect axiom just handed `before` may have set a metatable on it
    -- (rule 22).
    rawset(before, i, { action.name, args })
  end
  return value
end

-- }====================================================================

-- {====================================================================
-- Lowering: program and formula tables into checked nodes (SPEC §7, §8, §11, §15)
-- =====================================================================
-- A scope context maps each visible variable to "bound" or "unbound" (unbound only while a
-- quantifier's or pi's formula is being checked). Lowering a formula returns its node and the
-- variables it newly binds. Results are memoized per (table, role, context, depth), so a
-- shared table is lowered once per context and lowering is linear in the distinct tables.
--
-- Nodes: statements { tag = "seq" | "act" | "call" | "test" | "choice" | "if" | "while" |
-- "star" | "pi", path, ... }; formulas { tag = "const" | "atom" | "and" | "or" | "not" |
-- "implies" | "some" | "all" | "cmp", path, ... }; terms { var = name } or { const = value }.

local UNBOUND = setmetatable({}, { __tostring = function() return "<unbound>" end })

local function new_context(vars)
  local keys = {}
  for name, status in next, vars do keys[#keys + 1] = name .. (status and "=b" or "=u") end
  table_sort(keys)
  return { vars = vars, signature = table_concat(keys, "\0") }
end

-- vars: name -> true (bound) / false (unbound).
local function context_with(context, names, bound)
  local vars = {}
  for name, status in next, context.vars do vars[name] = status end
  for _, name in ipairs(names) do vars[name] = bound end
  return new_context(vars)
end

local function context_binding(context, newly_bound)
  if next(newly_bound) == nil then return context end
  local names = {}
  for name in next, newly_bound do names[#names + 1] = name end
  return context_with(context, names, true)
end

local function sorted_keys(set)
  local keys = {}
  for k in next, set do keys[#keys + 1] = k end
  table_sort(keys)
  return keys
end

local Lowerer = {}
Lowerer.__index = Lowerer

local function new_lowerer(domain)
  return setmetatable({ domain = domain, memo = {}, in_progress = {} }, Lowerer)
end

-- Enters a table: cycle and depth checks, memo lookup. Returns the memo key and the memoized
-- result, if any.
function Lowerer:enter(t, role, context, path, depth)
  if self.in_progress[t] then raise_at(path, "cycle: a table contains itself") end
  if depth > MAX_NESTING then raise_at(path, "tables nest more than %d deep", MAX_NESTING) end
  local key = role .. "@" .. depth .. "@" .. context.signature
  local by_key = self.memo[t]
  if by_key and by_key[key] then return key, by_key[key] end
  return key, nil
end

function Lowerer:remember(t, key, result)
  local by_key = self.memo[t]
  if not by_key then by_key = {}; self.memo[t] = by_key end
  by_key[key] = result
  return result
end

function Lowerer:term(value, context, path, purpose)
  if type(value) == "string" then
    local status = context.vars[value]
    if status ~= nil then
      if status == false and purpose ~= "binding" then
        raise_at(path, "unbound variable '%s'", value)
      end
      return { var = value }
    end
  end
  if not is_term(value) then raise_at(path, "not a term (%s)", describe(value)) end
  return { const = value }
end

-- An argument list {t1, ..., tn}.
function Lowerer:terms(t, context, path, depth, purpose)
  if type(t) ~= "table" then raise_at(path, "arguments must be a list, got %s", describe(t)) end
  if self.in_progress[t] then raise_at(path, "cycle: a table contains itself") end
  if depth > MAX_NESTING then raise_at(path, "tables nest more than %d deep", MAX_NESTING) end
  local values, n = read_list(t, path)
  if n > MAX_ARGS then raise_at(path, "more than %d arguments", MAX_ARGS) end
  local terms = {}
  for i = 1, n do terms[i] = self:term(values[i], context, path .. "[" .. i .. "]", purpose) end
  return terms
end

-- A program or a statement (SPEC §8: which one a table is).
function Lowerer:body(t, context, path, depth)
  if type(t) ~= "table" then
    raise_at(path, "a program or statement must be a table, got %s", describe(t))
  end
  local first = rawget(t, 1)
  if type(first) == "string" then return self:statement(t, context, path, depth) end
  if type(first) == "table" or (first == nil and rawlen(t) == 0) then
    return self:program(t, context, path, depth)
  end
  if first == nil then raise_at(path .. "[1]", "nil in a list") end
  raise_at(path, "a statement must start with a name, got %s", describe(first))
end

function Lowerer:program(t, context, path, depth)
  local key, done = self:enter(t, "body", context, path, depth)
  if done then return done end
  self.in_progress[t] = true
  local items, n = read_list(t, path)
  local nodes = {}
  for i = 1, n do
    local item_path = path .. "[" .. i .. "]"
    if type(items[i]) ~= "table" then
      raise_at(item_path, "a statement must be a table, got %s", describe(items[i]))
    end
    nodes[i] = self:body(items[i], context, item_path, depth + 1)
  end
  self.in_progress[t] = nil
  return self:remember(t, key, { tag = "seq", items = nodes, path = path })
end

local function expect_length(t, path, low, high, shape)
  local n = rawlen(t)
  for i = 1, n do
    if rawget(t, i) == nil then raise_at(path .. "[" .. i .. "]", "nil in a list") end
  end
  if n < low or n > high then raise_at(path, "%s, got %d elements", shape, n) end
  return n
end

function Lowerer:statement(t, context, path, depth)
  local key, done = self:enter(t, "body", context, path, depth)
  if done then return done end
  self.in_progress[t] = true
  local head = rawget(t, 1)
  local node
  if head == "?" then
    expect_length(t, path, 2, 2, "a test is {\"?\", formula}")
    local formula = self:condition(rawget(t, 2), context, path .. "[2]", depth + 1)
    node = { tag = "test", formula = formula }
  elseif head == "#" then
    local n = expect_length(t, path, 1, math_huge, "a choice is {\"#\", d1, ..., dn}")
    local branches = {}
    for i = 2, n do
      branches[i - 1] = self:body(rawget(t, i), context, path .. "[" .. i .. "]", depth + 1)
    end
    node = { tag = "choice", branches = branches }
  elseif head == "if" or head == "while" then
    local n
    if head == "if" then
      n = expect_length(t, path, 3, 4, "an if is {\"if\", f, d1[, d2]}")
    else
      n = expect_length(t, path, 3, 3, "a while is {\"while\", f, d}")
    end
    local cond, body_context = self:witness_condition(rawget(t, 2), context, path .. "[2]", depth + 1)
    node = { tag = head, cond = cond,
      body = self:body(rawget(t, 3), body_context, path .. "[3]", depth + 1) }
    if n == 4 then node.else_body = self:body(rawget(t, 4), context, path .. "[4]", depth + 1) end
  elseif head == "star" then
    expect_length(t, path, 2, 2, "a star is {\"star\", d}")
    node = { tag = "star", body = self:body(rawget(t, 2), context, path .. "[2]", depth + 1) }
  elseif head == "pi" then
    expect_length(t, path, 3, 3, "a pi is {\"pi\", {vars}, d}")
    local vars = read_names(rawget(t, 2), path .. "[2]", "pi variables", false, depth + 1)
    node = self:pi(vars, rawget(t, 3), context, path .. "[3]", depth + 1)
  elseif FORMULA_KEYWORDS[head] then
    raise_at(path, "unknown statement '%s' (a formula keyword)", head)
  else
    local kind = kind_of(self.domain, head)
    if kind ~= "action" and kind ~= "proc" then
      local why = kind == "fluent" and "a fluent, not an action or procedure"
        or "not in D_act or D_proc"
      raise_at(path, "unknown statement '%s' (%s)", head, why)
    end
    local n = expect_length(t, path, 1, 2, "an action or call is {name, {args}} or {name}")
    local args = {}
    if n == 2 then args = self:terms(rawget(t, 2), context, path .. "[2]", depth + 1) end
    if kind == "proc" then
      local decl = self.domain.procs[head]
      if #args ~= #decl.params then
        raise_at(path, "procedure '%s' takes %d argument%s, got %d", head, #decl.params,
          #decl.params == 1 and "" or "s", #args)
      end
      node = { tag = "call", name = head, args = args }
    else
      node = { tag = "act", name = head, args = args }
    end
  end
  node.path = path
  self.in_progress[t] = nil
  return self:remember(t, key, node)
end

-- pi's body: its leading test, found by descending into first elements (SPEC §15 rule 19),
-- binds the pi variables; what follows the test runs after it. The node keeps the test's
-- formula and `rest`, the statements after the test, innermost first.
function Lowerer:pi(vars, d, context, path, depth)
  local test_context = context_with(context, vars, false)
  local after_context = context_with(context, vars, true)
  local rest = {}
  local levels = {}
  local t, t_path, t_depth = d, path, depth
  while true do
    if type(t) ~= "table" then
      raise_at(t_path, "a program or statement must be a table, got %s", describe(t))
    end
    if self.in_progress[t] then raise_at(t_path, "cycle: a table contains itself") end
    if t_depth > MAX_NESTING then raise_at(t_path, "tables nest more than %d deep", MAX_NESTING) end
    local first = rawget(t, 1)
    if type(first) == "table" then
      levels[#levels + 1] = { t = t, path = t_path, depth = t_depth }
      self.in_progress[t] = true
      t, t_path, t_depth = first, t_path .. "[1]", t_depth + 1
    elseif first == "?" then
      break
    else
      raise_at(t_path, "pi's body must start with a test that binds %s", table_concat(vars, ", "))
    end
  end
  expect_length(t, t_path, 2, 2, "a test is {\"?\", formula}")
  self.in_progress[t] = true
  local formula, bound = self:condition_binding(rawget(t, 2), test_context, t_path .. "[2]", t_depth + 1)
  self.in_progress[t] = nil
  for _, name in ipairs(vars) do
    if not bound[name] then
      raise_at(t_path, "pi variable '%s' is not bound by the leading test", name)
    end
  end
  -- The statements after the test, innermost program first.
  for level = #levels, 1, -1 do
    local info = levels[level]
    local items, n = read_list(info.t, info.path)
    for i = 2, n do
      local item_path = info.path .. "[" .. i .. "]"
      if type(items[i]) ~= "table" then
        raise_at(item_path, "a statement must be a table, got %s", describe(items[i]))
      end
      rest[#rest + 1] = self:body(items[i], after_context, item_path, info.depth + 1)
    end
    self.in_progress[info.t] = nil
  end
  return { tag = "pi", vars = vars, formula = formula,
    rest = { tag = "seq", items = rest, path = path } }
end

-- What `?` accepts: a formula, or a list of formulas read as their conjunction (SPEC §8,
-- §15 rule 10). Returns the node and the set of variables it newly binds.
function Lowerer:condition_binding(x, context, path, depth)
  if type(x) == "boolean" then return { tag = "const", value = x, path = path }, {} end
  if type(x) ~= "table" then
    raise_at(path, "a formula or a list of formulas expected, got %s", describe(x))
  end
  if type(rawget(x, 1)) == "string" then return self:formula(x, context, path, depth) end
  local key, done = self:enter(x, "cond", context, path, depth)
  if done then return done[1], done[2] end
  self.in_progress[x] = true
  local items, n = read_list(x, path)
  local parts, bound, part_context = {}, {}, context
  for i = 1, n do
    local part, newly = self:formula(items[i], part_context, path .. "[" .. i .. "]", depth + 1)
    parts[i] = part
    for name in next, newly do bound[name] = true end
    part_context = context_binding(part_context, newly)
  end
  self.in_progress[x] = nil
  local node = { tag = "and", parts = parts, path = path }
  self:remember(x, key, { node, bound })
  return node, bound
end

-- A condition of a test (binds nothing: every visible variable is bound in statements).
function Lowerer:condition(x, context, path, depth)
  local node, bound = self:condition_binding(x, context, path, depth)
  local name = next(bound)
  if name then raise_at(path, "unbound variable '%s'", name) end
  return node
end

-- An if/while condition: a single `some` formula binds its variables in the body (SPEC §8).
-- Returns the condition node and the context of the body.
function Lowerer:witness_condition(x, context, path, depth)
  local node = self:condition(x, context, path, depth)
  if node.tag == "some" then
    return node, context_with(context, node.vars, true)
  end
  return node, context
end

local function require_bound(newly, path, why)
  local names = sorted_keys(newly)
  if names[1] then raise_at(path, "unbound variable '%s' (%s)", names[1], why) end
end

function Lowerer:formula(x, context, path, depth)
  if type(x) == "boolean" then return { tag = "const", value = x, path = path }, {} end
  if type(x) ~= "table" then
    raise_at(path, "a formula must be a table or a boolean, got %s", describe(x))
  end
  local key, done = self:enter(x, "formula", context, path, depth)
  if done then return done[1], done[2] end
  self.in_progress[x] = true
  local head = rawget(x, 1)
  local node, bound
  if type(head) ~= "string" then
    raise_at(path, "a formula must start with a keyword or a fluent name, got %s", describe(head))
  elseif head == "and" or head == "or" then
    local n = expect_length(x, path, 1, math_huge, "and/or is {op, f1, ..., fn}")
    local parts = {}
    if head == "and" then
      bound = {}
      local part_context = context
      for i = 2, n do
        local part, newly = self:formula(rawget(x, i), part_context, path .. "[" .. i .. "]", depth + 1)
        parts[i - 1] = part
        for name in next, newly do bound[name] = true end
        part_context = context_binding(part_context, newly)
      end
    else
      for i = 2, n do
        local part, newly = self:formula(rawget(x, i), context, path .. "[" .. i .. "]", depth + 1)
        parts[i - 1] = part
        if bound == nil then
          bound = newly
        else
          local a, b = table_concat(sorted_keys(bound), ", "), table_concat(sorted_keys(newly), ", ")
          if a ~= b then
            raise_at(path, "every part of an or must bind the same variables ({%s} in part 1, {%s} in part %d)",
              a, b, i - 1)
          end
        end
      end
      bound = bound or {}
    end
    node = { tag = head, parts = parts, ground = next(bound) == nil }
  elseif head == "not" then
    expect_length(x, path, 2, 2, "a not is {\"not\", f}")
    local f, newly = self:formula(rawget(x, 2), context, path .. "[2]", depth + 1)
    require_bound(newly, path, "not needs its variables bound")
    node, bound = { tag = "not", f = f }, {}
  elseif head == "implies" then
    expect_length(x, path, 3, 3, "an implies is {\"implies\", f, g}")
    local f, newly_f = self:formula(rawget(x, 2), context, path .. "[2]", depth + 1)
    require_bound(newly_f, path, "implies needs its variables bound")
    local g, newly_g = self:formula(rawget(x, 3), context, path .. "[3]", depth + 1)
    require_bound(newly_g, path, "implies needs its variables bound")
    node, bound = { tag = "implies", f = f, g = g }, {}
  elseif head == "some" or head == "all" then
    expect_length(x, path, 3, 3, head .. " is {\"" .. head .. "\", {vars}, f}")
    local vars = read_names(rawget(x, 2), path .. "[2]", head .. " variables", false, depth + 1)
    local inner = context_with(context, vars, false)
    local body_path = path .. "[3]"
    local f_table = rawget(x, 3)
    local f, g, newly
    if head == "some" then
      f, newly = self:formula(f_table, inner, body_path, depth + 1)
    else
      if type(f_table) ~= "table" or rawget(f_table, 1) ~= "implies" then
        raise_at(body_path, "the body of all must be an implies formula")
      end
      if self.in_progress[f_table] then raise_at(body_path, "cycle: a table contains itself") end
      if depth + 1 > MAX_NESTING then raise_at(body_path, "tables nest more than %d deep", MAX_NESTING) end
      expect_length(f_table, body_path, 3, 3, "an implies is {\"implies\", f, g}")
      self.in_progress[f_table] = true
      f, newly = self:formula(rawget(f_table, 2), inner, body_path .. "[2]", depth + 2)
    end
    local is_var = {}
    for _, name in ipairs(vars) do
      is_var[name] = true
      if not newly[name] then
        raise_at(path, "%s variable '%s' is not bound by its formula", head, name)
      end
    end
    for _, name in ipairs(sorted_keys(newly)) do
      if not is_var[name] then
        raise_at(path, "unbound variable '%s' (%s needs outer variables bound)", name, head)
      end
    end
    if head == "all" then
      local g_context = context_with(context, vars, true)
      local newly_g
      g, newly_g = self:formula(rawget(f_table, 3), g_context, body_path .. "[3]", depth + 2)
      require_bound(newly_g, body_path, "implies needs its variables bound")
      self.in_progress[f_table] = nil
    end
    node, bound = { tag = head, vars = vars, f = f, g = g }, {}
  elseif COMPARISONS[head] then
    expect_length(x, path, 3, 3, "a comparison is {op, t, u}")
    node = { tag = "cmp", op = head,
      a = self:term(rawget(x, 2), context, path .. "[2]"),
      b = self:term(rawget(x, 3), context, path .. "[3]") }
    bound = {}
  elseif STATEMENT_KEYWORDS[head] then
    raise_at(path, "unknown formula '%s' (a statement keyword)", head)
  else
    local decl = domain_fluent(self.domain, head)
    if not decl then
      local kind = kind_of(self.domain, head)
      local article = { proc = "a procedure", action = "an action" }
      local why = kind and ((article[kind] or ("a " .. kind)) .. ", not a fluent")
        or "not in D_fluents"
      raise_at(path, "unknown formula '%s' (%s)", head, why)
    end
    local n = expect_length(x, path, 1, 2, "a fluent atom is {F, {args}}")
    local args = {}
    if n == 2 then
      args = self:terms(rawget(x, 2), context, path .. "[2]", depth + 1, "binding")
    end
    if #args ~= decl.arity then
      raise_at(path, "fluent '%s' has arity %d, got %d argument%s", head, decl.arity, #args,
        #args == 1 and "" or "s")
    end
    bound = {}
    for _, term in ipairs(args) do
      if term.var and context.vars[term.var] == false then bound[term.var] = true end
    end
    node = { tag = "atom", fluent = decl, args = args }
  end
  node.path = path
  self.in_progress[x] = nil
  self:remember(x, key, { node, bound })
  return node, bound
end

-- Lowers a Do/solutions call's program and every procedure body of the domain.
local function lower_all(domain, program)
  local lowerer = new_lowerer(domain)
  local empty = new_context({})
  local root = lowerer:body(program, empty, "program", 1)
  for _, name in ipairs(domain.proc_names) do
    local decl = domain.procs[name]
    local vars = {}
    for _, param in ipairs(decl.params) do vars[param] = true end
    decl.body = lowerer:body(decl.body_table, new_context(vars), decl.body_path, 1)
  end
  return root
end

-- }====================================================================

-- {====================================================================
-- Formulas: evaluation and enumeration of witnesses (SPEC §7, §15 rules 13, 16, 17)
-- =====================================================================
-- enumerate(node, scope, at, on_witness) calls on_witness(scope2) for each witness in order,
-- depth-first, left to right, lazily; on_witness returns true to stop the enumeration, and
-- enumerate returns true when it was stopped. A scope maps variable names to values, UNBOUND
-- for a quantified variable not yet bound. `at` is { node = situation, axiom_env = env }.

local function resolve(term, scope)
  if term.var then return scope[term.var] end
  return term.const
end

local enumerate

local function holds_once(node, scope, at)
  return enumerate(node, scope, at, function() return true end)
end

local function compare(op, a, b, path)
  if op == "=" then return a == b end
  if op == "~=" then return a ~= b end
  local ta, tb = type(a), type(b)
  if ta ~= tb or (ta ~= "number" and ta ~= "string") then
    if ta == tb then raise_at(path, "attempt to compare two %s values", ta) end
    raise_at(path, "attempt to compare %s with %s", ta, tb)
  end
  if op == "<" then return a < b end
  if op == "<=" then return a <= b end
  if op == ">" then return a > b end
  return a >= b
end

local function copy_scope(scope)
  local copy = {}
  for k, v in next, scope do copy[k] = v end
  return copy
end

local function scope_with_unbound(scope, vars)
  local copy = copy_scope(scope)
  for _, name in ipairs(vars) do copy[name] = UNBOUND end
  return copy
end

local function enumerate_atom(node, scope, at, on_witness)
  local decl = node.fluent
  local value = fluent_value(decl, at.node, at.axiom_env, at.domain)
  if decl.arity == 0 then
    if value then return on_witness(scope) end
    return false
  end
  local args = node.args
  for i = 1, #value do
    local tuple = value[i]
    local bound_scope = scope
    local matches = true
    for j = 1, #args do
      local term = args[j]
      local current
      if term.var then current = bound_scope[term.var] else current = term.const end
      if current == UNBOUND then
        if bound_scope == scope then bound_scope = copy_scope(scope) end
        bound_scope[term.var] = tuple[j]
      elseif current ~= tuple[j] then
        matches = false
        break
      end
    end
    if matches and on_witness(bound_scope) then return true end
  end
  return false
end

local function enumerate_and(parts, i, scope, at, on_witness)
  if i > #parts then return on_witness(scope) end
  return enumerate(parts[i], scope, at, function(next_scope)
    return enumerate_and(parts, i + 1, next_scope, at, on_witness)
  end)
end

function enumerate(node, scope, at, on_witness)
  local tag = node.tag
  if tag == "const" then
    if node.value then return on_witness(scope) end
    return false
  elseif tag == "atom" then
    return enumerate_atom(node, scope, at, on_witness)
  elseif tag == "and" then
    return enumerate_and(node.parts, 1, scope, at, on_witness)
  elseif tag == "or" then
    for _, part in ipairs(node.parts) do
      if node.ground then
        -- A part with no unbound variable yields at most once (rule 17).
        if holds_once(part, scope, at) and on_witness(scope) then return true end
      elseif enumerate(part, scope, at, on_witness) then
        return true
      end
    end
    return false
  elseif tag == "not" then
    if not holds_once(node.f, scope, at) then return on_witness(scope) end
    return false
  elseif tag == "implies" then
    if not holds_once(node.f, scope, at) or holds_once(node.g, scope, at) then
      return on_witness(scope)
    end
    return false
  elseif tag == "some" then
    if holds_once(node.f, scope_with_unbound(scope, node.vars), at) then return on_witness(scope) end
    return false
  elseif tag == "all" then
    local counterexample = enumerate(node.f, scope_with_unbound(scope, node.vars), at,
      function(witness) return not holds_once(node.g, witness, at) end)
    if not counterexample then return on_witness(scope) end
    return false
  elseif tag == "cmp" then
    if compare(node.op, resolve(node.a, scope), resolve(node.b, scope), node.path) then
      return on_witness(scope)
    end
    return false
  end
  error("unknown formula node " .. tostring(tag))
end

-- A lazy generator of the witnesses of `node` in scope: each call returns the next witness's
-- scope, or nil when there are no more. The next witness is computed only when asked for.
local function witnesses(node, scope, at)
  local co = coroutine_create(function()
    enumerate(node, scope, at, function(witness)
      coroutine_yield(witness)
      return false
    end)
  end)
  return function()
    if coroutine_status(co) == "dead" then return nil end
    local ok, witness = coroutine_resume(co)
    if not ok then error(witness, 0) end
    return witness
  end
end

-- }====================================================================

-- {====================================================================
-- The search (SPEC §9, Vanilla Golog's clauses in the paper's §3.2)
-- =====================================================================
-- The machine holds a continuation `k` (an immutable linked list of frames, so choice points
-- can share it), the current situation node, the depth of active procedure calls and a stack
-- of choice points. A step pops the first frame and runs it; a failing step backtracks to
-- the newest choice point. Neither the Lua stack nor the C stack grows with the program's
-- nesting, the recursion of procedures or the length of an execution.
--
-- Frames: { op = "run", node, scope } runs a statement or program; { op = "seq", items, i,
-- scope } runs items[i..]; { op = "exit" } ends a procedure call; { op = "progress", start }
-- fails unless an action was performed since `start` (while/star iterations).

local Machine = {}
Machine.__index = Machine

local function push_seq(items, i, scope, k)
  local n = #items
  if i > n then return k end
  if i == n then return { op = "run", node = items[n], scope = scope, next = k } end
  return { op = "run", node = items[i], scope = scope,
    next = { op = "seq", items = items, i = i + 1, scope = scope, next = k } }
end

local function new_machine(domain, root, start_node, limits)
  local m = setmetatable({
    domain = domain, env = domain.env,
    node = start_node, best = start_node, depth = 0, steps = 0,
    max_steps = limits.max_steps, max_depth = limits.max_depth,
    choice_points = {},
    -- The situation table handed to Poss: the current node's actions, kept up to date as
    -- the search moves (SPEC §9: a backend may reuse it).
    path = {}, path_len = 0,
  }, Machine)
  local actions = history(start_node)
  for i = 1, #actions do m:set_path(i, actions[i]) end
  m.path_len = #actions
  m.k = { op = "run", node = root, scope = {}, next = nil }
  return m
end

function Machine:set_path(i, action)
  local args = {}
  for j = 1, #action.args do args[j] = action.args[j] end
  -- Raw writes: an axiom may have set a metatable on the table it was handed (rule 22).
  rawset(self.path, i, { action.name, args })
end

function Machine:truncate_path(len)
  for i = len + 1, self.path_len do rawset(self.path, i, nil) end
  self.path_len = len
end

-- Where formulas are evaluated: the situation, and the env that axioms called from there
-- make the default of holds/has_fval inside them (SPEC §15 rule 24).
function Machine:at()
  return { node = self.node, axiom_env = self.env, domain = self.domain }
end

function Machine:push_choice(choice)
  choice.node, choice.depth = self.node, self.depth
  self.choice_points[#self.choice_points + 1] = choice
end

-- Continues the search at the newest choice point that has an alternative left. Returns
-- false when none has.
function Machine:backtrack()
  local stack = self.choice_points
  while true do
    local choice = stack[#stack]
    if choice == nil then return false end
    self.node, self.depth = choice.node, choice.depth
    self:truncate_path(choice.node.len)
    if choice.kind == "branches" then
      local branch = choice.branches[choice.i]
      choice.i = choice.i + 1
      if choice.i > #choice.branches then stack[#stack] = nil end
      self.k = { op = "run", node = branch, scope = choice.scope, next = choice.k }
      return true
    elseif choice.kind == "witnesses" then
      local witness = choice.next_witness()
      if witness ~= nil then
        self.k = choice.continue_with(witness)
        return true
      end
      stack[#stack] = nil
    else -- "star": one more iteration
      stack[#stack] = nil
      self.k = choice.iterate
      return true
    end
  end
end

local function resolve_all(terms, scope)
  local values = {}
  for i = 1, #terms do values[i] = resolve(terms[i], scope) end
  return values
end

-- Runs the statement `node`; the continuation after it is self.k. Returns false on failure.
function Machine:run_statement(node, scope)
  local tag = node.tag
  if tag == "seq" then
    self.k = push_seq(node.items, 1, scope, self.k)
    return true
  elseif tag == "act" then
    self.steps = self.steps + 1
    if self.max_steps and self.steps > self.max_steps then
      raise_at(node.path, "max_steps (%s) exhausted", tostring(self.max_steps))
    end
    local args = resolve_all(node.args, scope)
    local decl = self.domain.actions[node.name]
    local n = #args
    local call_args = {}
    for i = 1, n do call_args[i] = args[i] end
    call_args[n + 1] = self.path
    local handed = { s = self.path, node = self.node, domain = self.domain }
    local possible = call_axiom(format_call(node.name, "Poss", args), self.env, handed, decl.poss,
      unpack(call_args, 1, n + 1))
    if not possible then return false end
    self.node = extend(self.node, node.name, args)
    self:set_path(self.node.len, self.node)
    self.path_len = self.node.len
    if self.node.len > self.best.len then self.best = self.node end
    return true
  elseif tag == "call" then
    if self.depth >= self.max_depth then
      raise_at(node.path, "max_depth (%s) exceeded", tostring(self.max_depth))
    end
    local decl = self.domain.procs[node.name]
    local args = resolve_all(node.args, scope)
    local body_scope = {}
    for i, param in ipairs(decl.params) do body_scope[param] = args[i] end
    self.depth = self.depth + 1
    self.k = { op = "run", node = decl.body, scope = body_scope, next = { op = "exit", next = self.k } }
    return true
  elseif tag == "test" then
    return holds_once(node.formula, scope, self:at())
  elseif tag == "choice" then
    local branches = node.branches
    if #branches == 0 then return false end
    if #branches > 1 then
      self:push_choice({ kind = "branches", branches = branches, i = 2, scope = scope, k = self.k })
    end
    self.k = { op = "run", node = branches[1], scope = scope, next = self.k }
    return true
  elseif tag == "if" or tag == "while" then
    local after = self.k
    local body_next = after
    if tag == "while" then
      -- After an iteration: fail unless it acted, then test the condition again.
      body_next = { op = "progress", start = self.node,
        next = { op = "run", node = node, scope = scope, next = after } }
    end
    if node.cond.tag == "some" then
      local next_witness = witnesses(node.cond.f, scope_with_unbound(scope, node.cond.vars), self:at())
      local witness = next_witness()
      if witness == nil then
        if node.else_body then self.k = { op = "run", node = node.else_body, scope = scope, next = after } end
        return true
      end
      local body = node.body
      local function continue_with(w)
        return { op = "run", node = body, scope = w, next = body_next }
      end
      self:push_choice({ kind = "witnesses", next_witness = next_witness, continue_with = continue_with })
      self.k = continue_with(witness)
      return true
    end
    if holds_once(node.cond, scope, self:at()) then
      self.k = { op = "run", node = node.body, scope = scope, next = body_next }
    elseif node.else_body then
      self.k = { op = "run", node = node.else_body, scope = scope, next = after }
    end
    return true
  elseif tag == "star" then
    -- Zero iterations first; on backtracking, one iteration (which must act) and star again.
    local iterate = { op = "run", node = node.body, scope = scope,
      next = { op = "progress", start = self.node,
        next = { op = "run", node = node, scope = scope, next = self.k } } }
    self:push_choice({ kind = "star", iterate = iterate })
    return true
  elseif tag == "pi" then
    local after = self.k
    local next_witness = witnesses(node.formula, scope_with_unbound(scope, node.vars), self:at())
    local witness = next_witness()
    if witness == nil then return false end
    local rest = node.rest
    local function continue_with(w)
      return { op = "run", node = rest, scope = w, next = after }
    end
    self:push_choice({ kind = "witnesses", next_witness = next_witness, continue_with = continue_with })
    self.k = continue_with(witness)
    return true
  end
  error("unknown statement node " .. tostring(tag))
end

-- Runs until the continuation is empty (an execution: true) or no choice is left (false).
function Machine:run()
  while true do
    local frame = self.k
    if frame == nil then return true end
    self.k = frame.next
    local ok
    local op = frame.op
    if op == "run" then
      ok = self:run_statement(frame.node, frame.scope)
    elseif op == "seq" then
      self.k = push_seq(frame.items, frame.i, frame.scope, self.k)
      ok = true
    elseif op == "exit" then
      self.depth = self.depth - 1
      ok = true
    else -- "progress"
      ok = self.node ~= frame.start
    end
    if not ok and not self:backtrack() then return false end
  end
end

-- }====================================================================

-- {====================================================================
-- The public functions (SPEC §1, §9, §10)
-- =====================================================================

local function check_arg(value, n, fname, expected_nil_ok, expected)
  if value == nil and expected_nil_ok then return end
  if type(value) ~= "table" then
    raise(string_format("bad argument #%d to '%s' (%s expected, got %s)", n, fname, expected,
      describe(value)))
  end
end

-- opts: env (default: the global table), max_steps, max_depth (SPEC §9, rules 25-27).
local function read_opts(opts, fname, n)
  local result = { env = GLOBALS, max_depth = DEFAULT_MAX_DEPTH }
  check_arg(opts, n, fname, true, "table or nil")
  if opts == nil then return result end
  local env = opts.env
  if env ~= nil then
    if type(env) ~= "table" then raise_at("opts.env", "must be a table, got %s", describe(env)) end
    result.env = env
  end
  for _, field in ipairs({ "max_steps", "max_depth" }) do
    local v = opts[field]
    if v ~= nil then
      if not is_integer_number(v) or v < 0 then
        raise_at("opts." .. field, "must be an integer >= 0, got %s",
          type(v) == "number" and tostring(v) or describe(v))
      end
      -- + 0: -0.0 (an integer >= 0) is the limit 0, and its messages say 0, not -0.
      result[field] = math_floor(v) + 0
    end
  end
  return result
end

local function refuse_inside_axiom()
  if axiom_depth > 0 then raise("Do called from inside an axiom") end
end

-- Everything Do and solutions share: check the call, read the domain, lower the program.
local function prepare(program, s, opts, fname)
  refuse_inside_axiom()
  if type(program) ~= "table" then
    raise(string_format("bad argument #1 to '%s' (table expected, got %s)", fname, describe(program)))
  end
  check_arg(s, 2, fname, true, "table or nil")
  local limits = read_opts(opts, fname, 3)
  local domain = read_domain(limits.env)
  local start = read_situation(s, domain, "s")
  local root = lower_all(domain, program)
  return new_machine(domain, root, start, limits)
end

-- pcall(f, ...), which on an error also puts the axiom depth and env back as they were when
-- it was called (an error raised as call_axiom calls pcall, such as memory running out, left
-- them as for the axiom; without this, every later Do of the state would be refused).
--
-- Called inside a coroutine on Lua 5.4 or LuaJIT, where pcall lets a yield through, an axiom
-- that yields would suspend the caller's coroutine in the middle of the search, with the
-- state marked as inside an axiom. The outermost call then runs `f` as a coroutine of its
-- own, and an axiom's yield ends it with the error native's C boundary gives (COMPATIBILITY.md
-- item 25). Lua 5.1's pcall refuses the yield itself.
local coroutines = coroutine or {}
local isyieldable, co_create, co_resume, co_status =
  coroutines.isyieldable, coroutines.create, coroutines.resume, coroutines.status
local function protect(f, ...)
  local depth, env, origin = axiom_depth, axiom_env, axiom_origin
  local ok, a, b
  if depth == 0 and isyieldable and isyieldable() then
    local co = co_create(f)
    ok, a, b = co_resume(co, ...)
    if ok and co_status(co) ~= "dead" then
      local text = string_format("golog: %s: attempt to yield across a C-call boundary",
        axiom_origin or "an axiom")
      ok, a = false, setmetatable({ msg = text }, GologError)
    end
  else
    ok, a, b = pcall(f, ...)
  end
  if not ok then axiom_depth, axiom_env, axiom_origin = depth, env, origin end
  return ok, a, b
end

-- A public function: runs `impl` protected and raises its error at the caller's position.
-- `two_results` for Do (s2, failure); the others return exactly one value.
local function public(impl, two_results)
  if two_results then
    return function(...)
      local ok, a, b = protect(impl, ...)
      if not ok then rethrow(a) end
      return a, b
    end
  end
  return function(...)
    local ok, a = protect(impl, ...)
    if not ok then rethrow(a) end
    return a
  end
end

local function do_search(program, s, opts)
  local machine = prepare(program, s, opts, "Do")
  if machine:run() then return situation_table(machine.node), false end
  return situation_table(machine.best), true
end

M.Do = public(do_search, true)

-- The iterator of M.solutions; made under `protect` as a whole, since making its closures
-- can run out of memory too.
local function new_iterator(program, s, opts)
  local machine = prepare(program, s, opts, "solutions")
  local started, finished = false, false
  -- pending: a call of the iterator has not come back; running: its step has started. Lua
  -- can raise before the step starts (no memory to call `protect`); the next call then ends
  -- the iterator (SPEC §15 rule 28: after an error it gives nil), unless the step is running
  -- and this call comes from inside its own search, which `refuse_inside_axiom` refuses.
  -- Only the outermost call clears the flags.
  local pending, running = false, false
  local function next_execution()
    running = true
    refuse_inside_axiom()
    if started and not machine:backtrack() then return nil end
    started = true
    if machine:run() then return situation_table(machine.node) end
    return nil
  end
  return function()
    if finished then return nil end
    local outermost = not pending
    if not outermost and not running then
      finished = true
      return nil
    end
    pending = true
    local ok_step, s2 = protect(next_execution)
    if outermost then pending, running = false, false end
    if not ok_step then
      if getmetatable(s2) == GologError and s2.msg == "golog: Do called from inside an axiom" then
        rethrow(s2) -- the iterator stays usable outside the axiom
      end
      finished = true
      rethrow(s2)
    end
    if s2 == nil then finished = true end
    return s2
  end
end

function M.solutions(program, s, opts)
  local ok, iterator = protect(new_iterator, program, s, opts)
  if not ok then rethrow(iterator) end
  return iterator
end

-- The env that holds/has_fval resolve names in (SPEC §15 rule 24).
local function helper_env(opts, fname)
  check_arg(opts, 3, fname, true, "table or nil")
  if opts ~= nil and opts.env ~= nil then
    if type(opts.env) ~= "table" then raise_at("opts.env", "must be a table, got %s", describe(opts.env)) end
    return opts.env
  end
  return axiom_env or GLOBALS
end

-- The domain and node a helper answers in: for the situation table a running axiom was
-- handed, asked about in its call's env, that call's domain (its snapshot, rule 28) and the
-- node the table stands for; otherwise the declarations env holds now, read as they are
-- named, and `s` read into a new node.
local function helper_situation(s, env)
  local handed = axiom_situation
  if handed and rawequal(s, handed.s) and rawequal(env, handed.domain.env) then
    return handed.domain, handed.node
  end
  local domain = lazy_domain(env)
  return domain, read_situation(s, domain, "s")
end

local function holds_impl(f, s, opts)
  if f == nil then raise("bad argument #1 to 'holds' (formula expected, got nil)") end
  check_arg(s, 2, "holds", true, "table or nil")
  local domain, node = helper_situation(s, helper_env(opts, "holds"))
  local formula = new_lowerer(domain):condition(f, new_context({}), "formula", 1)
  -- Axioms called from here leave the default env of nested holds/has_fval as it is: only
  -- Do and solutions set it (COMPATIBILITY.md item 18).
  return holds_once(formula, {}, { node = node, axiom_env = nil, domain = domain }) and true or false
end

M.holds = public(holds_impl)

local function has_fval_impl(atom, s, opts)
  if type(atom) ~= "table" then
    raise(string_format("bad argument #1 to 'has_fval' (table expected, got %s)", describe(atom)))
  end
  check_arg(s, 2, "has_fval", true, "table or nil")
  -- The situation first: the actions it names decide which effect axioms the fluent has.
  local domain, node = helper_situation(s, helper_env(opts, "has_fval"))
  local len = expect_length(atom, "atom", 1, 2, "an atom is {F, {args}}")
  local name = rawget(atom, 1)
  if type(name) ~= "string" then raise_at("atom[1]", "a fluent name must be a string, got %s", describe(name)) end
  local decl = domain_fluent(domain, name)
  if not decl then raise_at("atom[1]", "unknown fluent '%s' (not in D_fluents)", name) end
  local k = decl.arity
  local args, free = {}, 0
  -- Not `len == 2 and rawget(atom, 2) or nil`, which reads a `false` argument list as no list.
  local args_table = nil
  if len == 2 then args_table = rawget(atom, 2) end
  if args_table ~= nil and type(args_table) ~= "table" then
    raise_at("atom[2]", "arguments must be a list, got %s", describe(args_table))
  end
  if args_table ~= nil then
    for key, value in next, args_table do
      if type(key) == "number" and key >= 1 and math_floor(key) == key and key > k and value ~= nil then
        raise_at("atom[2][" .. tostring(key) .. "]", "fluent '%s' has arity %d", name, k)
      end
    end
  end
  for i = 1, k do
    local v = args_table and rawget(args_table, i)
    if v == nil then
      free = free + 1
    elseif not is_term(v) then
      raise_at("atom[2][" .. i .. "]", "not a term (%s)", describe(v))
    end
    args[i] = v
  end
  local value = fluent_value(decl, node, nil, domain)
  if k == 0 then return value end
  local matches = {}
  for i = 1, #value do
    local tuple, ok = value[i], true
    for j = 1, k do
      if args[j] ~= nil and args[j] ~= tuple[j] then ok = false break end
    end
    if ok then matches[#matches + 1] = tuple end -- value tuples are already fresh tables
  end
  if free == 0 then return matches[1] ~= nil end
  if matches[1] == nil then return false end
  return matches
end

M.has_fval = public(has_fval_impl)

-- {{-- Helpers: Set, Retract, Member (SPEC §10, §15 rule 30)

local function helper_equal(a, b)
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

local function set_impl(list)
  if type(list) ~= "table" then
    raise(string_format("bad argument #1 to 'Set' (table expected, got %s)", describe(list)))
  end
  local items, n = read_list(list, "Set")
  local set = {}
  for i = 1, n do
    if items[i] ~= items[i] then raise_at("Set[" .. i .. "]", "NaN cannot be a set element") end
    set[items[i]] = true
  end
  return set
end

M.Set = public(set_impl)

local function retract_impl(v, list)
  if list == nil or list == false then return {} end
  if type(list) ~= "table" then
    raise(string_format("bad argument #2 to 'Retract' (table expected, got %s)", describe(list)))
  end
  local items, n = read_list(list, "Retract")
  local kept = 0
  for i = 1, n do
    if not helper_equal(items[i], v) then
      kept = kept + 1
      list[kept] = items[i]
    end
  end
  for i = kept + 1, n do list[i] = nil end
  return list
end

M.Retract = public(retract_impl)

local function member_impl(v, list)
  if list == nil or list == false then return false end
  if type(list) ~= "table" then
    raise(string_format("bad argument #2 to 'Member' (table expected, got %s)", describe(list)))
  end
  local items, n = read_list(list, "Member")
  for i = 1, n do
    if helper_equal(items[i], v) then return true end
  end
  return false
end

M.Member = public(member_impl)

-- }}

-- The paper's globals (SPEC §1, §15 rule 31).
GLOBALS.Do, GLOBALS.holds, GLOBALS.has_fval = M.Do, M.holds, M.has_fval
GLOBALS.Set, GLOBALS.Retract, GLOBALS.Member = M.Set, M.Retract, M.Member

-- }====================================================================

return M
