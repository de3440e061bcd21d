//! Reusing a lowering across `Do` and `solutions` calls while nothing it read has changed.
//!
//! SPEC §2 reads the sets and tables at every call, so a domain may change between calls; a
//! robot's control loop calls `Do` with the same program and domain over and over. A call
//! lowers with a [`crate::read_log::Recording`] active; the reads it made (with what each saw) are
//! kept as a flat Lua list, next to the lowered program and domain, under the program table
//! and env of the call. The next call with the same program table and env replays the reads
//! in one Lua function (`unchanged` in `api.lua`): when each read gives
//! again what it gave (raw equality, the same number subtype, the same sign of zero), the
//! lowering would be the same, and it is reused; otherwise the call lowers afresh.
//!
//! In: the reads of one lowering and its result. Out: that result again, or nothing. A
//! table-valued `initially` is not part of what is reused: its contents are read again at
//! every call (they may change in place). Invariant: only a lowering that succeeded is kept,
//! at most [`CAPACITY`] of them, the most recently used first.

use std::cell::RefCell;
use std::rc::Rc;

use ahash::{AHashMap, AHashSet};
use mlua::{Function, Lua, Table, Value};

use crate::ast::{Program, StmtId};
use crate::domain::{Domain, Initially};
use crate::error::Result;
use crate::lower::initial_value;
use crate::lua_host::{host_error as host, Helpers};
use crate::read_log::{Key, Read};
use crate::term::{identical, Interner};

/// How many lowerings are kept (per Lua state).
pub const CAPACITY: usize = 4;

/// A lowering: what `Do` needs besides `s` and `opts`.
#[derive(Clone)]
pub struct Lowered {
    pub program: Rc<Program>,
    pub domain: Rc<Domain>,
    /// The interner after lowering (each call searches with a copy).
    pub interner: Interner,
    /// The axiom functions, by `AxiomId`.
    pub axioms: Table,
    pub root: StmtId,
    pub frame_size: usize,
    /// The fluents whose `initially` is a value, with their declaration tables (the value
    /// is read again from there at every call).
    pub value_initially: Vec<(u32, Table)>,
}

struct Entry {
    program: Table,
    env: Table,
    /// The reads, flat: see `encode`.
    reads: Table,
    check: Check,
    lowered: Lowered,
}

/// How an entry's reads are checked: by the `unchanged` loop until the entry has been
/// reused twice, then by a Lua function compiled for them (`compile_unchanged`), so that a
/// domain that changes at every call does not pay for compiling.
#[derive(Clone)]
enum Check {
    Interpreted { hits: u32 },
    Compiled(Function),
    Uncompilable,
}

#[derive(Default)]
pub struct LoweringCache {
    entries: RefCell<Vec<Entry>>,
}

impl LoweringCache {
    /// The kept lowering of `program` in `env`, if nothing it read has changed; its
    /// table-valued `initially` values are read again.
    pub fn find(
        &self,
        lua: &Lua,
        helpers: &Helpers,
        program: &Table,
        env: &Table,
    ) -> Result<Option<Lowered>> {
        let found = {
            let entries = self.entries.borrow();
            entries
                .iter()
                .position(|e| {
                    e.program.to_pointer() == program.to_pointer()
                        && e.env.to_pointer() == env.to_pointer()
                })
                .map(|i| (i, entries[i].reads.clone(), entries[i].check.clone()))
        };
        let Some((index, reads, check)) = found else {
            return Ok(None);
        };
        // Replaying may run env's metamethods, which may call back into golog: no borrow
        // of the entries is held here.
        let compiled = match &check {
            Check::Compiled(f) => match f.call::<Value>(env.clone()).map_err(host)? {
                Value::Boolean(same) => Some(same),
                _ => None, // a table has a metatable now: the general check decides
            },
            _ => None,
        };
        let same = match compiled {
            Some(same) => same,
            None => helpers
                .unchanged
                .call((reads.clone(), env.clone()))
                .map_err(host)?,
        };
        // An entry reused a second time gets its check compiled (once).
        let compiled_check = match (&check, same) {
            (Check::Interpreted { hits }, true) if *hits >= 1 => {
                let compiled = helpers.compile_unchanged.call::<Option<Function>>(reads);
                Some(match compiled.map_err(host)? {
                    Some(f) => Check::Compiled(f),
                    None => Check::Uncompilable,
                })
            }
            _ => None,
        };
        let mut entries = self.entries.borrow_mut();
        if index >= entries.len() || entries[index].program.to_pointer() != program.to_pointer() {
            return Ok(None);
        }
        if !same {
            entries.remove(index);
            return Ok(None);
        }
        let mut entry = entries.remove(index);
        match compiled_check {
            Some(c) => entry.check = c,
            None => {
                if let Check::Interpreted { hits } = &mut entry.check {
                    *hits += 1;
                }
            }
        }
        let lowered = entry.lowered.clone();
        entries.insert(0, entry);
        drop(entries);
        Ok(Some(reread_values(lua, lowered)?))
    }

    /// Keeps a lowering made with the given reads.
    pub fn keep(
        &self,
        lua: &Lua,
        program: Table,
        env: Table,
        reads: Vec<Read>,
        lowered: Lowered,
    ) -> Result<()> {
        let reads = encode(lua, reads)?;
        let mut entries = self.entries.borrow_mut();
        entries.retain(|e| {
            e.program.to_pointer() != program.to_pointer() || e.env.to_pointer() != env.to_pointer()
        });
        entries.insert(
            0,
            Entry {
                program,
                env,
                reads,
                check: Check::Interpreted { hits: 0 },
                lowered,
            },
        );
        entries.truncate(CAPACITY);
        Ok(())
    }
}

