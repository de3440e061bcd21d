-- A robot's control loop on the paper's elevator (examples/elevator.lua): plan with Do from
-- what has been done so far, perform the first action of the plan, and plan again, taking in
-- what happens in the world meanwhile: here a button pressed at floor 1 once the elevator has
-- served floor 3. Run it from the repository's root:
--
--   cargo run --release -- examples/control_loop.lua
--   bash scripts/build-module.sh lua54
--   lua5.4 -e 'package.cpath = "target/modules/lua54/?.so;" .. package.cpath' examples/control_loop.lua
--
-- The situation `s` is the list of the actions performed so far, oldest first (SPEC §9). The
-- loop performs the plan's actions one at a time; a pressed button is the exogenous action
-- push(n), which the loop appends to `s` as the robot's sensors report it (Do does not check
-- the Poss of the actions it is given), and then it plans again from `s`. It prints each plan,
-- each action performed and each event, and ends when the plan is done or Do finds none.
local golog = require "golog"
dofile((arg and arg[0] and arg[0]:match("^(.*)/") or "examples") .. "/elevator.lua")

-- The domain of elevator.lua plus the exogenous action push(n): it turns the button at
-- floor n on.
D_act = Set{"turnoff", "open", "close", "up", "down", "push"}
push = {name = "push", Poss = function() return true end}
function on.push(N, prev_val) prev_val[#prev_val + 1] = {N}; return prev_val end

local function show(action)
  local args = action[2]
  return #args == 0 and action[1] or (action[1] .. "(" .. table.concat(args, ",") .. ")")
end

-- The actions of a situation from position `from` on, in the trace notation.
local function trace(s, from)
  local shown = {}
  for i = from, #s do shown[#shown + 1] = show(s[i]) end
  return table.concat(shown, " ")
end

local program, s = {{"proc_control"}}, {}

-- A plan from `s`: Do's situation, which holds s's actions first, then the new ones.
local function plan_from(s)
  local plan, failure = golog.Do(program, s)
  if failure then
    print("no plan from: " .. trace(s, 1))
    os.exit(1)
  end
  print("plan:  " .. trace(plan, #s + 1))
  return plan
end

-- What the world does: after the action at this position of `s` is performed.
local events = {[4] = {"push", {"1"}}}

local plan = plan_from(s)
while #s < #plan do
  local action = plan[#s + 1]  -- a new table of Do's, the caller's to keep
  print("do:    " .. show(action))
  s[#s + 1] = action
  local event = events[#s]
  if event then
    print("event: " .. show(event))
    s[#s + 1] = event
    plan = plan_from(s)
  end
end
print("done:  " .. trace(s, 1))
