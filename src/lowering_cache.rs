//! Reusing a lowering across `Do` and `solutions` calls while nothing it read has changed.
//!
//! SPEC §2 reads the sets and tables at every call, so a domain may change between calls; a
//! robot's control loop calls `Do` with the same program and domain over and over. A call
//! lowers with a [`crate::read_log::Recording`] active; the reads it made (with what each saw)
//! are kept as flat Lua lists in two parts: the domain's (`read_domain` and the procedure
//! bodies), kept once per env as a [`DomainLowering`], and the program's, kept in an entry
//! with the lowered program under the program table and env of the call. The next call with
//! the same program table and env, or with a new table that is a copy of that program
//! (`copied_entry`), replays both parts: when each read gives again what it gave (raw
//! equality, the same number subtype, the same sign of zero), the lowering would be the same,
//! and it is reused. A call with another program replays the domain's part only, and when it
//! is unchanged lowers just its program on the kept domain (`Found::Domain`); otherwise the
//! call lowers afresh. See `Check` for how the reads are replayed on each host.
//!
//! In: the reads of one lowering and its result. Out: that result again, or its domain part,
//! or nothing. A table-valued `initially` is not part of what is reused: its contents are read
//! again at every call (they may change in place). Invariant: only a lowering that succeeded
//! is kept, at most [`CAPACITY`] entries (the most recently used first) and [`CAPACITY`]
//! domain lowerings (the most recently kept first).

use std::cell::RefCell;
use std::os::raw::c_int;
use std::rc::Rc;

use ahash::{AHashMap, AHashSet};
use mlua::{ffi, Lua, Table, Value};

use crate::ast::{Program, StmtId};
use crate::domain::{Domain, Initially};
use crate::error::Result;
use crate::lower::initial_value;
use crate::lua_host::{host_error as host, BaseStrings, Helpers};
use crate::raw_lua::{
    fill_list, reads_unchanged, same_program, value_is, CheckPart, CheckStep, Expected,
};
use crate::read_log::{self, Key, Read};
use crate::term::{identical, Interner, Term};
use crate::world::Spare;

/// How many lowerings of programs, and how many domain lowerings, are kept (per Lua state).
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
    /// The Lua strings of the interner's ids, shared by the calls that reuse this lowering.
    pub strings: BaseStrings,
    /// A world a finished call left, for the next (shared by the copies of this lowering).
    pub spare: Spare,
}

impl Lowered {
    /// A new lowering's parts, with room for the Lua strings of its interner's names and no
    /// spare world yet.
    pub fn new(
        program: Rc<Program>,
        domain: Rc<Domain>,
        interner: Interner,
        axioms: Table,
        (root, frame_size): (StmtId, usize),
        value_initially: Vec<(u32, Table)>,
    ) -> Lowered {
        Lowered {
            program,
            domain,
            strings: BaseStrings::new(interner.len()),
            spare: Spare::default(),
            interner,
            axioms,
            root,
            frame_size,
            value_initially,
        }
    }
}

/// The reads of one part of a lowering, as kept: the flat list (see `encode`) and how it is
/// replayed.
#[derive(Clone)]
struct Reads {
    list: Table,
    check: Check,
}

impl Reads {
    fn new(lua: &Lua, reads: Vec<Read>) -> Result<Reads> {
        let (list, steps) = encode(lua, reads)?;
        let check = if NATIVE_CHECK {
            Check::Native(steps.into())
        } else {
            Check::Loop
        };
        Ok(Reads { list, check })
    }

