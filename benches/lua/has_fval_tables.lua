-- has_fval_tables.lua: what SPEC section 10 asks of has_fval in queens(N), in plain Lua and
-- without any backend: the time to build one result list of TUPLES new {r, c} tables (the
-- placed queens a Poss call of queens reads; 13.8 on average in queens(20)'s search).
-- benches/README.md compares it with what a Poss call may take for queens(20) to be 20x
-- faster than SWI-Prolog.
--   lua5.4 benches/lua/has_fval_tables.lua [TUPLES] [LISTS]
-- Out: one line, the median over 5 batches of LISTS lists (default 200 000) of the time per
-- list. The lists are kept one at a time, as a Poss keeps its result while it reads it.
local tuples = tonumber(arg[1]) or 10
local lists = tonumber(arg[2]) or 200000
local times = {}
local keep
for batch = 1, 5 do
  collectgarbage()
  local start = os.clock()
  for k = 1, lists do
    local list = {}
    for i = 1, tuples do list[i] = {i, k} end
    keep = list
  end
  times[batch] = (os.clock() - start) / lists
end
assert(#keep == tuples)
table.sort(times)
print(string.format("host=%s tuples=%d lists=%d per_list_us=%.2f", _VERSION, tuples, lists, times[3] * 1e6))
