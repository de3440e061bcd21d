-- Workload: maze(N), N = GOLOG_BENCH_F.
-- A corridor y = 0, x = 0..3N, from the start (0,0) to the goal (3N,0); below it hang N
-- dead-end rooms, room i (0 <= i < N) entered through a neck at (3i+1, 1) and filling
-- x = 3i+1..3i+2, y = 2..N+1. move(d) moves one cell; Poss rejects walls and cells
-- already visited. Directions are tried down, left, up, right, so the search walks every
-- self-avoiding path in each room before it moves on: most of the time is backtracking.
-- Program: star(pi d. ?(dir(d)); move(d)); ?(at(3N, 0)). The first execution is 3N moves
-- right. The same domain as benches/prolog/maze.pl.
local golog = require "golog"
local has_fval, Set = golog.has_fval, golog.Set

local N = assert(tonumber(GOLOG_BENCH_F), "maze.lua: set GOLOG_BENCH_F to the number of rooms")

local delta = {down = {0, 1}, left = {-1, 0}, up = {0, -1}, right = {1, 0}}

local function free(x, y)
  if x < 0 then return false end
  if y == 0 then return x <= 3 * N end
  if y == 1 then return x < 3 * N and x % 3 == 1 end
  return y >= 2 and y <= N + 1 and x < 3 * N and x % 3 ~= 0
end

D_fluents = Set{"path", "at", "dir"}
D_act     = Set{"move"}
D_proc    = Set{}

-- path: the visited cells in the order visited (the last is the current cell).
path = {name = "path", arity = 2, initially = {{0, 0}}}
function path.move(d, prev)
  local last = prev[#prev]
  prev[#prev + 1] = {last[1] + delta[d][1], last[2] + delta[d][2]}
  return prev
end

-- at: the current cell.
at = {name = "at", arity = 2, initially = {{0, 0}}}
function at.move(d, prev)
  return {{prev[1][1] + delta[d][1], prev[1][2] + delta[d][2]}}
end

dir = {name = "dir", arity = 1, initially = {{"down"}, {"left"}, {"up"}, {"right"}}}

move = {name = "move"}
function move.Poss(d, s)
  local visited = has_fval({"path", {nil, nil}}, s)
  local last = visited[#visited]
  local x, y = last[1] + delta[d][1], last[2] + delta[d][2]
  if not free(x, y) then return false end
  for i = 1, #visited do
    if visited[i][1] == x and visited[i][2] == y then return false end
  end
  return true
end

local moves = {}
for i = 1, 3 * N do moves[i] = "move(right)" end

return {
  name = "maze",
  size = N,
  program = {{"star", {"pi", {"d"}, {{"?", {"dir", {"d"}}}, {"move", {"d"}}}}},
             {"?", {"at", {3 * N, 0}}}},
  first = table.concat(moves, " "),
  count = nil,
}
