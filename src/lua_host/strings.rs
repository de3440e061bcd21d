//! The Lua strings of the terms a host pushes as axiom arguments, made once and kept: those
//! of the ids a lowering interned are shared by every call that reuses it ([`BaseStrings`]),
//! the others are the host's own.
//!
//! In: terms. Out: their Lua values. Invariant: at most [`MAX_CACHED`] strings per host and
//! `BASE_CACHED` per lowering are kept, within the references Lua 5.1 and LuaJIT allow a C
//! function to hold.

use std::cell::RefCell;
use std::rc::Rc;

use mlua::{Lua, LuaString, Value};

use super::{host_error, LuaHost};
use crate::error::Result;
use crate::term::Term;
use crate::world::World;

/// The Lua strings of a lowering's interned strings (ids `0..len`), made as calls that reuse
/// the lowering need them and kept for the next: those ids stand for the same bytes in every
/// such call (each searches with a copy of the lowering's interner, which only grows), so a
/// robot's loop does not make the program's strings again at every call.
#[derive(Clone, Default)]
pub struct BaseStrings {
    strings: Rc<RefCell<Vec<Option<mlua::LuaString>>>>,
    len: usize,
}

impl BaseStrings {
    /// The strings of the ids `0..len` (at most the first `BASE_CACHED`), none made yet.
    pub fn new(len: usize) -> BaseStrings {
        BaseStrings {
            strings: Rc::default(),
            len: len.min(BASE_CACHED),
        }
    }
}

/// How many strings of a lowering are kept from one call to the next: each kept lowering
/// ([`crate::lowering_cache::CAPACITY`]) holds references to at most this many, within the
/// references Lua 5.1 and LuaJIT allow (see [`MAX_CACHED`]).
const BASE_CACHED: usize = 256;

/// How many strings one host keeps references to (the first ids): Lua
/// 5.1 and LuaJIT cap the references a C function may hold at about 8000.
pub(super) const MAX_CACHED: usize = 1024;

impl LuaHost {
    /// The cache that holds the string of id `index` (at `index`): the lowering's for the
    /// ids it interned, this host's own for the others.
    pub(super) fn cache_of(&self, index: usize) -> &RefCell<Vec<Option<mlua::LuaString>>> {
        match &self.base {
            Some(base) if index < base.len => &base.strings,
            _ => &self.strings,
        }
    }

    fn term_value(lua: &Lua, world: &World, term: Term) -> Result<Value> {
        Ok(match term {
            Term::Bool(b) => Value::Boolean(b),
            Term::Int(i) => Value::Integer(i),
            Term::Num(f) => Value::Number(f),
            Term::Str(s) => Value::String(
                lua.create_string(world.interner.borrow().bytes(s))
                    .map_err(host_error)?,
            ),
        })
    }

    /// A term as a Lua value, each string made once per call.
    pub fn value_of(&self, lua: &Lua, world: &World, term: Term) -> Result<Value> {
        let Term::Str(id) = term else {
            return Self::term_value(lua, world, term);
        };
        let index = id.0 as usize;
        let cache = self.cache_of(index);
        if let Some(Some(s)) = cache.borrow().get(index) {
            return Ok(Value::String(s.clone()));
        }
        let string = lua
            .create_string(world.interner.borrow().bytes(id))
            .map_err(host_error)?;
        if index >= MAX_CACHED {
            return Ok(Value::String(string));
        }
        let mut strings = cache.borrow_mut();
        if strings.len() <= index {
            strings.resize(index + 1, None);
        }
        strings[index] = Some(string.clone());
        Ok(Value::String(string))
    }

    /// Makes sure the Lua strings of `args` can be pushed: those of the first [`MAX_CACHED`]
    /// ids are cached (made now if missing); the others are made now and returned, in order.
    pub(super) fn strings_of(
        &self,
        lua: &Lua,
        world: &World,
        args: &[Term],
    ) -> Result<Vec<LuaString>> {
        let mut uncached = Vec::new();
        for term in args {
            let Term::Str(id) = *term else { continue };
            let index = id.0 as usize;
            let cached = matches!(self.cache_of(index).borrow().get(index), Some(Some(_)));
            if cached {
                continue;
            }
            if let Value::String(s) = self.value_of(lua, world, *term)? {
                if id.0 as usize >= MAX_CACHED {
                    uncached.push(s);
                }
            }
        }
        Ok(uncached)
    }
}
