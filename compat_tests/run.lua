-- Command-line runner for the compat corpus.
--
--   lua compat_tests/run.lua --impl reference|native|preloaded [-v] [--in-coroutine] FILES...
--
-- Works from any working directory: the repository root is derived from this file's path
-- (arg[0]). Case FILES are taken as given (relative to the current directory).
--   --impl reference  puts <root>/lua/?.lua first on package.path
--   --impl native     puts <root>/target/modules/<host>/?.so first on package.cpath,
--                     <host> = luajit | lua51 | lua54, detected from the interpreter
--   --impl preloaded  uses whatever `require "golog"` already gives
-- Prints the driver's lines and closes with `compat: N passed, N failed`; exits 1 when a
-- check failed (or on bad usage), 0 otherwise.

local function usage(msg)
  io.stderr:write("run.lua: ", msg, "\n",
    "usage: lua compat_tests/run.lua --impl reference|native|preloaded [-v] [--in-coroutine] FILES...\n")
  os.exit(1)
end

local script = (arg and arg[0]) or "compat_tests/run.lua"
local dir = script:match("^(.*)[/\\][^/\\]*$") or "."
local root
if dir == "compat_tests" then
  root = "."
elseif dir:match("[/\\]compat_tests$") then
  root = dir:match("^(.*)[/\\]compat_tests$")
  if root == "" then root = "/" end
else
  root = dir .. "/.."
end

local impl, verbose, in_coroutine, files = nil, false, false, {}
local i = 1
while arg and arg[i] do
  local a = arg[i]
  if a == "--impl" then
    i = i + 1
    impl = arg[i]
  elseif a:match("^%-%-impl=") then
    impl = a:sub(8)
  elseif a == "-v" or a == "--verbose" then
    verbose = true
  elseif a == "--in-coroutine" then
    in_coroutine = true
  elseif a:sub(1, 1) == "-" and a ~= "-" then
    usage("unknown option " .. a)
  else
    files[#files + 1] = a
  end
  i = i + 1
end

if impl ~= "reference" and impl ~= "native" and impl ~= "preloaded" then
  usage("--impl must be reference, native or preloaded")
end
if #files == 0 then usage("no case files given") end

local host
if rawget(_G, "jit") then
  host = "luajit"
elseif _VERSION == "Lua 5.1" then
  host = "lua51"
elseif _VERSION == "Lua 5.4" then
  host = "lua54"
else
  usage("unsupported host " .. tostring(_VERSION))
end

if impl == "reference" then
  package.path = root .. "/lua/?.lua;" .. package.path
elseif impl == "native" then
  package.cpath = root .. "/target/modules/" .. host .. "/?.so;" .. package.cpath
end

local run = dofile(root .. "/compat_tests/driver.lua")
local passed, failed
if in_coroutine then
  -- Every check runs inside a coroutine, as in a robot whose behaviours are coroutines:
  -- where a yield could pass through, the reference runs each call as a coroutine of its
  -- own (COMPATIBILITY item 25), and the results must not change.
  local co = coroutine.create(function() return run(impl, files, { verbose = verbose }) end)
  local ok, p, f = coroutine.resume(co)
  if not ok then error(p, 0) end
  if coroutine.status(co) ~= "dead" then
    print("compat: the driver's coroutine yielded (a yield escaped a golog call)")
    os.exit(1)
  end
  passed, failed = p, f
else
  passed, failed = run(impl, files, { verbose = verbose })
end
print(string.format("compat: %d passed, %d failed", passed, failed))
if failed > 0 then os.exit(1) end
os.exit(0)
