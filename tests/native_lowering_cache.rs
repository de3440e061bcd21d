//! The lowering cache (src/lowering_cache.rs): a `Do` after the domain or program changed
//! in any way the lowering reads must give what a fresh Lua state gives (SPEC §2: the sets
//! and tables are read at every call). Each case changes one thing between two calls of
//! `Do` with the same program table; the second call's outcome (trace and failure flag, or
//! the error) must equal the outcome in a state where the change was made before any call,
//! and must differ from the first call's outcome (so a cache that missed the change fails).
//! The cases run twice: with the check's native pass, and with env given a metatable (the
//! check's Lua loop).

mod native_common;
use native_common::*;

/// Runs `Do(prog, {})`, giving the trace (each argument with its type and, on Lua 5.4,
/// number subtype) and failure flag, or the error message.
const OUTCOME: &str = r#"
function outcome()
  local ok, s, failure = pcall(Do, prog, {})
  if not ok then return "error: " .. tostring(s) end
  local parts = {}
  for i = 1, #s do
    local args = {}
    for j, a in ipairs(s[i][2]) do
      args[j] = tostring(a) .. ":" .. ((math.type and math.type(a)) or type(a))
    end
    parts[i] = s[i][1] .. "(" .. table.concat(args, ",") .. ")"
  end
  return table.concat(parts, " ") .. (failure and " [failure]" or "")
end
"#;

struct Case {
    name: &'static str,
    /// Run before the first call in both states (sets up what the change changes).
    setup: &'static str,
    change: &'static str,
}

const CASES: &[Case] = &[
    Case {
        name: "action removed from D_act",
        setup: "",
        change: "D_act.close = nil",
    },
    Case {
        name: "name added to D_act",
        setup: "",
        change: "D_act.jump = true",
    },
    Case {
        name: "set value not true",
        setup: "",
        change: "D_fluents.on = 'yes'",
    },
    Case {
        name: "fluent arity",
        setup: "",
        change: "on.arity = 2",
    },
    Case {
        name: "initially function replaced",
        setup: "",
        change: "on.initially = function() return {{'5'}} end",
    },
    Case {
        name: "initially becomes a value",
        setup: "",
        change: "currentFloor.initially = {{'1'}}",
    },
    Case {
        name: "initially value changed in place",
        setup: "on.initially = {{'3'}, {'5'}}",
        change: "table.insert(on.initially, {'1'})",
    },
    Case {
        name: "initially value replaced by another table",
        setup: "on.initially = {{'3'}, {'5'}}",
        change: "on.initially = {{'5'}}",
    },
    Case {
        name: "initially value replaced by a function",
        setup: "on.initially = {{'3'}, {'5'}}",
        change: "on.initially = function() return {{'3'}} end",
    },
    Case {
        name: "initially value replaced by a bad value",
        setup: "on.initially = {{'3'}, {'5'}}",
        change: "on.initially = {{'3', '4'}}",
    },
    Case {
        name: "initially tuple changed in place",
        setup: "on.initially = {{'3'}, {'5'}}",
        change: "on.initially[1][1] = '2'",
    },
    Case {
        name: "effect axiom replaced",
        setup: "",
        change: "on.turnoff = function(N, prev) return {} end",
    },
    Case {
        name: "effect axiom added",
        setup: "",
        change: "on.open = function(prev) return {} end",
    },
    Case {
        name: "Poss replaced",
        setup: "",
        change: "turnoff.Poss = function() return false end",
    },
    Case {
        name: "Poss removed",
        setup: "",
        change: "turnoff.Poss = nil",
    },
    Case {
        name: "statement removed from a body",
        setup: "",
        change: "proc_serve[2][4] = nil",
    },
    Case {
        name: "statement replaced in a body",
        setup: "",
        change: "proc_serve[2][3] = {'close', {}}",
    },
    Case {
        name: "statement appended to a body",
        setup: "",
        change: "table.insert(proc_serve[2], {'open', {}})",
    },
    Case {
        name: "parameter renamed",
        setup: "",
        change: "proc_serve[1][1] = 'M'",
    },
    Case {
        name: "formula changed deep inside",
        setup: "",
        change: "proc_park[2][1][2] = {'currentFloor', {'5'}}",
    },
    Case {
        name: "atom argument changed in place",
        setup: "",
        change: "proc_park[2][1][2][2][1] = '5'",
    },
    Case {
        name: "procedure gains index 3",
        setup: "",
        change: "proc_park[3] = {}",
    },
    Case {
        name: "a body gets a metatable, then loses a statement",
        setup: "",
        change: "setmetatable(proc_serve[2], {__index = function() return {'close', {}} end, \
                 __len = function() return 4 end}); proc_serve[2][4] = nil",
    },
    Case {
        name: "program changed in place",
        setup: "",
        change: "prog[1][1] = 'proc_park'",
    },
    Case {
        name: "declaration table replaced in env",
        setup: "",
        change: "close = {name = 'close', Poss = function() return false end}",
    },
    Case {
        // The check compares tables by identity: an __eq that claims equality is not asked
        // (Lua 5.4 and LuaJIT ask either operand's __eq; Lua 5.1 only when both share it).
        name: "declaration table replaced by one whose __eq says equal",
        setup: "",
        change: "close = setmetatable({name = 'close', Poss = function() return false end}, \
                 {__eq = function() return true end})",
    },
    Case {
        name: "a set loses a key and gets a metatable that offers it",
        setup: "",
        change: "D_act.close = nil; \
                 setmetatable(D_act, {__index = function(t, k) return k == 'close' or nil end})",
    },
    Case {
        name: "unreached procedure added",
        setup: "",
        change: "D_proc.proc_extra = true; proc_extra = {name = 'x', {}, {{'nosuch'}}}",
    },
    Case {
        name: "number subtype of an argument",
        setup: "prog = {{'down', {1}}}",
        change: "prog[1][2][1] = 1.0",
    },
    Case {
        name: "sign of a zero argument",
        setup: "prog = {{'down', {0.0}}}",
        change: "prog[1][2][1] = -0.0",
    },
    Case {
        name: "string argument to number",
        setup: "prog = {{'down', {'1'}}}",
        change: "prog[1][2][1] = 1",
    },
];

