-- turnoff_model.lua: what one elevator on.turnoff effect call costs in Lua, per tuple of prev:
-- building prev from flat terms, the module's Retract, and a Lua check-and-flatten of the
-- result like the one the native backend used before 2e13c78 (raw_lua.rs replaced it).
--   lua5.4 benches/lua/turnoff_model.lua [MODULE_DIR]   (default: target/modules/<host>)
-- Prints ns per tuple for the whole call and for each part; see benches/README.md.
local host = jit and "luajit" or (_VERSION == "Lua 5.1" and "lua51" or "lua54")
package.cpath = (arg[1] or ("target/modules/" .. host)) .. "/?.so;" .. package.cpath
local golog = require "golog"
local Retract = golog.Retract
local unpack = table.unpack or unpack
local function flatten(v, arity)
  local plain_list = getmetatable(v) == nil
  local flat, n = {}, 0
  for i = 1, plain_list and #v or rawlen(v) do
    local t
    if plain_list then t = v[i] else t = rawget(v, i) end
    if type(t) ~= "table" then return nil end
    local plain = getmetatable(t) == nil
    local len = plain and #t or rawlen(t)
    if len ~= arity then return nil end
    for j = 1, arity do
      local x
      if plain then x = t[j] else x = rawget(t, j) end
      local tx = type(x)
      if not (tx == "string" or tx == "boolean" or (tx == "number" and x == x)) then return nil end
      n = n + 1
      flat[n] = x
    end
  end
  return flat
end
local function effect(f, nargs, nprev, s, ...)
  local v = {...}
  local prev = {}
  for i = 1, nprev do prev[i] = { v[nargs + i] } end
  local r = f(v[1], prev, s)
  local flat = flatten(r, 1)
  return true, #flat, unpack(flat, 1, #flat)
end
local function turnoff(n, prev) return Retract({n}, prev) end
local vals = {} for i = 1, 200 do vals[i] = i end
local N = 2000
local t = os.clock()
for k = 1, N do effect(turnoff, 1, 200, nil, 100, unpack(vals)) end
local dt = os.clock() - t
print(("%s, module %s: one call on a 200-tuple prev %.1f us, %.0f ns per tuple"):format(
  _VERSION .. (jit and " (LuaJIT)" or ""), golog.backend, dt / N * 1e6, dt / N / 200 * 1e9))
-- the parts, each alone
t = os.clock()
for k = 1, N do local prev = {} for i = 1, 200 do prev[i] = {vals[i]} end end
print(("  building prev: %.0f ns per tuple"):format((os.clock() - t) / N / 200 * 1e9))
local p = {} for i = 1, 200 do p[i] = {vals[i]} end
t = os.clock()
for k = 1, N do Retract({1000}, p) end
print(("  Retract: %.0f ns per tuple"):format((os.clock() - t) / N / 200 * 1e9))
t = os.clock()
for k = 1, N do flatten(p, 1) end
print(("  check and flatten in Lua: %.0f ns per tuple"):format((os.clock() - t) / N / 200 * 1e9))
