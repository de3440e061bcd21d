-- Case: names and messages are Lua strings, bytes that need not be UTF-8 (SPEC §2 names are
-- strings; §11 messages name the place; COMPATIBILITY item 15).
-- Why:
--  * A domain written in Latin-1 names a fluent caf\233, an action s\233rvir, a procedure
--    proc_\233 and a variable x\233: it is read and searched as any other (the globals are
--    looked up by their bytes, not by a UTF-8 reading of them).
--  * A message quotes a name as its bytes: an unknown statement or formula b\255c, a set
--    key D_act.\233 whose value is not true, an unbound variable \128.
--  * An axiom's own error message reaches the caller byte for byte (\255, \0, \254).
--  * Names in a message are in byte order, as the reference sorts them: \128 before
--    \196\128 (U+0100 in UTF-8), whose order is the other way round in any reading that turns
--    \128 into a replacement or escape character first.
--  * U+FFFF (\239\191\191 in UTF-8) followed by another character, in a name and in an
--    axiom's message, and U+FFFF followed by the byte \233: kept as they are.
require "golog"

local F, A, P, X = "caf\233", "s\233rvir", "proc_\233", "x\233"
local yes = function() return true end

D_fluents = Set{F}
D_act = Set{A, "boom"}
D_proc = Set{P}
_G[F] = {arity = 1, initially = {{1}}}
_G[F][A] = function(x, _, prev) prev[#prev + 1] = {x}; return prev end
_G[A] = {Poss = yes}
_G[P] = {{}, {{A, {2}}, {"?", {F, {2}}}}}
-- The message of boom's Poss is its argument, raised as it is.
boom = {Poss = function(message) error(message, 0) end}

local function set_value_not_true(E)
  E.D_act["\233"] = 1
end
local function env_domain(modify)
  local E = {D_fluents = {}, D_act = {}, D_proc = {}}
  modify(E)
  return {env = E}
end

return {
  {"do", program = {{P}}, trace = A .. "(2)", failure = false},
  {"do", program = {{"pi", {X}, {{"?", {F, {X}}}, {A, {X}}}}}, trace = A .. "(1)", failure = false},
  {"do", program = {{"b\255c"}}, error = {"program[1]", "'b\255c'"}},
  {"do", program = {{"?", {"b\255c", {1}}}}, error = {"program[1][2]", "'b\255c'"}},
  {"do", program = {}, opts = env_domain(set_value_not_true), error = {"D_act.\233:"}},
  {"do", program = {{"?", {"some", {"\128"}, {"=", "\128", 1}}}}, error = {"'\128'"}},
  {"do", program = {{"boom", {"bad \255\0\254"}}}, error = {"boom.Poss(bad \255\0\254): bad \255\0\254"}},
  {"do", program = {{"?", {"some", {"\128", "\196\128"},
    {"or", {"and", {F, {"\196\128"}}, {F, {"\128"}}}, true}}}},
    error = {"({\128, \196\128} in part 1, {} in part 2)"}},
  {"do", program = {{"\239\191\191\195\169"}}, error = {"'\239\191\191\195\169'"}},
  {"do", program = {{"boom", {"\239\191\191\195\169!"}}}, error = {": \239\191\191\195\169!"}},
  {"do", program = {{"\239\191\191\233"}}, error = {"'\239\191\191\233'"}},
}
