-- Case: which error is reported when an input has several (COMPATIBILITY item 11).
-- Why:
--  * Item 11: the order of static checks is: the arguments of the call, then opts (env,
--    max_steps, max_depth), then the declarations (D_fluents, D_act, D_proc, names in byte
--    order), then s, then the program, then the procedure bodies (names in byte order).
--  * So: bad max_steps + unknown statement -> max_steps; a fluent without arity + an action
--    without Poss -> the fluent; two actions without Poss -> the byte-smaller name ("Ab"
--    before "ab" before "b"); a bad declaration + an unknown name in s -> the declaration;
--    an unknown name in s + one in the program -> s's; an unknown name in the program + one
--    in a procedure body -> the program's; two bad procedure bodies -> the byte-smaller
--    procedure name's; bad max_depth after max_steps -> max_steps.
require "golog"

local yes = function() return true end
local function env(modify)
  local E = {
    D_fluents = {p = true},
    D_act = {a = true},
    D_proc = {},
    p = {name = "p", arity = 0, initially = true},
    a = {name = "a", Poss = yes},
  }
  modify(E)
  return E
end

return {
  {"do", program = {{"nosuch_p"}}, opts = {max_steps = 1.5}, error = {"max_steps"}},
  {"do", program = {}, opts = {max_steps = -1, max_depth = -1}, error = {"max_steps"}},
  {"do", program = {}, opts = {env = env(function(E)
    E.p.arity = nil
    E.a.Poss = nil
  end)}, error = {"D_fluents.p"}},
  {"do", program = {}, opts = {env = env(function(E)
    E.D_act = {b = true, ab = true, Ab = true}
    E.b = {name = "b"}; E.ab = {name = "ab"}; E.Ab = {name = "Ab"}
  end)}, error = {"D_act.Ab"}},
  {"do", program = {}, opts = {env = env(function(E)
    E.D_act = {b = true, ab = true}
    E.b = {name = "b"}; E.ab = {name = "ab"}
  end)}, error = {"D_act.ab"}},
  {"do", program = {}, s = {{"nosuch_s"}}, opts = {env = env(function(E) E.a.Poss = nil end)}, error = {"D_act.a"}},
  {"do", program = {{"nosuch_p"}}, s = {{"nosuch_s"}}, opts = {env = env(function(E) end)}, error = {"nosuch_s"}},
  {"do", program = {{"nosuch_p"}}, opts = {env = env(function(E)
    E.D_proc = {proc_x = true}
    E.proc_x = {{}, {{"nosuch_body"}}}
  end)}, error = {"nosuch_p"}},
  {"do", program = {}, opts = {env = env(function(E)
    E.D_proc = {proc_b = true, proc_a = true}
    E.proc_b = {{}, {{"nosuch_in_b"}}}
    E.proc_a = {{}, {{"nosuch_in_a"}}}
  end)}, error = {"nosuch_in_a"}},
}
