//! golog-rs: a native Golog interpreter for Lua, loaded as `require "golog"`.
//!
//! In: programs, formulas, situations and domains as the nested Lua tables of the golog
//! table format (`SPEC.md`). Out: the module table of SPEC §1 (`Do`, `solutions`, `holds`,
//! `has_fval`, `Set`, `Retract`, `Member`, `version`, `backend = "native"`). Invariant: the
//! pipeline reads tables → [`lower`] → [`ast`]/[`domain`] → [`eval`] over [`situation`] and
//! [`fluent`]; only `lower`, `lowering_cache`, `lua_host`, `raw_lua`, `protected`, `api` and
//! `embed` name mlua types (see ARCHITECTURE.md).

pub mod api;
pub mod ast;
pub mod domain;
pub mod embed;
pub mod error;
pub mod eval;
pub mod fluent;
pub mod formula;
pub mod lower;
pub mod lowering_cache;
pub mod lua_host;
pub mod lua_number;
pub mod message_text;
pub mod protected;
pub mod raw_lua;
pub mod read_log;
pub mod situation;
pub mod term;
pub mod world;

pub use api::register;
pub use embed::{Action, Arg, Execution, Golog};
pub use error::Error;

/// The entry point of the loadable module (`luaopen_golog`).
#[cfg(feature = "module")]
#[mlua::lua_module(skip_memory_check)]
fn golog(lua: &mlua::Lua) -> mlua::Result<mlua::Table> {
    register(lua)
}
