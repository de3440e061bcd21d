-- Case: golog.solutions counts (SPEC §9, rules 17, 28), including duplicates.
-- Why:
--  * §9: one execution for every way the search reaches it. Under pi, or yields each
--    part's witnesses in turn (rule 17): c(X) or c(X) gives x, y, x, y -> 4 executions;
--    the same under a some condition of if; a plain test with the same or succeeds once
--    (§13.10) -> 1; {# a a} -> 2.
--  * Rule 17: inside an enumeration, or yields each part's witnesses in turn, a part with no
--    unbound variable at most one: (c(X) and (true or true)) gives each X twice (4), also
--    in the list form with a 3-part or whose third part is false; a nested some or a not
--    succeeds at most once: 2.
--  * 0 executions: ?false, {"#"}, an impossible action.
--  * The first execution is what Do returns; solutions starts from the given s.
--  * Rule 28: after nil the iterator keeps returning nil; after an error it returns nil
--    (max_steps = 0 raises at the first reach, rule 25).
--  * limit stops an infinite enumeration (star of an always-possible action).
require "golog"

D_fluents = Set{"seen"}
D_act = Set{"act", "open", "never"}
D_proc = Set{}
-- seen: the arguments of act performed so far.
seen = {name = "seen", arity = 1, initially = {}}
function seen.act(x, prev, s) prev[#prev + 1] = {x}; return prev end
act = {name = "act", Poss = function(x, s) return true end}
open = {name = "open", Poss = function(s) return true end}
never = {name = "never", Poss = function(s) return false end}

D_fluents.c = true
c = {name = "c", arity = 1, initially = {{"x"}, {"y"}}}

return {
  {"solutions", program = {{"pi", {"X"}, {{"?", {"or", {"c", {"X"}}, {"c", {"X"}}}}, {"act", {"X"}}}}},
    count = 4, traces = {"act(x)", "act(y)", "act(x)", "act(y)"}},
  {"solutions", program = {{"if", {"some", {"X"}, {"or", {"c", {"X"}}, {"c", {"X"}}}}, {"act", {"X"}}}},
    count = 4, traces = {"act(x)", "act(y)", "act(x)", "act(y)"}},
  {"solutions", program = {{"?", {"or", {"c", {"x"}}, {"c", {"x"}}}}, {"open"}}, count = 1, traces = {"open"}},
  {"solutions", program = {{"pi", {"X"}, {{"?", {"and", {"c", {"X"}}, {"or", true, true}}}, {"act", {"X"}}}}},
    count = 4, traces = {"act(x)", "act(x)", "act(y)", "act(y)"}},
  {"solutions", program = {{"pi", {"X"}, {{"?", {{"c", {"X"}}, {"or", {"c", {"x"}}, {"c", {"y"}}, false}}}, {"act", {"X"}}}}},
    count = 4, traces = {"act(x)", "act(x)", "act(y)", "act(y)"}},
  {"solutions", program = {{"pi", {"X"}, {{"?", {"and", {"c", {"X"}}, {"some", {"Y"}, {"c", {"Y"}}}}}, {"act", {"X"}}}}},
    count = 2, traces = {"act(x)", "act(y)"}},
  {"solutions", program = {{"pi", {"X"}, {{"?", {"and", {"c", {"X"}}, {"not", {"not", {"or", true, true}}}}}, {"act", {"X"}}}}},
    count = 2},
  {"solutions", program = {{"?", {"some", {"X"}, {"or", {"c", {"X"}}, {"c", {"X"}}}}}, {"open"}}, count = 1},
  {"solutions", program = {{"#", {"open"}, {"open"}}}, count = 2, traces = {"open", "open"}},
  {"solutions", program = {{"?", false}}, count = 0},
  {"solutions", program = {{"#"}}, count = 0},
  {"solutions", program = {{"never"}}, count = 0},
  {"solutions", program = {{"open"}}, s = {{"act", {1}}}, count = 1, traces = {"act(1) open"}},
  {"solutions", program = {{"star", {"open"}}}, limit = 5, count = 5, traces = {"", "open", "open open",
    "open open open", "open open open open"}},
  {"solutions", program = {{"pi", {"X"}, {{"?", {"c", {"X"}}}, {"act", {"X"}}}}, {"#", {"open"}, {}}},
    count = 4, traces = {"act(x) open", "act(x)", "act(y) open", "act(y)"}},
  {"lua", run = function(g)
    local f, st, ctl = g.solutions({{"#", {"open"}, {"act", {1}}}}, {})
    local r1 = f(st, ctl); local r2 = f(st, r1); local r3 = f(st, r2); local r4 = f(st, r3)
    return {type(r1), type(r2), r3 == nil, r4 == nil, r1[1][1], r2[1][1]}
  end, value = {"table", "table", true, true, "open", "act"}},
  {"lua", run = function(g)
    local f, st, ctl = g.solutions({{"open"}}, {}, {max_steps = 0})
    local ok, e = pcall(f, st, ctl)
    local r = f(st, ctl)
    return {ok, type(e) == "string" and e:find("max_steps (0) exhausted", 1, true) ~= nil, r == nil}
  end, value = {false, true, true}},
  {"lua", run = function(g)
    local program = {{"pi", {"X"}, {{"?", {"c", {"X"}}}, {"act", {"X"}}}}}
    local first = g.Do(program, {})
    local n, firsts = 0, nil
    for s2 in g.solutions(program, {}) do
      n = n + 1
      if n == 1 then firsts = s2 end
    end
    return {n, first[1][2][1], firsts[1][2][1]}
  end, value = {2, "x", "x"}},
}