    /// The reads as a part of the native pass; `None` when the loop checks them (see [`Check`]).
    fn part(&self) -> Option<CheckPart<'_>> {
        match &self.check {
            Check::Native(steps) => Some((&self.list, steps)),
            Check::Loop => None,
        }
    }

    /// Whether every read gives again what it gave, by the native pass, which runs no Lua
    /// code; `None` when the loop must decide (see [`Check`]).
    fn native(&self, lua: &Lua, env: &Table) -> Option<bool> {
        let part = self.part()?;
        reads_unchanged(lua, &[part], env).map(|unchanged| unchanged == 1)
    }

    /// Whether every read gives again what it gave. The loop may run env's metamethods, which
    /// may call back into golog: the caller holds no borrow of the cache.
    fn unchanged(&self, lua: &Lua, helpers: &Helpers, env: &Table) -> Result<bool> {
        if let Some(same) = self.native(lua, env) {
            return Ok(same);
        }
        helpers
            .unchanged
            .call((self.list.clone(), env.clone()))
            .map_err(host)
    }
}

/// The part of a lowering that does not depend on the program: what `read_domain` read and
/// the procedure bodies `lower_bodies` lowered, for one env. A call whose program has no kept
/// lowering (another argument, `Do({{"proc_serve", {n}}}, s)`) lowers only its program, into
/// arenas that continue these, when these reads are unchanged (`Found::Domain`).
///
/// Only a lowering that succeeded is kept, so its `read_domain` and bodies gave no error: an
/// error of the new program is then the first that a fresh lowering, which lowers the program
/// before the bodies, reports too.
pub struct DomainLowering {
    env: Table,
    /// The reads of `read_domain` and `lower_bodies`, in that order.
    reads: Reads,
    /// The arenas of the lowering that made this one: the bodies, and that call's program,
    /// which the programs lowered on this one continue (`ast::Program::continuing`) and leave
    /// unused.
    pub program: Rc<Program>,
    pub domain: Rc<Domain>,
    /// The interner after that lowering (each program lowered on it starts from a copy).
    pub interner: Interner,
    pub axioms: Table,
    pub value_initially: Vec<(u32, Table)>,
}

impl DomainLowering {
    /// Keeps what a successful lowering's domain part made, with the reads that made it.
    pub fn new(
        lua: &Lua,
        env: Table,
        reads: Vec<Read>,
        lowered: &Lowered,
    ) -> Result<Rc<DomainLowering>> {
        Ok(Rc::new(DomainLowering {
            env,
            reads: Reads::new(lua, reads)?,
            program: lowered.program.clone(),
            domain: lowered.domain.clone(),
            interner: lowered.interner.clone(),
            axioms: lowered.axioms.clone(),
            value_initially: lowered.value_initially.clone(),
        }))
    }
}

/// One kept lowering: its program's own reads, and the domain lowering it was made on (whose
/// reads are checked first, then these).
struct Entry {
    program: Table,
    env: Table,
    reads: Reads,
    domain: Rc<DomainLowering>,
    lowered: Lowered,
}

/// How an entry's reads are replayed.
///
/// On Lua 5.1 and 5.4, in one pass over the C API (`raw_lua::reads_unchanged`), with the reads
/// as steps over the flat list: 0.92x the instructions of a paper-elevator `Do` against the
/// straight-line Lua function compiled for the reads that checked them before. On LuaJIT, whose
/// JIT compiles Lua loops but not the C API's calls (the C pass took 1.09x there), by the
/// `unchanged` loop of `api.lua`: that compiled function took 15 500 to 54 800 instructions
/// per call from one process to the next (its JIT trace did not always compile), the loop 21 900
/// to 26 900, in the same time (benches/README.md, "Where the time goes"). On every host, while
/// env has a metatable (whose `__index` ordinary indexing may run), the `unchanged` loop decides.
#[derive(Clone)]
enum Check {
    Native(Rc<[CheckStep]>),
    Loop,
}

/// Whether entries are checked by the native pass (see [`Check`]).
const NATIVE_CHECK: bool = !cfg!(feature = "luajit");

/// What [`LoweringCache::find`] found for a call.
pub enum Found {
    /// A kept lowering of the program (or of a program it copies), nothing it read changed.
    Lowering(Lowered),
    /// No lowering of the program, but one of env's domain whose reads are unchanged.
    Domain(Rc<DomainLowering>),
    /// Nothing: the call lowers afresh.
    Nothing,
}

