-- Case: shared tables (SPEC §15 rule 3): legal, and checked in time linear in the distinct
-- tables.
-- Why:
--  * Rule 3: a table may occur any number of times in a program; only a table that contains
--    itself is a cycle. The same statement table twice runs twice: a a.
--  * A DAG of depth 40 in which each level holds the previous level twice has 2^40 paths but
--    41 distinct tables: checking and lowering must be fast. Placed behind a failing test
--    (in a # branch), it is never run: the other branch gives "a".
--  * Formulas: 40 levels of {"or", f, f} over true hold (lazy or, rule 16, takes the leftmost
--    path: 40 steps); 40 levels of {"and", f, f} over false fail at once.
--  * Shared formula and statement tables across a procedure body and the program.
--  * The driver's own copy and comparison of inputs are memoized, so they are linear too.
require "golog"

D_fluents = Set{"p"}
D_act = Set{"a"}
D_proc = Set{"proc_shared"}
p = {name = "p", arity = 0, initially = true}
a = {name = "a", Poss = function() return true end}

local st = {"a"}
local dag = {st}
for i = 1, 40 do dag = {dag, dag} end
local f_or = true
for i = 1, 40 do f_or = {"or", f_or, f_or} end
local f_and = false
for i = 1, 40 do f_and = {"and", f_and, f_and} end
local cond = {"p"}
proc_shared = {name = "shared", {}, {st, {"?", cond}, {"?", f_or}}}

return {
  {"do", program = {st, st}, trace = "a a", failure = false},
  {"do", program = {{"#", {{"?", false}, dag}, st}}, trace = "a", failure = false},
  {"holds", formula = f_or, value = true},
  {"holds", formula = f_and, value = false},
  {"do", program = {{"?", f_or}, {"if", cond, st}, {"proc_shared"}, {"?", cond}}, trace = "a a", failure = false},
  {"solutions", program = {{"#", st, st, {{"?", f_and}, dag}}}, count = 2, traces = {"a", "a"}},
}
