-- Case: the domain may change between Do calls; a solutions iterator keeps what it read
-- (SPEC §2, rule 28, COMPATIBILITY item 16).
-- Why:
--  * §2: the sets and tables are read at every Do call. Checks run in order, so a lua check
--    that changes a global declaration is seen by the following checks: flag.initially
--    false -> ?flag fails; adding "late" to D_act (with its table) makes {late} legal;
--    replacing a Poss changes the result; removing a name makes it unknown again.
--  * Rule 28 / item 16: solutions reads the domain and the program when called; changes
--    made afterwards (a new initially, a new Poss, a changed program table) are not seen by
--    that iterator: 1 execution of {?flag; a} from the old domain; the program's second
--    statement, replaced after the call, still runs as it was. COMPATIBILITY item 17: a
--    table-valued initially is copied then too (emptied afterwards: the iterator still sees
--    {{"k"}}, a later Do sees the empty value and fails with s2 = {}).
--  * Rule 28 with rule 24: holds and has_fval called by an iterator's axiom on the situation
--    it was handed, in the call's env, see the iterator's snapshot; with another opts.env,
--    that env as it is then.
require "golog"

D_fluents = Set{"flag"}
D_act = Set{"a"}
D_proc = Set{}
flag = {name = "flag", arity = 0, initially = true}
a = {name = "a", Poss = function() return true end}

return {
  {"do", program = {{"?", {"flag"}}, {"a"}}, trace = "a", failure = false},
  {"lua", run = function(g) flag.initially = false; return true end, value = true},
  {"do", program = {{"?", {"flag"}}, {"a"}}, trace = "", failure = true},
  {"lua", run = function(g) flag.initially = function() return true end; return true end, value = true},
  {"do", program = {{"?", {"flag"}}, {"a"}}, trace = "a", failure = false},
  {"do", program = {{"late"}}, error = {"late"}},
  {"lua", run = function(g)
    D_act.late = true
    late = {name = "late", Poss = function() return true end}
    return true
  end, value = true},
  {"do", program = {{"late"}}, trace = "late", failure = false},
  {"lua", run = function(g) late.Poss = function() return false end; return true end, value = true},
  {"do", program = {{"late"}}, trace = "", failure = true},
  {"lua", run = function(g) D_act.late = nil; return true end, value = true},
  {"do", program = {{"late"}}, error = {"late"}},
  {"lua", run = function(g)
    local program = {{"?", {"flag"}}, {"a"}}
    local f, st, ctl = g.solutions(program, {})
    flag.initially = false
    a.Poss = function() return false end
    program[2] = {"nosuch_later"}
    local n, first = 0, nil
    while true do
      local s2 = f(st, ctl)
      if s2 == nil then break end
      ctl = s2
      n = n + 1
      first = first or s2[1][1]
    end
    flag.initially = true
    a.Poss = function() return true end
    return {n, first}
  end, value = {1, "a"}},
  {"do", program = {{"?", {"flag"}}, {"a"}}, trace = "a", failure = false},
  {"lua", run = function(g)
    -- COMPATIBILITY item 17: a table-valued initially is copied when solutions reads the
    -- domain: emptying it afterwards is not seen by that iterator.
    D_fluents.tv = true
    tv = {name = "tv", arity = 1, initially = {{"k"}}}
    local f, st = g.solutions({{"pi", {"X"}, {{"?", {"tv", {"X"}}}, {"a"}}}}, {})
    tv.initially[1] = nil
    local first = f(st, nil)
    local second = f(st, first)
    local later = g.Do({{"pi", {"X"}, {{"?", {"tv", {"X"}}}, {"a"}}}}, {})
    return {first ~= nil, second == nil, #later}
  end, value = {true, true, 0}},
  -- Rule 28 with rule 24: a has_fval or holds that an axiom of the iterator makes on the
  -- situation it was handed, in its call's env, answers in the iterator's snapshot: the
  -- values of 2 and 3, taken away from initially after the first execution, are still seen,
  -- so all three executions are found. With another opts.env, the helper reads that env's
  -- declarations as they are then (only 3 there), so after the first execution only 3 is
  -- possible.
  {"lua", run = function(g)
    local E = {D_fluents = {v = true}, D_act = {pick = true}, D_proc = {}}
    E.v = {arity = 1, initially = {{1}, {2}, {3}}}
    local other = {D_fluents = {v = true}, D_act = {pick = true}, D_proc = {},
      v = {arity = 1, initially = {{1}, {2}, {3}}}, pick = {Poss = function() return true end}}
    local runs = {}
    for _, helper in ipairs{"has_fval", "holds", "other env"} do
      E.v.initially = {{1}, {2}, {3}}
      other.v.initially = {{1}, {2}, {3}}
      E.pick = {Poss = function(x, s)
        if helper == "has_fval" then return g.has_fval({"v", {x}}, s) end
        if helper == "holds" then return g.holds({"v", {x}}, s) end
        return g.has_fval({"v", {x}}, s, {env = other})
      end}
      local picked = {}
      for s2 in g.solutions({{"#", {{"pick", {1}}}, {{"pick", {2}}}, {{"pick", {3}}}}}, {}, {env = E}) do
        picked[#picked + 1] = s2[1][2][1]
        E.v.initially = {{3}}
        other.v.initially = {{3}}
      end
      runs[#runs + 1] = table.concat(picked, " ")
    end
    return runs
  end, value = {"1 2 3", "1 2 3", "1 3"}},
}