#[derive(Default)]
pub struct LoweringCache {
    entries: RefCell<Vec<Entry>>,
    /// At most [`CAPACITY`] domain lowerings, one per env, the most recently kept first.
    /// Entries hold their own: one dropped here stays while an entry has it.
    domains: RefCell<Vec<Rc<DomainLowering>>>,
    /// The key `"initially"` as a Lua string, made once: reading a declaration's value with
    /// it pushes no new string.
    initially_key: RefCell<Option<mlua::LuaString>>,
}

impl LoweringCache {
    /// The kept lowering of `program` in `env`, if nothing it read has changed, with its
    /// table-valued `initially` values read again; else env's kept domain lowering, if nothing
    /// that read has changed. `program` is the table of an entry, or a copy of one
    /// (`copied_entry`).
    ///
    /// The domain's reads are checked before the program's. Only the domain's include reads
    /// of env (the program's lowering reads no env: `keep` keeps no entry otherwise), and the
    /// check's loop replays those first, so any metamethod the check runs has run before a
    /// table read is compared.
    pub fn find(
        &self,
        lua: &Lua,
        helpers: &Helpers,
        program: &Table,
        env: &Table,
    ) -> Result<Found> {
        let (index, copy_of) = match self.position(program, env) {
            Some(index) => (index, None),
            None => match self.copied_entry(lua, program, env) {
                Some((index, old)) => (index, Some(old)),
                None => return self.find_domain(lua, helpers, env),
            },
        };
        let (domain, unchanged) = self.check_entry(lua, helpers, index, env)?;
        if !unchanged.0 {
            self.forget_domain(&domain);
            return Ok(Found::Nothing);
        }
        let unchanged = unchanged.1;
        // Env's metamethods, which the loop may have run, could have changed the copy since it
        // was compared: it is compared again then.
        let still_a_copy = match &copy_of {
            Some(old) if unchanged && env.metatable().is_some() => {
                same_program(lua, old, program) == Some(true)
            }
            _ => true,
        };
        let kept = copy_of.as_ref().unwrap_or(program);
        let mut entries = self.entries.borrow_mut();
        // The checks may have run Lua code that called golog, and changed the entries.
        let Some(index) = entries.iter().position(|e| {
            e.program.to_pointer() == kept.to_pointer() && e.env.to_pointer() == env.to_pointer()
        }) else {
            return Ok(Found::Domain(domain));
        };
        if !unchanged {
            entries.remove(index);
            return Ok(Found::Domain(domain));
        }
        if !still_a_copy || !Rc::ptr_eq(&entries[index].domain, &domain) {
            return Ok(Found::Domain(domain));
        }
        let entry = entries.remove(index);
        let lowered = entry.lowered.clone();
        entries.insert(0, entry);
        drop(entries);
        Ok(Found::Lowering(self.reread_values(lua, lowered)?))
    }

    /// Checks the entry at `index`: its domain lowering, and whether the domain's reads and
    /// then (when those are) the program's are unchanged.
    fn check_entry(
        &self,
        lua: &Lua,
        helpers: &Helpers,
        index: usize,
        env: &Table,
    ) -> Result<(Rc<DomainLowering>, (bool, bool))> {
        let (domain, native) = {
            let entries = self.entries.borrow();
            let entry = &entries[index];
            // No Lua code runs in the native pass: the borrow may be held.
            let native = match (entry.domain.reads.part(), entry.reads.part()) {
                (Some(domain), Some(program)) => reads_unchanged(lua, &[domain, program], env)
                    .map(|unchanged| (unchanged >= 1, unchanged == 2)),
                _ => None,
            };
            (entry.domain.clone(), native)
        };
        if let Some(unchanged) = native {
            return Ok((domain, unchanged));
        }
        let reads = self.entries.borrow()[index].reads.clone();
        if !domain.reads.unchanged(lua, helpers, env)? {
            return Ok((domain, (false, false)));
        }
        let same = reads.unchanged(lua, helpers, env)?;
        Ok((domain, (true, same)))
    }

