//! One Lua state holding both backends and a generated domain, for the differential tests.

use mlua::{Lua, Table};

const REFERENCE_SOURCE: &str = include_str!("../../lua/golog.lua");
const CANON_SOURCE: &str = include_str!("canon.lua");

/// A fresh embedded Lua state with the native backend registered, the reference loaded beside
/// it, and `source` (a generated domain file) run in it.
pub struct BothBackends {
    pub lua: Lua,
    pub reference: Table,
    pub native: Table,
    /// tests/differential/canon.lua's table: `canon` and `error_outcome`.
    pub canon: Table,
}

impl BothBackends {
    pub fn new(source: &str) -> mlua::Result<BothBackends> {
        let lua = Lua::new();
        let native = golog::register(&lua)?;
        let reference: Table = lua
            .load(REFERENCE_SOURCE)
            .set_name("@lua/golog.lua")
            .call(())?;
        let canon: Table = lua
            .load(CANON_SOURCE)
            .set_name("@tests/differential/canon.lua")
            .call(())?;
        lua.load(source).set_name("=generated domain").exec()?;
        Ok(BothBackends {
            lua,
            reference,
            native,
            canon,
        })
    }
}
