-- The canonical text of results and errors that the differential tests compare
-- (tests/differential.rs, tests/differential_memory.rs). Returns { canon = ..., error_outcome = ... }.
local math_type = math.type

local function sorted_keys(t)
  local keys = {}
  for k in next, t do keys[#keys + 1] = k end
  table.sort(keys, function(a, b)
    local ta, tb = type(a), type(b)
    if ta ~= tb then return ta < tb end
    if ta == "number" or ta == "string" then return a < b end
    return tostring(a) < tostring(b)
  end)
  return keys
end

-- A canonical text for a value: types exact (3 and 3.0 differ on Lua 5.3+), every key of a
-- table, raw, in a fixed order.
local function canon(v)
  local t = type(v)
  if t == "string" then return string.format("%q", v) end
  if t == "number" then
    return (math_type and math_type(v) or "number") .. ":" .. string.format("%.17g", v)
  end
  if t ~= "table" then return tostring(v) end
  local parts = {}
  for _, k in ipairs(sorted_keys(v)) do parts[#parts + 1] = canon(k) .. "=" .. canon(rawget(v, k)) end
  return "{" .. table.concat(parts, ",") .. "}"
end

-- The outcome of an error: "error" (a golog: error, whatever its text), "INCONCLUSIVE" (the
-- reference ran out of host stack, SPEC §15 rule 29) or "BAD ..." (not a golog: string);
-- and the message.
local function error_outcome(message)
  if type(message) ~= "string" then return "BAD error value of type " .. type(message), "" end
  if not (message:find("^golog: ") or message:find("^[^\n]*:%d+: golog: ")) then
    return "BAD error message", message
  end
  if message:find("host stack exhausted", 1, true) then return "INCONCLUSIVE", message end
  return "error", message
end

return { canon = canon, error_outcome = error_outcome }
