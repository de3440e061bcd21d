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

/// `outcome_of(program, opts)` runs `Do(program, {}, opts)`, giving the trace (each argument
/// with its type and, on Lua 5.4, number subtype) and failure flag, or the error message;
/// `outcome()` is that of `prog`.
const OUTCOME: &str = r#"
function outcome() return outcome_of(prog) end
function outcome_of(program, opts)
  local ok, s, failure = pcall(Do, program, {}, opts)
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

/// `golog.solutions` of a program lowered on a kept domain lowering (after a `Do` of another
/// program) gives every execution that program gives as a state's first call, in the same
/// order, and an iterator still running keeps its lowering while other programs are lowered
/// on the same domain.
#[test]
fn solutions_of_a_program_lowered_on_the_kept_domain() -> mlua::Result<()> {
    const PROGRAMS: &str = r#"
        function all(program)
          local seen = {}
          for s in golog.solutions(program, {}) do seen[#seen + 1] = trace(s) end
          return table.concat(seen, " | ")
        end
        choice = {{'#', {'proc_serve', {'3'}}, {'proc_serve', {'5'}}}, {'proc_park'}}
        doors = {{'#', {'open'}, {'close'}}, {'proc_park'}}
    "#;
    let cached = state(PROGRAMS)?;
    let got: (String, String) = eval(
        &cached,
        r#"
        Do({{'proc_control'}}, {})
        local choice_all = all(choice)
        local it = golog.solutions(doors, {})
        local seen = {trace(it())}
        for k = 0, 7 do Do({{'proc_goFloor', {tostring(k)}}}, {}) end
        for s in it do seen[#seen + 1] = trace(s) end
        return choice_all, table.concat(seen, " | ")
        "#,
    )?;
    let first_call = |program: &str| -> mlua::Result<String> {
        eval(&state(PROGRAMS)?, &format!("return all({program})"))
    };
    assert_eq!(got.0, first_call("choice")?);
    assert_eq!(got.1, first_call("doors")?);
    for executions in [&got.0, &got.1] {
        assert_eq!(
            executions.matches(" | ").count(),
            1,
            "two executions: {executions}"
        );
    }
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

/// A program written anew in each call (`Do({{"proc_control"}}, {})`, a control loop's usual
/// way) is compared with the program a kept lowering was made for (lowering_cache.rs,
/// `copied_entry`): a copy reuses that lowering, anything else lowers afresh. Each case calls
/// `Do` with a first program, then with a second, a new table; the second call's outcome (with
/// `max_steps` where a case needs the path of a statement in the error) must be what a fresh
/// state gives for it (`OUTCOME`'s `outcome_of`).
struct CopyCase {
    name: &'static str,
    /// Defines `first` and `second` (functions making the programs) and `opts` (which they
    /// may set).
    programs: &'static str,
    /// Run between the two calls.
    between: &'static str,
    /// Whether `between` changes what the second call gives (checked: without it, a fresh
    /// state gives something else). The cases that change only the first program, or that show
    /// which of two errors comes first, do not.
    between_shows: bool,
}

const COPY_CASES: &[CopyCase] = &[
    CopyCase {
        name: "the same program, a new table",
        programs: "function first() return {{'proc_control'}} end; second = first",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "another procedure",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'proc_park'}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "an argument deep inside",
        programs: "function first() return {{'proc_serve', {'5'}}} end
                   function second() return {{'proc_serve', {'3'}}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "zero and minus zero",
        // Minus zero made at run time: Lua 5.1 folds the constant -0.0 into 0.
        programs: "local zero = 0.0
                   function first() return {{'proc_goFloor', {zero}}} end
                   function second() return {{'proc_goFloor', {-zero}}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "a single statement instead of a list of one",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {'proc_control'} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "an integer and a float",
        programs: "function first() return {{'proc_goFloor', {5}}} end
                   function second() return {{'proc_goFloor', {5.0}}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "a statement more",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'proc_control'}, {'open'}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "a key besides the list",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'proc_control'}, x = 1} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "a cycle in the new table",
        programs: "function first() return {{'proc_control'}} end
                   function second() local t = {{'proc_control'}}; t[1][2] = t; return t end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "a metatable on the new table",
        programs: "function first() return {{'proc_control'}} end
                   function second() return setmetatable({{'proc_control'}}, {}) end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "the first shares a statement, the copy has two",
        programs: "function first() local a = {'open'}; return {a, {'close'}, a} end
                   function second() return {{'open'}, {'close'}, {'open'}} end
                   opts = {max_steps = 2}",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "the first has two statements, the copy shares one",
        programs: "function first() return {{'open'}, {'close'}, {'open'}} end
                   function second() local a = {'open'}; return {a, {'close'}, a} end
                   opts = {max_steps = 2}",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "the program holds a procedure body's statement",
        programs: "function first() return {proc_serve[2][3], {'close'}} end
                   function second() return {{'open', {}}, {'close'}} end
                   opts = {max_steps = 0}",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "env's __index changes the copy while the reads are checked",
        programs: "opts = {env = setmetatable({}, {__index = function(_, k)
                     if k == 'D_act' and armed then prog_now[1][1] = 'proc_park' end
                     return _G[k]
                   end})}
                   function first() return {{'proc_control'}} end
                   function second() prog_now = {{'proc_control'}}; armed = true; return prog_now end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "a procedure changed between the calls",
        programs: "function first() return {{'proc_control'}} end; second = first",
        between: "proc_serve[2][4] = nil",
        between_shows: true,
    },
    CopyCase {
        name: "the first program changed after its call into the second",
        programs: "kept = {{'proc_park'}}; function first() return kept end
                   function second() return {{'proc_control'}} end",
        between: "kept[1][1] = 'proc_control'",
        between_shows: false,
    },
    // A second program that is not a copy of the first is lowered on the domain lowering the
    // first call kept (lowering_cache.rs, `Found::Domain`) while that one's reads are unchanged.
    CopyCase {
        name: "another program with an unknown action",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'open'}, {'jump'}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "another program with a procedure called with too many arguments",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'proc_park', {'1'}}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "another program whose unbound variable is named in the error",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'proc_serve', {'n'}}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "another program, its statements named in a max_steps error",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'open'}, {'close'}, {'open'}} end
                   opts = {max_steps = 2}",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "another program holding a procedure body's statement",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {proc_serve[2][3], {'close'}} end
                   opts = {max_steps = 0}",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "another program with a pi and a while",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'while', {'some', {'n'}, {'on', {'n'}}},
                     {'pi', {'m'}, {'?', {'on', {'m'}}}, {'proc_serve', {'m'}}}}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "another program after a procedure changed",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'proc_serve', {'3'}}} end",
        between: "proc_serve[2][4] = nil",
        between_shows: true,
    },
    CopyCase {
        name: "another program after a procedure got an error",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'proc_serve', {'3'}}} end",
        between: "proc_park[2] = {{'nosuch'}}",
        between_shows: true,
    },
    CopyCase {
        name: "another program with an error after a procedure got one (the program's first)",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'jump'}} end",
        between: "proc_park[2] = {{'nosuch'}}",
        between_shows: false,
    },
    CopyCase {
        name: "another program after an action left D_act",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'close'}} end",
        between: "D_act.close = nil",
        between_shows: true,
    },
    CopyCase {
        name: "another program after a declaration table was replaced in env",
        programs: "function first() return {{'proc_control'}} end
                   function second() return {{'open'}, {'close'}} end",
        between: "close = {name = 'close', Poss = function() return false end}",
        between_shows: true,
    },
    CopyCase {
        name: "another program after an initially value changed in place",
        programs: "on.initially = {{'3'}, {'5'}}
                   function first() return {{'proc_control'}} end
                   function second() return {{'proc_control'}, {'open'}} end",
        between: "table.insert(on.initially, {'1'})",
        between_shows: true,
    },
    CopyCase {
        name: "another program after a first whose program had an error",
        programs: "function first() return {{'nosuch'}} end
                   function second() return {{'proc_park'}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "env's __index calls Do with a third program while the domain's reads are checked",
        programs: "opts = {env = setmetatable({}, {__index = function(_, k)
                     if k == 'D_act' and armed then armed = false; Do({{'proc_park'}}, {}, opts) end
                     return _G[k]
                   end})}
                   function first() return {{'proc_control'}} end
                   function second() armed = true; return {{'proc_serve', {'3'}}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "env's __index calls Do with the second program itself while its reads are checked",
        programs: "opts = {env = setmetatable({}, {__index = function(_, k)
                     if k == 'D_act' and armed then armed = false; Do(prog_now, {}, opts) end
                     return _G[k]
                   end})}
                   function first() return {{'proc_control'}} end
                   function second() prog_now = {{'proc_serve', {'5'}}}; armed = true; return prog_now end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "env's __index changes a procedure while the domain's reads are checked",
        programs: "opts = {env = setmetatable({}, {__index = function(_, k)
                     if k == 'D_act' and armed then armed = false; proc_serve[2][4] = nil end
                     return _G[k]
                   end})}
                   function first() return {{'proc_control'}} end
                   function second() armed = true; return {{'proc_serve', {'3'}}} end",
        between: "",
        between_shows: false,
    },
    CopyCase {
        name: "another program in another env",
        programs: "other = setmetatable({}, {__index = _G})
                   other.proc_park = {name = 'park', {}, {{'open'}}}
                   function first() opts = {env = other}; return {{'proc_park'}} end
                   function second() opts = nil; return {{'proc_park'}, {'close'}} end",
        between: "",
        between_shows: false,
    },
];

