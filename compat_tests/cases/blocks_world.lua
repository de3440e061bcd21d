-- Case: a blocks world: reach a goal tower with pi and star (and with while), by search.
-- Why:
--  * Domain: blocks a, b, c; on(x, y) with y a block or "table"; S0: c on a, a on table,
--    b on table. move(x, y) is possible when x ~= y, nothing is on x, y is "table" or
--    nothing is on y, x is not already on y, and fewer moves than budget (3 in S0;
--    setlimit(n) sets it) were made. Its effect on `on` drops x's tuple and appends {x, y};
--    moves counts the moves. The goal: a on b, b on c, c on table.
--  * The only plan of at most 3 moves is move(c,table) move(b,c) move(a,b): each block must
--    move once (c is on a, b and a must land on c and b), c first (it covers a and must be
--    on the table before b lands on it), then b, then a (a on b first would cover b).
--  * Program 1: star(pi x, y. ?(block(x) and place(y)); move(x, y)); ?goal. The star tries
--    fewer iterations first and the search is depth-first over pi's 12 choices (x in a, b,
--    c; y in a, b, c, table), bounded by the budget, so the first execution found is that
--    unique plan (§8 star, pi; rule 18), and solutions has exactly 1 execution (each move
--    sequence is one path, each pi choice one witness).
--  * Program 2: while not goal do pi ... : the same plan, 1 execution.
--  * With budget 2 there is no plan: failure, and §9's longest situation is the first
--    2-move one reached: the first possible move from S0 in choice order is move(b,c)
--    (x = a is covered; b onto a is covered; b onto b is x = y); then from there b is
--    already on c, so move(b,table) -> setlimit(2) move(b,c) move(b,table).
require "golog"

D_fluents = Set{"on", "block", "place", "moves", "budget"}
D_act = Set{"move", "setlimit"}
D_proc = Set{"proc_build", "proc_build_while"}

on = {name = "on", arity = 2, initially = {{"c", "a"}, {"a", "table"}, {"b", "table"}}}
function on.move(x, y, prev, s)
  local out = {}
  for _, t in ipairs(prev) do if t[1] ~= x then out[#out + 1] = t end end
  out[#out + 1] = {x, y}
  return out
end
block = {name = "block", arity = 1, initially = {{"a"}, {"b"}, {"c"}}}
place = {name = "place", arity = 1, initially = {{"a"}, {"b"}, {"c"}, {"table"}}}
moves = {name = "moves", arity = 1, initially = {{0}}}
function moves.move(x, y, prev, s) return {{prev[1][1] + 1}} end
budget = {name = "budget", arity = 1, initially = {{3}}}
function budget.setlimit(n, prev, s) return {{n}} end

local function clear(x, s) return not has_fval({"on", {nil, x}}, s) end
move = {name = "move", Poss = function(x, y, s)
  if x == y then return false end
  if not clear(x, s) then return false end
  if y ~= "table" and not clear(y, s) then return false end
  if has_fval({"on", {x, y}}, s) then return false end
  local m = has_fval({"moves", {nil}}, s)[1][1]
  local b = has_fval({"budget", {nil}}, s)[1][1]
  return m < b
end}
setlimit = {name = "setlimit", Poss = function(n, s) return true end}

local goal = {"and", {"on", {"a", "b"}}, {"on", {"b", "c"}}, {"on", {"c", "table"}}}
local one_move = {"pi", {"x", "y"}, {{"?", {"and", {"block", {"x"}}, {"place", {"y"}}}}, {"move", {"x", "y"}}}}
proc_build = {name = "build", {}, {{"star", one_move}, {"?", goal}}}
proc_build_while = {name = "build_while", {}, {{"while", {"not", goal}, one_move}}}

local PLAN = "move(c,table) move(b,c) move(a,b)"

return {
  {"do", program = {{"proc_build"}}, trace = PLAN, failure = false},
  {"solutions", program = {{"proc_build"}}, count = 1, traces = {PLAN}},
  {"do", program = {{"proc_build_while"}}, trace = PLAN, failure = false},
  {"solutions", program = {{"proc_build_while"}}, count = 1, traces = {PLAN}},
  {"do", program = {{"setlimit", {2}}, {"proc_build"}}, trace = "setlimit(2) move(b,c) move(b,table)", failure = true},
  {"holds", formula = goal, s = {{"move", {"c", "table"}}, {"move", {"b", "c"}}, {"move", {"a", "b"}}}, value = true},
  {"has_fval", atom = {"on", {nil, "table"}}, s = {{"move", {"c", "table"}}},
    value = {{"a", "table"}, {"b", "table"}, {"c", "table"}}},
}
