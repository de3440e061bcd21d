-- The paper's elevator (SPEC.md §14), in the paper's format.
require "golog"

D_fluents = Set{"on", "currentFloor"}
D_act = Set{"turnoff", "open", "close", "up", "down"}
D_proc = Set{"proc_goFloor", "proc_serve", "proc_park", "proc_control"}

on = {name = "on", arity = 1}
function on.initially() return {{"3"}, {"5"}} end
function on.turnoff(N, prev_val) return Retract({N}, prev_val) end

currentFloor = {name = "currentFloor", arity = 1}
function currentFloor.initially() return {{"4"}} end
function currentFloor.up(N) return {{N}} end
function currentFloor.down(N) return {{N}} end

local function floor_in(s)
  return tonumber(has_fval({"currentFloor", {nil}}, s)[1][1])
end

up = {name = "up"}
function up.Poss(N, s) return floor_in(s) < tonumber(N) end
down = {name = "down"}
function down.Poss(N, s) return floor_in(s) > tonumber(N) end
turnoff = {name = "turnoff"}
function turnoff.Poss(N, s) return has_fval({"on", {N}}, s) end
open = {name = "open"}
function open.Poss(s) return true end
close = {name = "close"}
function close.Poss(s) return true end

proc_goFloor = {name = "goFloor", {"N"},
  {{"#", {"#", {"?", {{"currentFloor", {"N"}}}}, {"up", {"N"}}}, {"down", {"N"}}}}}
proc_serve = {name = "serve", {"N"},
  {{"proc_goFloor", {"N"}}, {"turnoff", {"N"}}, {"open", {}}, {"close", {}}}}
proc_park = {name = "park", {},
  {{"if", {"currentFloor", {"0"}}, {"open"}, {{"down", {"0"}}, {"open"}}}}}
proc_control = {name = "control", {},
  {{"while", {"some", {"n"}, {"on", {"n"}}}, {{"proc_serve", {"n"}}}}, {"proc_park"}}}