/// The calls of a copy case: the program is made first, since making it may set `opts`.
const FIRST_CALL: &str = "local program = first(); return outcome_of(program, opts)";
const SECOND_CALL: &str = "local program = second(); return outcome_of(program, opts)";

fn copy_state(env_setup: &str, case: &CopyCase) -> mlua::Result<mlua::Lua> {
    let lua = elevator()?;
    lua.load(OUTCOME).exec()?;
    lua.load(env_setup).exec()?;
    lua.load(case.programs).exec()?;
    Ok(lua)
}

fn run_copy_cases(env_setup: &str, cases: &[CopyCase]) -> mlua::Result<()> {
    let mut failures = Vec::new();
    for case in cases {
        let cached = copy_state(env_setup, case)?;
        let _: String = eval(&cached, FIRST_CALL)?;
        cached.load(case.between).exec()?;
        let after: String = eval(&cached, SECOND_CALL)?;

        let fresh = copy_state(env_setup, case)?;
        fresh.load(case.between).exec()?;
        let expected: String = eval(&fresh, SECOND_CALL)?;
        // A change between the calls must show in the second call's outcome: else a cache that
        // missed it would pass.
        let unseen = if !case.between_shows {
            None
        } else {
            let without = copy_state(env_setup, case)?;
            Some(eval::<String>(&without, SECOND_CALL)?)
        };
        if unseen.as_ref() == Some(&expected) {
            failures.push(format!(
                "{}: the change between the calls is not observable ({expected})",
                case.name
            ));
        } else if after != expected {
            failures.push(format!(
                "{}: got {after:?}, a fresh state gives {expected:?}",
                case.name
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    Ok(())
}

#[test]
fn a_new_program_table_each_call_is_lowered_as_a_fresh_state_would() -> mlua::Result<()> {
    run_copy_cases("", COPY_CASES)
}

#[test]
fn a_new_program_table_each_call_when_env_has_a_metatable() -> mlua::Result<()> {
    run_copy_cases(
        "setmetatable(_G, {__index = function() return nil end})",
        COPY_CASES,
    )
}

/// A program that is a DAG of depth 40 (41 tables, 2^40 paths: SPEC §15 rule 3), written anew
/// with the same sharing: the copy is compared table by table, each pair once (compared path
/// by path, this test would not end).
#[test]
fn a_new_dag_program_is_compared_table_by_table() -> mlua::Result<()> {
    run_copy_cases(
        "",
        &[CopyCase {
            name: "a shared DAG of depth 40, copied with the same sharing",
            programs: "function first()
                         local dag = {{'open'}}
                         for _ = 1, 40 do dag = {dag, dag} end
                         return {{'#', {{'?', {'currentFloor', {'9'}}}, dag}, {'close'}}}
                       end
                       second = first",
            between: "",
            between_shows: false,
        }],
    )
}

/// A control loop that calls `Do` with another argument each time (`Do({{'proc_goFloor', {n}}})`):
/// more programs than the cache keeps lowerings of, each lowered on the one domain lowering
/// the first call kept, some the same as an earlier one; a procedure changed halfway is seen
/// by every call after it. Each call's outcome must be what a fresh state gives for it.
#[test]
fn a_loop_of_programs_that_differ_is_lowered_as_fresh_states_would() -> mlua::Result<()> {
    const CHANGE: &str = "proc_park[2] = {{'open'}, {'close'}}";
    let program = |i: usize| format!("{{{{'proc_goFloor', {{'{}'}}}}, {{'proc_park'}}}}", i % 7);
    let state = || -> mlua::Result<mlua::Lua> {
        let lua = elevator()?;
        lua.load(OUTCOME).exec()?;
        Ok(lua)
    };
    let cached = state()?;
    let mut failures = Vec::new();
    for i in 1..=14 {
        if i == 8 {
            cached.load(CHANGE).exec()?;
        }
        let call = format!("return outcome_of({})", program(i));
        let got: String = eval(&cached, &call)?;
        let fresh = state()?;
        let unchanged: String = eval(&fresh, &call)?;
        if i >= 8 {
            fresh.load(CHANGE).exec()?;
        }
        let expected: String = eval(&fresh, &call)?;
        if i >= 8 && expected == unchanged {
            failures.push(format!(
                "call {i}: the change is not observable ({expected})"
            ));
        }
        if got != expected {
            failures.push(format!(
                "call {i}: got {got:?}, a fresh state gives {expected:?}"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    Ok(())
}