fn state(setup: &str) -> mlua::Result<mlua::Lua> {
    let lua = elevator()?;
    lua.load(TRACE).exec()?;
    lua.load(OUTCOME).exec()?;
    lua.load("golog = require \"golog\"; prog = {{'proc_control'}}")
        .exec()?;
    lua.load(setup).exec()?;
    Ok(lua)
}

/// Runs every case of `CASES` (on Lua 5.1 and LuaJIT, whose numbers have no subtype, not
/// the one that changes only a subtype), with `env_setup` run first in both states.
fn run_cases(env_setup: &str) -> mlua::Result<()> {
    let mut failures = Vec::new();
    for case in CASES {
        if !cfg!(feature = "lua54") && case.name == "number subtype of an argument" {
            continue;
        }
        let setup = format!("{env_setup}\n{}", case.setup);
        let cached = state(&setup)?;
        let before: String = eval(&cached, "return outcome()")?;
        // Three calls before the change: the second and the third reuse the lowering after
        // checking its reads (lowering_cache.rs), so the change below meets that check.
        for _ in 0..2 {
            let again: String = eval(&cached, "return outcome()")?;
            assert_eq!(before, again, "{}: the same call again differs", case.name);
        }
        cached.load(case.change).exec()?;
        let after: String = eval(&cached, "return outcome()")?;

        let fresh = state(&setup)?;
        fresh.load(case.change).exec()?;
        let expected: String = eval(&fresh, "return outcome()")?;

        if expected == before {
            failures.push(format!(
                "{}: the change is not observable ({expected})",
                case.name
            ));
        } else if after != expected {
            failures.push(format!(
                "{}: after the change got {after:?}, a fresh state gives {expected:?}",
                case.name
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    Ok(())
}

/// The reads are checked in one pass over the C API (`raw_lua::reads_unchanged`).
#[test]
fn a_change_between_calls_is_seen_as_by_a_fresh_state() -> mlua::Result<()> {
    run_cases("")
}

/// With a metatable on env (the global table here), whose `__index` ordinary indexing may
/// run, the reads are checked by the Lua loop (`unchanged` in `api.lua`) instead.
#[test]
fn a_change_is_seen_too_when_env_has_a_metatable() -> mlua::Result<()> {
    run_cases("setmetatable(_G, {__index = function() return nil end})")
}

#[test]
fn changing_back_is_seen_too() -> mlua::Result<()> {
    let lua = state("")?;
    let first: String = eval(&lua, "return outcome()")?;
    lua.load("saved = proc_serve[2][4]; proc_serve[2][4] = nil")
        .exec()?;
    let changed: String = eval(&lua, "return outcome()")?;
    lua.load("proc_serve[2][4] = saved").exec()?;
    let back: String = eval(&lua, "return outcome()")?;
    assert_ne!(first, changed);
    assert_eq!(first, back);
    Ok(())
}

#[test]
fn solutions_iterator_keeps_its_snapshot_when_the_cache_is_reused() -> mlua::Result<()> {
    let lua = state("on.initially = {{'3'}, {'5'}}")?;
    let counts: (i64, i64) = eval(
        &lua,
        r#"
        local it = golog.solutions(prog, {})
        local first = trace(it())
        table.insert(on.initially, {'1'})    -- not seen by the running iterator
        local n = 1
        while it() do n = n + 1 end
        local m = 0
        for s in golog.solutions(prog, {}) do m = m + 1 end  -- a new call sees it
        return n, m
        "#,
    )?;
    assert_eq!(counts.0, 2, "the running iterator saw a later change");
    assert_eq!(counts.1, 6, "a new call did not see the change");
    Ok(())
}

/// The Lua strings of a reused lowering's own names are kept from one call to the next
/// (lua_host.rs, `BaseStrings`), while a string a search makes (here from an effect axiom) is
/// its own: a `Do` that runs between two steps of a `solutions` iterator over the same
/// program, and makes a different new string, must not change what the iterator's axioms are
/// given.
#[test]
fn a_search_keeps_its_own_new_strings_while_another_reuses_the_lowering() -> mlua::Result<()> {
    let lua = lua()?;
    let given: String = eval(
        &lua,
        r##"
        local golog = require "golog"
        D_fluents = Set{"tag"}
        D_act = Set{"make", "say", "say_again"}
        D_proc = {}
        tag = {name = "tag", arity = 1, initially = {}}
        function tag.make(prev) return {{next_tag}} end
        make = {name = "make", Poss = function() return true end}
        heard = {}
        say = {name = "say", Poss = function(x) heard[#heard + 1] = "say " .. x; return true end}
        say_again = {name = "say_again",
          Poss = function(x) heard[#heard + 1] = "again " .. x; return true end}
        prog = {{"make", {}}, {"pi", {"x"}, {{"?", {"tag", {"x"}}},
          {"#", {"say", {"x"}}, {"say_again", {"x"}}}}}}
        next_tag = "at lowering"
        Do(prog, {})                      -- lowers
        next_tag = "first new"
        local it = golog.solutions(prog, {})
        it()                              -- say("first new")
        next_tag = "second new"
        Do(prog, {})                      -- reuses the lowering: say("second new")
        it()                              -- the iterator again: say_again("first new")
        return table.concat(heard, "; ")
        "##,
    )?;
    assert_eq!(
        given, "say at lowering; say first new; say second new; again first new",
        "an axiom was given another search's string"
    );
    Ok(())
}