/// A kept lowering with its table-valued `initially` values read again. The domain is
/// copied only when one of them differs from what it holds (a robot's loop rarely changes
/// them between calls).
fn reread_values(lua: &Lua, mut lowered: Lowered) -> Result<Lowered> {
    let mut changed = Vec::new();
    for (fluent, table) in &lowered.value_initially {
        let value: Value = table.raw_get("initially").map_err(host)?;
        let decl = &lowered.domain.fluents[*fluent as usize];
        let (arity, name) = (decl.arity, decl.name);
        let text = lowered.interner.text(name);
        let value = initial_value(lua, &value, arity, &|| text.clone(), &mut lowered.interner)?;
        let same = match (&decl.initially, &value) {
            (Initially::Value(Ok(old)), Ok(new)) => {
                old.len() == new.len() && old.iter().zip(new).all(|(a, b)| identical(a, b))
            }
            _ => false,
        };
        if !same {
            changed.push((*fluent, value));
        }
    }
    if !changed.is_empty() {
        let mut domain = (*lowered.domain).clone();
        for (fluent, value) in changed {
            domain.fluents[fluent as usize].initially = Initially::Value(value);
        }
        lowered.domain = Rc::new(domain);
    }
    Ok(lowered)
}

/// What was read of one table.
struct TableReads {
    table: Table,
    len: Option<usize>,
    count: Option<usize>,
    /// Key, kind of value (1: string, boolean, function or nil; 2: that table; 3: number;
    /// 4: any table), value.
    gets: Vec<(Value, i64, Value)>,
}

/// The reads as one flat Lua list for `unchanged`, each read once, grouped by table (raw
/// reads have no side effects, so their order does not matter; env reads keep theirs):
/// `n_env, (name, value) * n_env`, then per table `table, len or false, count or false,
/// n_gets, (key, kind, value) * n_gets`. `n` holds the list's length (values may be nil).
fn encode(lua: &Lua, reads: Vec<Read>) -> Result<Table> {
    let mut envs: Vec<(String, Value)> = Vec::new();
    let mut seen_env: AHashSet<String> = AHashSet::default();
    let mut groups: Vec<TableReads> = Vec::new();
    let mut group_of: AHashMap<usize, usize> = AHashMap::default();
    let mut seen_int: AHashSet<(usize, usize)> = AHashSet::default();
    let mut seen_str: AHashSet<(usize, Vec<u8>)> = AHashSet::default();
    let mut group = |t: &Table, groups: &mut Vec<TableReads>| -> usize {
        *group_of.entry(t.to_pointer() as usize).or_insert_with(|| {
            groups.push(TableReads {
                table: t.clone(),
                len: None,
                count: None,
                gets: Vec::new(),
            });
            groups.len() - 1
        })
    };
    for read in reads {
        match read {
            Read::Get(..) | Read::AnyTable(..) => {
                let (t, key, value, kind) = match read {
                    Read::Get(t, key, value) => {
                        let kind = match value {
                            Value::Table(_) => 2,
                            Value::Integer(_) | Value::Number(_) => 3,
                            _ => 1,
                        };
                        (t, key, value, kind)
                    }
                    Read::AnyTable(t, key) => (t, key, Value::Nil, 4),
                    _ => unreachable!("matched above"),
                };
                let p = t.to_pointer() as usize;
                // A key a `next` walk found is one a raw read by index or name may also
                // have read: the same read, kept once.
                let key = match key {
                    Key::Value(Value::Integer(i)) if i >= 1 => Key::Int(i as usize),
                    Key::Value(Value::String(s)) => Key::Str(s.as_bytes().to_vec()),
                    key => key,
                };
                let key = match key {
                    Key::Int(i) => {
                        if !seen_int.insert((p, i)) {
                            continue;
                        }
                        Value::Integer(i as i64)
                    }
                    Key::Str(bytes) => {
                        if seen_str.contains(&(p, bytes.clone())) {
                            continue;
                        }
                        let key = Value::String(lua.create_string(&bytes).map_err(host)?);
                        seen_str.insert((p, bytes));
                        key
                    }
                    Key::Value(key) => key,
                };
                let g = group(&t, &mut groups);
                groups[g].gets.push((key, kind, value));
            }
            Read::Len(t, len) => {
                let g = group(&t, &mut groups);
                groups[g].len = Some(len);
            }
            Read::Count(t, count) => {
                let g = group(&t, &mut groups);
                groups[g].count = Some(count);
            }
            Read::Env(name, value) => {
                if seen_env.insert(name.clone()) {
                    envs.push((name, value));
                }
            }
        }
    }
    let size = 1 + envs.len() * 2 + groups.iter().map(|g| 4 + g.gets.len() * 3).sum::<usize>();
    let list = lua.create_table_with_capacity(size, 1).map_err(host)?;
    let mut n = 0usize;
    let mut push = |v: Value| -> Result<()> {
        n += 1;
        list.raw_set(n, v).map_err(host)
    };
    let count_or_false = |c: Option<usize>| match c {
        Some(c) => Value::Integer(c as i64),
        None => Value::Boolean(false),
    };
    push(Value::Integer(envs.len() as i64))?;
    for (name, value) in envs {
        push(Value::String(lua.create_string(&name).map_err(host)?))?;
        push(value)?;
    }
    for g in groups {
        push(Value::Table(g.table))?;
        push(count_or_false(g.len))?;
        push(count_or_false(g.count))?;
        push(Value::Integer(g.gets.len() as i64))?;
        for (key, kind, value) in g.gets {
            push(key)?;
            push(Value::Integer(kind))?;
            push(value)?;
        }
    }
    list.raw_set("n", n).map_err(host)?;
    Ok(list)
}