    /// Env's kept domain lowering, if its reads are unchanged (else it is dropped).
    fn find_domain(&self, lua: &Lua, helpers: &Helpers, env: &Table) -> Result<Found> {
        let domain = {
            let domains = self.domains.borrow();
            match domains
                .iter()
                .find(|d| d.env.to_pointer() == env.to_pointer())
            {
                Some(d) => d.clone(),
                None => return Ok(Found::Nothing),
            }
        };
        if domain.reads.unchanged(lua, helpers, env)? {
            Ok(Found::Domain(domain))
        } else {
            self.forget_domain(&domain);
            Ok(Found::Nothing)
        }
    }

    /// Drops a domain lowering whose reads changed, and every entry made on it.
    fn forget_domain(&self, domain: &Rc<DomainLowering>) {
        self.domains.borrow_mut().retain(|d| !Rc::ptr_eq(d, domain));
        self.entries
            .borrow_mut()
            .retain(|e| !Rc::ptr_eq(&e.domain, domain));
    }

    /// The entry kept for this very program table and env.
    fn position(&self, program: &Table, env: &Table) -> Option<usize> {
        self.entries.borrow().iter().position(|e| {
            e.program.to_pointer() == program.to_pointer() && e.env.to_pointer() == env.to_pointer()
        })
    }

    /// An entry for env whose program `program` is a copy of (`raw_lua::same_program`):
    /// its index and that program. A control loop that writes its program in each call of
    /// `Do` (`Do({{"proc_control"}}, s)`) gives a new table every time. The entry's reads are
    /// then checked as for its own program: they include the reads of that program's tables,
    /// and the copy holds what those hold, shared in the same places (the lowering lowers a
    /// table shared within the program once, and names each statement by its first path).
    fn copied_entry(&self, lua: &Lua, program: &Table, env: &Table) -> Option<(usize, Table)> {
        let entries = self.entries.borrow();
        // No Lua code runs in the comparison: the borrow may be held.
        let found = entries.iter().position(|e| {
            e.env.to_pointer() == env.to_pointer()
                && same_program(lua, &e.program, program) == Some(true)
        });
        found.map(|i| (i, entries[i].program.clone()))
    }

    /// Keeps env's domain lowering, in place of the one kept for env before.
    pub fn keep_domain(&self, domain: Rc<DomainLowering>) {
        let mut domains = self.domains.borrow_mut();
        domains.retain(|d| d.env.to_pointer() != domain.env.to_pointer());
        domains.insert(0, domain);
        domains.truncate(CAPACITY);
    }

