//! Running a raw C-API job in protected mode, cheaply on every host.
//!
//! The loops of `raw_lua` that make tables (`new_list`, `move_situation`) can run out of
//! memory, which raises a Lua error (a `longjmp`, or LuaJIT's unwinder): they must run under
//! `lua_pcall`. mlua's `Lua::exec_raw` does that, but on Lua 5.1 and LuaJIT loaded as a
//! module it first makes its two C functions in a `lua_cpcall` of their own and stores them
//! in the registry, at every call: about 2 200 instructions, against some hundreds for a
//! whole `has_fval` result list of a few tuples (benches/README.md, "Where the time goes").
//! Here one C function, `run_job`, runs every job: Lua 5.4 pushes it as a light C function;
//! on Lua 5.1 and LuaJIT it is made once per Lua state ([`install`], from `api::register`)
//! and kept in the registry under the address of a static, and each job fetches it with a
//! raw read, which allocates nothing and so cannot raise.
//!
//! In: a job (a closure over the raw stack) and the tables it works on. Out: the value
//! the job left on the stack (the first, of several), or the error it raised. Invariant: a
//! job owns nothing with a destructor (only references), so a `longjmp` out of it skips no
//! drop; the stack is restored to what it was on every path.

use std::ffi::c_void;
use std::os::raw::c_int;

use mlua::{ffi, Lua, Table, Value};

/// The registry key of `run_job`: the address of this static (unique per process, so per
/// Lua state in that state's registry).
static RUN_JOB_KEY: u8 = 0;

fn run_job_key() -> *const c_void {
    std::ptr::addr_of!(RUN_JOB_KEY).cast()
}

type Job<'a> = &'a mut dyn FnMut(*mut ffi::lua_State);

/// The C function every protected job runs in: its first argument is a light userdata
/// pointing at the `Job`; the other arguments are left at indices 1.. for the job. Lua calls
/// it, as every C function, with at least LUA_MINSTACK (20) free stack slots, which is all
/// the room a job uses: a job makes sure of none (mlua-sys's `luaL_checkstack` on Lua 5.1 and
/// LuaJIT asks for LUA_MINSTACK more than it is given, so that where memory has run out it
/// raises "stack overflow").
///
/// # Safety
/// Called only by [`protected`]'s `lua_pcall`, with a pointer to a live `Job` first.
unsafe extern "C-unwind" fn run_job(state: *mut ffi::lua_State) -> c_int {
    let job = ffi::lua_touserdata(state, 1) as *mut Job;
    ffi::lua_remove(state, 1);
    (*job)(state);
    ffi::lua_gettop(state)
}

/// Makes `run_job` and keeps it in the registry (for Lua 5.1 and LuaJIT, see
/// `push_run_job`); called once per Lua state.
pub fn install(lua: &Lua) -> mlua::Result<()> {
    // SAFETY: run_job obeys the C-function protocol (above). exec_raw runs the closure in
    // protected mode with the function at index 1; lua_rawsetp pops it (on Lua 5.1 it may
    // allocate the registry slot, hence the protection).
    unsafe {
        let function = lua.create_c_function(run_job)?;
        lua.exec_raw::<()>(function, |state| {
            ffi::lua_rawsetp(state, ffi::LUA_REGISTRYINDEX, run_job_key());
        })
    }
}

/// The string at `index` as Rust text (an error message), or a description when the value
/// there is not a string (read without converting it, which could allocate).
///
/// # Safety
/// `state` is a valid Lua state and `index` a valid stack index in it.
pub unsafe fn string_at(state: *mut ffi::lua_State, index: c_int) -> String {
    if ffi::lua_type(state, index) != ffi::LUA_TSTRING {
        return "an error that is not a string".to_string();
    }
    crate::message_text::from_bytes(crate::raw_lua::string_bytes(state, index))
}

