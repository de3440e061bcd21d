-- queens_oracle.lua: the expected results of the queens workload, from plain backtracking
-- without Golog (rows in order, columns tried 1..N, the same attack test as place.Poss).
--
--   lua5.4 benches/lua/queens_oracle.lua 8 20     # first solution and count (count for N <= 12)
--
-- The first solutions written into workloads/queens.lua and prolog/queens.pl, and the
-- counts 92 and 724, are what this prints.
local function attacked(cols, r, c)
  for r1 = 1, r - 1 do
    local c1 = cols[r1]
    if c1 == c or math.abs(r - r1) == math.abs(c - c1) then return true end
  end
  return false
end

local function first(n)
  local cols = {}
  local function place(r)
    if r > n then return true end
    for c = 1, n do
      if not attacked(cols, r, c) then
        cols[r] = c
        if place(r + 1) then return true end
      end
    end
    cols[r] = nil
    return false
  end
  place(1)
  return cols
end

local function count(n)
  local cols, k = {}, 0
  local function place(r)
    if r > n then k = k + 1; return end
    for c = 1, n do
      if not attacked(cols, r, c) then cols[r] = c; place(r + 1) end
    end
    cols[r] = nil
  end
  place(1)
  return k
end

for i = 1, #arg do
  local n = tonumber(arg[i])
  io.write(("queens(%d): first %s"):format(n, table.concat(first(n), " ")))
  if n <= 12 then io.write(("; %d solutions"):format(count(n))) end
  io.write("\n")
end