    /// Keeps a lowering of `program` made on `domain` with the given reads of the program's
    /// own lowering. A lowering whose program part read env is not kept (none does today):
    /// the check replays env's reads, which may run metamethods, with the domain's only.
    pub fn keep(
        &self,
        lua: &Lua,
        program: Table,
        reads: Vec<Read>,
        domain: Rc<DomainLowering>,
        lowered: Lowered,
    ) -> Result<()> {
        if reads.iter().any(|r| matches!(r, Read::Env(..))) {
            return Ok(());
        }
        let reads = Reads::new(lua, reads)?;
        let env = domain.env.clone();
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
                domain,
                lowered,
            },
        );
        entries.truncate(CAPACITY);
        Ok(())
    }

    /// A kept lowering with its table-valued `initially` values read again. The domain is
    /// copied only when one of them differs from what it holds (a robot's loop rarely changes
    /// them between calls): a value is first compared in place with what the domain holds
    /// (`raw_lua::value_is`, which makes nothing), and read in full only when it differs.
    pub fn reread_values(&self, lua: &Lua, mut lowered: Lowered) -> Result<Lowered> {
        if lowered.value_initially.is_empty() {
            return Ok(lowered);
        }
        let key = {
            let mut key = self.initially_key.borrow_mut();
            match &*key {
                Some(k) => k.clone(),
                None => {
                    let k = lua.create_string("initially").map_err(host)?;
                    *key = Some(k.clone());
                    k
                }
            }
        };
        let mut changed = Vec::new();
        for (fluent, table) in &lowered.value_initially {
            let decl = &lowered.domain.fluents[*fluent as usize];
            let (arity, name) = (decl.arity, decl.name);
            if let Initially::Value(Ok(old)) = &decl.initially {
                if value_is(lua, table, &key, arity, old, &lowered.interner) {
                    continue;
                }
            }
            let value: Value = table.raw_get(&key).map_err(host)?;
            // The name's bytes are shared, not copied: it is written out only in an error.
            let bytes = lowered.interner.shared_bytes(name);
            let text = || crate::message_text::from_bytes(&bytes);
            let value = initial_value(lua, &value, arity, &text, &mut lowered.interner)?;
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
/// With it, the same reads as steps over its slots for `raw_lua::reads_unchanged`.
fn encode(lua: &Lua, mut reads: Vec<Read>) -> Result<(Table, Vec<CheckStep>)> {
    let mut envs: Vec<(Vec<u8>, Value)> = Vec::new();
    let mut groups: Vec<TableReads> = Vec::new();
    let mut group_of: AHashMap<usize, usize> = AHashMap::default();
    // The reads kept so far, once each: a table's (by its address) key by index or by name,
    // and env's names (at address 0, which no table has), each tagged by its kind so that no
    // two kinds meet. One set for all three: each set type is code of its own in a module
    // that must stay under 1 MiB.
    let mut seen: AHashSet<(usize, Vec<u8>)> = AHashSet::default();
    let tagged = |tag: u8, bytes: &[u8]| -> Vec<u8> {
        let mut key = Vec::with_capacity(1 + bytes.len());
        key.push(tag);
        key.extend_from_slice(bytes);
        key
    };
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
    for read in reads.drain(..) {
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
                        if !seen.insert((p, tagged(b'i', &i.to_le_bytes()))) {
                            continue;
                        }
                        Value::Integer(i as i64)
                    }
                    Key::Str(bytes) => {
                        if !seen.insert((p, tagged(b's', &bytes))) {
                            continue;
                        }
                        Value::String(lua.create_string(&bytes).map_err(host)?)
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
                if seen.insert((0, tagged(b'e', &name))) {
                    envs.push((name, value));
                }
            }
        }
    }
    read_log::recycle(reads);
    let size = 1 + envs.len() * 2 + groups.iter().map(|g| 4 + g.gets.len() * 3).sum::<usize>();
    let mut values: Vec<Value> = Vec::with_capacity(size);
    let mut steps = Vec::with_capacity(size);
    // Keeps a value for the list and gives its slot (at most a few thousand: MAX_READS reads).
    let mut push = |v: Value| -> c_int {
        values.push(v);
        values.len() as c_int
    };
    let count_or_false = |c: Option<usize>| match c {
        Some(c) => Value::Integer(c as i64),
        None => Value::Boolean(false),
    };
    push(Value::Integer(envs.len() as i64));
    for (name, value) in envs {
        let slot = push(Value::String(lua.create_string(&name).map_err(host)?));
        steps.push(CheckStep::Env(slot, expected(&value, 1)));
        push(value);
    }
    for g in groups {
        steps.push(CheckStep::Table(push(Value::Table(g.table))));
        if let Some(len) = g.len {
            steps.push(CheckStep::Len(len));
        }
        if let Some(count) = g.count {
            steps.push(CheckStep::Count(count));
        }
        push(count_or_false(g.len));
        push(count_or_false(g.count));
        push(Value::Integer(g.gets.len() as i64));
        for (key, kind, value) in g.gets {
            let expected = expected(&value, kind);
            let index = match key {
                Value::Integer(i) => c_int::try_from(i).ok().filter(|&i| i >= 1),
                _ => None,
            };
            let slot = push(key);
            steps.push(match index {
                Some(i) => CheckStep::Index(i, expected),
                None => CheckStep::Key(slot, expected),
            });
            push(Value::Integer(kind));
            push(value);
        }
    }
    let list = lua
        .create_table_with_capacity(values.len(), 1)
        .map_err(host)?;
    fill_list(lua, &list, &values).map_err(host)?;
    list.raw_set("n", values.len()).map_err(host)?;

    Ok((list, steps))
}