/// Pushes `run_job`; false when it is not there (then what was pushed is not a function).
/// Lua 5.4 pushes a light C function, which allocates nothing; on Lua 5.1 and LuaJIT pushing
/// a C function makes a closure, which may raise, so the one [`install`] made is read from the
/// registry with a raw read of a light-userdata key (no allocation, metamethod or error).
///
/// # Safety
/// `state` is a valid Lua state with a free stack slot.
unsafe fn push_run_job(state: *mut ffi::lua_State) -> bool {
    if cfg!(feature = "lua54") {
        ffi::lua_pushcfunction(state, run_job);
        true
    } else {
        ffi::lua_rawgetp(state, ffi::LUA_REGISTRYINDEX, run_job_key()) == ffi::LUA_TFUNCTION
    }
}

/// Runs `job` under `lua_pcall` on the current thread's stack, with the tables `args` at
/// indices 1.., and returns the value it leaves on the stack (`Nil` when it leaves none; the
/// first, bottom, one when it leaves several: `run_job` returns them all, and lua_pcall keeps
/// one).
///
/// # Safety
/// `job` must own nothing with a destructor (a Lua error unwinds out of it without running
/// drops) and may use the stack only above its arguments, at most LUA_MINSTACK slots (see
/// `run_job`).
pub unsafe fn protected(
    lua: &Lua,
    args: &[&Table],
    mut job: impl FnMut(*mut ffi::lua_State),
) -> mlua::Result<Value> {
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        let top = ffi::lua_gettop(state);
        if ffi::lua_checkstack(state, (2 + args.len()) as c_int) == 0 {
            return Err(mlua::Error::StackError);
        }
        if !push_run_job(state) {
            ffi::lua_settop(state, top);
            return Err(mlua::Error::runtime(
                "the protected-call function is missing",
            ));
        }
        let mut job: Job = &mut job;
        ffi::lua_pushlightuserdata(state, (&mut job as *mut Job).cast());
        for table in args {
            if let Err(e) = raw.push(*table) {
                ffi::lua_settop(state, top);
                return Err(e);
            }
        }
        let nargs = (1 + args.len()) as c_int;
        let status = ffi::lua_pcall(state, nargs, 1, 0);
        if status != ffi::LUA_OK {
            let message = string_at(state, -1);
            ffi::lua_settop(state, top);
            return Err(if status == ffi::LUA_ERRMEM {
                mlua::Error::MemoryError(message)
            } else {
                mlua::Error::runtime(message)
            });
        }
        let value = raw.pop::<Value>();
        ffi::lua_settop(state, top);
        value
    })
}

/// Free stack slots [`reserve_stack`] makes sure of: twice LUA_MINSTACK and some, so that
/// mlua-sys's compatibility shims find room without growing the stack (see there).
const RESERVED_SLOTS: c_int = 48;

/// Makes sure the current Lua stack has `RESERVED_SLOTS` free slots, on Lua 5.1 and
/// LuaJIT; false when it cannot grow (memory has run out). Called as each of golog's
/// functions starts, before anything else (api.rs, `run`).
///
/// Why: on Lua 5.1 and LuaJIT, mlua-sys builds `lua_rotate`, `lua_copy` and others of a
/// `luaL_checkstack` that asks for LUA_MINSTACK more slots than it needs, and raises "stack
/// overflow" when the stack cannot grow, also where mlua calls them outside a `pcall` (its
/// protected calls, the end of a callback). With memory running out, that surfaced as
/// `stack overflow (not enough stack slots available)` and could crash LuaJIT's unwinder
/// (tests/differential_memory.rs). Growing the stack here, where failing is a clean `golog:
/// not enough memory`, leaves those checks nothing to grow. (Lua 5.1's collector keeps the
/// room made; LuaJIT's shrinks a stack only to half, never below 48 slots.) Lua 5.4's own
/// `lua_rotate` needs no room, and this is skipped there.
pub fn reserve_stack(lua: &Lua) -> bool {
    if cfg!(feature = "lua54") {
        return true;
    }
    // SAFETY: lua_checkstack on the current thread's state pushes nothing. On LuaJIT and
    // the Lua 5.1 mlua vendors it returns 0 instead of raising when the stack cannot grow;
    // stock Lua 5.1 (the module) raises out of memory there, as in mlua's own checks.
    unsafe { lua.exec_raw_lua(|raw| ffi::lua_checkstack(raw.state(), RESERVED_SLOTS) != 0) }
}
