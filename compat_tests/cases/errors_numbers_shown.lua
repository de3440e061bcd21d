-- Case: a number that an error message shows is written as the host's `tostring` writes it
-- (SPEC §11 messages name the place; COMPATIBILITY item 15: numbers as `tostring` gives them).
-- Why:
--  * On Lua 5.1 and LuaJIT every number is a float, and `tostring` writes an integral one
--    from 1e15 up in `%.14g`'s scientific notation: 1e+15, -9.2233720368548e+18. A backend
--    that reads such a number as an integer must not print it with all its digits.
--  * The places: a bad arity ("got <n>", §4), a key past a fluent's arity in an atom's
--    arguments ("atom[2][<n>]", §10), and the arguments of an action whose Poss or effect
--    axiom raised ("a.Poss(<n>)", "f.a(<n>)", §11). Every expected text is the host's own
--    `tostring`, so each check reads the same on Lua 5.1, 5.4 and LuaJIT.
--  * A NaN where an integer is expected (an arity, opts.max_steps) is written by `tostring`
--    too, as the reference does: nan or -nan, not "NaN".
--  * The numbers: integral floats at 1e15 and past 2^53 and 2^63, a large fraction, and
--    a value of few digits as a control. Only the integral ones past the arity are keys
--    that an atom's arguments may not hold.
local golog = require "golog"

local function yes() return true end
local function domain(modify)
  local E = {
    D_fluents = {f = true},
    D_act = {a = true},
    D_proc = {},
    f = {arity = 1, initially = {{1}}},
    a = {Poss = yes},
  }
  if modify then modify(E) end
  return {env = E}
end

local numbers = {1e15, 2 ^ 53, -2 ^ 63, 2 ^ 63, 1e100, 123456789012.5, 0.25}

local checks = {}
for _, n in ipairs(numbers) do
  local text = tostring(n)
  checks[#checks + 1] = {"do", program = {}, opts = domain(function(E)
    E.f.arity = n
  end), error = {"D_fluents.f", "got " .. text}}
  if n > 1 and n % 1 == 0 then
    -- A key past the arity: the key as the table holds it (Lua 5.4 turns an integral float
    -- key into an integer one, which `tostring` writes with all its digits).
    local args = {}
    args[n] = 1
    local key_text = tostring((next(args)))
    checks[#checks + 1] = {"do", program = {{"a"}}, opts = domain(function(E)
      E.a.Poss = function(_, s) return golog.has_fval({"f", args}, s) end
    end), error = {"a.Poss(): ", "atom[2][" .. key_text .. "]"}}
  end
  checks[#checks + 1] = {"do", program = {{"a", {n}}}, opts = domain(function(E)
    E.a.Poss = function() error("no", 0) end
  end), error = {"a.Poss(" .. text .. "): ", "no"}}
  -- The effect axiom's error is met when f is next read (SPEC §15 rule 20).
  checks[#checks + 1] = {"do", program = {{"a", {n}}, {"?", {"f", {1}}}}, opts = domain(function(E)
    E.f.a = function() error("nor", 0) end
  end), error = {"f.a(" .. text .. "): ", "nor"}}
end
-- NaN as a number where an integer is expected: `tostring`'s nan or -nan (the C library's
-- text, with the sign bit on Lua 5.1 and 5.4), not a description.
local nan = 0 / 0
for _, n in ipairs{nan, -nan} do
  checks[#checks + 1] = {"do", program = {}, opts = domain(function(E)
    E.f.arity = n
  end), error = {"D_fluents.f", "got " .. tostring(n)}}
  local opts = domain()
  opts.max_steps = n
  checks[#checks + 1] = {"do", program = {{"a"}}, opts = opts, error = {"opts.max_steps", "got " .. tostring(n)}}
end
return checks
