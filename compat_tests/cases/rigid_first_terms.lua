-- Case: witnesses of an atom whose first place is known, in a fluent no action changes (a
-- native backend may find them by an index of the first terms instead of a scan): the
-- same witnesses, in the value's order, however the first term was given and however far
-- the enumeration had gone.
-- Why:
--  * §4, §15 rules 14, 16-19: the witnesses of e(K, Y) for a known K are the tuples of e's
--    value with first term K, in the order of e's value (its `initially` list: no action
--    changes e). Terms compare as Lua's raw == does: 2 and 2.0 are the same term, "1" and 1
--    are not, true is only true. So with e's list below: K = 1 gives a c f k; K = 2 and
--    K = 2.0 give b e i; K = "1" gives g; K = true gives h; K = 1.5 gives j; K = 5 none.
--  * §8 pi: the rest of each pi starts with a test, so each witness is reached in turn, and
--    a failing test moves on to the next witness after it (`?(Y == "f")` skips a and c).
--  * A first term bound by an earlier pi (k over n's 1 2 3): each k's witnesses in turn.
--  * An atom whose first place is unbound (e(X, X)): every tuple is scanned; only ("x",
--    "x") has equal places.
--  * g has e's tuples too, but drop removes (1, "c") from it: after drop, g(1, Y) gives
--    a f k; before it a c f k (a fluent an action changes is read at each situation).
require "golog"

D_fluents = Set{"e", "g", "n"}
D_act = Set{"see", "see2", "drop"}
D_proc = Set{}

local tuples = {
  {1, "a"}, {2, "b"}, {1, "c"}, {3, "d"}, {2.0, "e"}, {1, "f"}, {"1", "g"}, {true, "h"},
  {2, "i"}, {1.5, "j"}, {1, "k"}, {4, "l"}, {"x", "x"}, {"x", "y"},
}
local function copy()
  local list = {}
  for i, t in ipairs(tuples) do list[i] = {t[1], t[2]} end
  return list
end

e = {name = "e", arity = 2, initially = copy()}
g = {name = "g", arity = 2, initially = copy()}
function g.drop(prev) return Retract({1, "c"}, prev) end
n = {name = "n", arity = 1, initially = {{1}, {2}, {3}}}

see = {name = "see", Poss = function(y, s) return true end}
see2 = {name = "see2", Poss = function(k, y, s) return true end}
drop = {name = "drop", Poss = function(s) return true end}

-- pi Y. ?F(K, Y); ?true; see(Y)
local function each(fluent, k)
  return {"pi", {"Y"}, {{"?", {fluent, {k, "Y"}}}, {"?", true}, {"see", {"Y"}}}}
end
local function sees(...)
  local list = {}
  for i, y in ipairs({...}) do list[i] = "see(" .. y .. ")" end
  return list
end

local checks = {
  {"solutions", program = {each("e", 1)}, count = 4, traces = sees("a", "c", "f", "k")},
  {"solutions", program = {each("e", 2)}, count = 3, traces = sees("b", "e", "i")},
  {"solutions", program = {each("e", 2.0)}, count = 3, traces = sees("b", "e", "i")},
  {"solutions", program = {each("e", "1")}, count = 1, traces = sees("g")},
  {"solutions", program = {each("e", true)}, count = 1, traces = sees("h")},
  {"solutions", program = {each("e", 1.5)}, count = 1, traces = sees("j")},
  {"do", program = {each("e", 5)}, trace = "", failure = true},
  {"do", program = {{"pi", {"Y"}, {{"?", {"e", {1, "Y"}}}, {"?", {"=", "Y", "f"}},
    {"see", {"Y"}}}}}, trace = "see(f)", failure = false},
  {"solutions", program = {{"pi", {"K"}, {{"?", {"n", {"K"}}},
    {"pi", {"Y"}, {{"?", {"e", {"K", "Y"}}}, {"?", true}, {"see2", {"K", "Y"}}}}}}},
    count = 8, traces = {"see2(1,a)", "see2(1,c)", "see2(1,f)", "see2(1,k)",
      "see2(2,b)", "see2(2,e)", "see2(2,i)", "see2(3,d)"}},
  {"solutions", program = {{"pi", {"X"}, {{"?", {"e", {"X", "X"}}}, {"?", true},
    {"see", {"X"}}}}}, count = 1, traces = sees("x")},
  {"solutions", program = {each("g", 1)}, count = 4, traces = sees("a", "c", "f", "k")},
  {"solutions", program = {{"drop"}, each("g", 1)}, count = 3,
    traces = {"drop see(a)", "drop see(f)", "drop see(k)"}},
}
return checks
