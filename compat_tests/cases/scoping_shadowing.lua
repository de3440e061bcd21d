-- Case: scopes: shadowing of parameters by pi/some variables, static scoping, call by
-- value, and names that are never variables (SPEC §3, rule 12).
-- Why:
--  * §3: an inner scope shadows an outer one: a pi or an if-some variable X inside a
--    procedure with parameter X binds X in its body only; after it, X is the parameter
--    again (act(c1) act(outer)). A some inside a test binds nothing outside (act(outer)).
--  * §3: procedure bodies see only their own parameters: a callee using "Y" or "Z" that
--    are its caller's variables sees constants (act(Y), act(Z)).
--  * Rule 12: a term is looked up once, in the innermost scope; a value is never looked up
--    again: q(A, B) called with ("B", "zzz") acts act(B) act(zzz); pass(B) calls q(B, "A")
--    so A = value of B, B = "A": act(v1) act(A).
--  * Rule 12: statement heads and fluent names are never variables: a parameter named
--    "act" (an action) or "c" (a fluent) does not change the head or the atom's fluent.
--  * Nested pi shadowing pi.
require "golog"

D_fluents = Set{"c", "d"}
D_act = Set{"act"}
D_proc = Set{"proc_p", "proc_if", "proc_t", "proc_caller", "proc_callee", "proc_caller2",
  "proc_callee2", "proc_q", "proc_pass", "proc_h", "proc_fl"}
c = {name = "c", arity = 1, initially = {{"c1"}, {"c2"}}}
d = {name = "d", arity = 1, initially = {{"d1"}}}
act = {name = "act", Poss = function() return true end}

proc_p = {name = "p", {"X"}, {{"pi", {"X"}, {{"?", {"c", {"X"}}}, {"act", {"X"}}}}, {"act", {"X"}}}}
proc_if = {name = "if_shadow", {"X"}, {{"if", {"some", {"X"}, {"c", {"X"}}}, {"act", {"X"}}}, {"act", {"X"}}}}
proc_t = {name = "t", {"X"}, {{"?", {"some", {"X"}, {"c", {"X"}}}}, {"act", {"X"}}}}
proc_caller = {name = "caller", {"Y"}, {{"proc_callee"}}}
proc_callee = {name = "callee", {}, {{"act", {"Y"}}}}
proc_caller2 = {name = "caller2", {}, {{"pi", {"Z"}, {{"?", {"c", {"Z"}}}, {"proc_callee2"}}}}}
proc_callee2 = {name = "callee2", {}, {{"act", {"Z"}}}}
proc_q = {name = "q", {"A", "B"}, {{"act", {"A"}}, {"act", {"B"}}}}
proc_pass = {name = "pass", {"B"}, {{"proc_q", {"B", "A"}}}}
proc_h = {name = "h", {"act"}, {{"act", {"act"}}}}
proc_fl = {name = "fl", {"c"}, {{"?", {"c", {"c"}}}, {"act", {"c"}}}}

return {
  {"do", program = {{"proc_p", {"outer"}}}, trace = "act(c1) act(outer)", failure = false},
  {"solutions", program = {{"proc_p", {"outer"}}}, count = 2, traces = {"act(c1) act(outer)", "act(c2) act(outer)"}},
  {"do", program = {{"proc_if", {"outer"}}}, trace = "act(c1) act(outer)", failure = false},
  {"do", program = {{"proc_t", {"outer"}}}, trace = "act(outer)", failure = false},
  {"do", program = {{"proc_caller", {"val"}}}, trace = "act(Y)", failure = false},
  {"do", program = {{"proc_caller2"}}, trace = "act(Z)", failure = false},
  {"do", program = {{"proc_q", {"B", "zzz"}}}, trace = "act(B) act(zzz)", failure = false},
  {"do", program = {{"proc_pass", {"v1"}}}, trace = "act(v1) act(A)", failure = false},
  {"do", program = {{"proc_h", {5}}}, trace = "act(5)", failure = false},
  {"do", program = {{"proc_fl", {"c2"}}}, trace = "act(c2)", failure = false},
  {"do", program = {{"proc_fl", {"nope"}}}, trace = "", failure = true},
  {"do", program = {{"pi", {"X"}, {{"?", {"c", {"X"}}}, {"pi", {"X"}, {{"?", {"d", {"X"}}}, {"act", {"X"}}}}, {"act", {"X"}}}}},
    trace = "act(d1) act(c1)", failure = false},
  {"holds", formula = {"some", {"X"}, {"and", {"c", {"X"}}, {"some", {"X"}, {"d", {"X"}}}}}, value = true},
  {"do", program = {{"pi", {"X"}, {{"?", {"c", {"X"}}}, {"proc_q", {"X", "X"}}}}}, trace = "act(c1) act(c1)", failure = false},
}