/// What a read that gave `value` (of `kind`, as in `TableReads::gets`) must give again.
fn expected(value: &Value, kind: i64) -> Expected {
    if kind == 4 {
        return Expected::AnyTable;
    }
    let object = |lua_type| Expected::Object(lua_type, value.to_pointer() as usize);
    match value {
        Value::Nil => Expected::Nil,
        Value::Boolean(b) => Expected::Boolean(*b),
        Value::Integer(i) => Expected::Number(Term::Int(*i)),
        Value::Number(f) => Expected::Number(Term::Num(*f)),
        Value::String(s) => Expected::String(s.as_bytes().to_vec().into()),
        Value::Table(_) => object(ffi::LUA_TTABLE),
        Value::Function(_) => object(ffi::LUA_TFUNCTION),
        Value::Thread(_) => object(ffi::LUA_TTHREAD),
        Value::UserData(_) => object(ffi::LUA_TUSERDATA),
        Value::LightUserData(p) => Expected::Object(ffi::LUA_TLIGHTUSERDATA, p.0 as usize),
        _ => Expected::Never,
    }
}

#[cfg(test)]
mod tests {
    use mlua::{Lua, Table};

    use super::Found;

    /// What `find` finds after the paper's elevator was lowered once for `first`, for the table
    /// `program` gives: `"lowering"`, `"domain"` or `"nothing"`.
    fn found(program: &str) -> &'static str {
        let lua = Lua::new();
        crate::api::register(&lua).expect("register");
        lua.load(include_str!("../examples/elevator.lua"))
            .exec()
            .expect("domain");
        lua.load("first = {{'proc_control'}}; Do(first, {})")
            .exec()
            .expect("first call");
        let shared = crate::api::shared(&lua);
        let helpers = shared.helpers(&lua).expect("helpers");
        let table: Table = lua.load(program).eval().expect("program");
        let found = shared
            .lowerings
            .find(&lua, &helpers, &table, &lua.globals())
            .expect("find");
        match found {
            Found::Lowering(_) => "lowering",
            Found::Domain(_) => "domain",
            Found::Nothing => "nothing",
        }
    }

    #[test]
    fn the_same_table_and_a_copy_of_it_find_the_lowering() {
        assert_eq!(found("return first"), "lowering");
        assert_eq!(found("return {{'proc_control'}}"), "lowering");
    }

    #[test]
    fn another_program_or_the_same_one_shared_otherwise_finds_the_domain() {
        assert_eq!(found("return {{'proc_park'}}"), "domain");
        assert_eq!(found("return {{'proc_control'}, {'proc_park'}}"), "domain");
        assert_eq!(found("return {{'proc_control', {}}}"), "domain");
        assert_eq!(found("local a = {'proc_control'}; return {a, a}"), "domain");
        assert_eq!(found("first[1][1] = 'proc_park'; return first"), "domain");
    }

    #[test]
    fn nothing_once_the_domain_changed() {
        assert_eq!(
            found("proc_park[2] = {}; return {{'proc_control'}}"),
            "nothing"
        );
        assert_eq!(found("proc_park[2] = {}; return first"), "nothing");
        assert_eq!(
            found("D_act.jump = true; return {{'proc_park'}}"),
            "nothing"
        );
    }
}
