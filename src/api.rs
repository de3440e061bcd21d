//! The Lua surface: `Do`, `solutions`, `holds`, `has_fval`, `Set`, `Retract`, `Member`.
//!
//! In: calls from Lua, with Lua values. Out: results as new Lua tables and values, or an
//! error that reaches Lua as a plain string `golog: ...` with the caller's position (the
//! Rust functions return `false, message` and a small Lua wrapper raises it with
//! `error(msg, 2)`). The wrappers, and `Set`, `Retract` and `Member`, which the domain's Lua
//! code calls element by element, are the Lua chunk `api.lua`. Invariant: no Rust panic
//! crosses into Lua (each entry point runs under `catch_unwind`), and no error leaves here as
//! anything but a string.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::rc::Rc;

use mlua::{Lua, MultiValue, Table, Value};

use crate::ast::Program;
use crate::error::{Error, Result};
use crate::eval::{Limits, Machine};
use crate::formula::{check, Ctx};
use crate::lower::{atom_query_in, describe, helper_env, read_opts, with_stack, Lowerer};
use crate::lowering_cache::{DomainLowering, Found, Lowered};
use crate::lua_host::{host_error as host, Active, LuaHost, Running, Shared};
use crate::read_log::{unrecorded, Recording};
use crate::situation::{NodeId, ROOT};
use crate::term::{AtomArgs, Interner, Term};
use crate::world::{Spare, World};

/// The Lua half of the module (`api.lua`): the wrappers that raise the Rust functions'
/// errors at the caller's position, `Set`, `Retract` and `Member`, and the helpers the Rust
/// side calls; embedded without its comments (`build.rs`).
const WRAPPERS: &str = include_str!(concat!(env!("OUT_DIR"), "/api.lua"));

pub(crate) fn shared(lua: &Lua) -> Rc<Shared> {
    if let Some(shared) = lua.app_data_ref::<Rc<Shared>>() {
        return shared.clone();
    }
    let shared = Rc::new(Shared::default());
    lua.set_app_data(shared.clone());
    shared
}

fn arg(args: &MultiValue, i: usize) -> Value {
    args.get(i).cloned().unwrap_or(Value::Nil)
}

/// Runs an entry point: `true, results...` or `false, message`, never a panic. Axioms may
/// call `holds`/`has_fval` which call axioms again, each level through here, so each level
/// makes sure of its stack first (`with_stack`, as the lowering does).
fn entry(lua: &Lua, body: impl FnOnce() -> Result<Vec<Value>>) -> mlua::Result<MultiValue> {
    let values = match run(lua, body) {
        Ok(results) => std::iter::once(Value::Boolean(true))
            .chain(results)
            .collect(),
        Err(message) => vec![Value::Boolean(false), message],
    };
    Ok(MultiValue::from_vec(values))
}

/// [`entry`] for a helper with one result (`holds`, `has_fval`, called from axioms over and
/// over): `true, result` or `false, message`, with no list made for either.
fn entry_one(lua: &Lua, body: impl FnOnce() -> Result<Value>) -> mlua::Result<(bool, Value)> {
    Ok(match run(lua, body) {
        Ok(result) => (true, result),
        Err(message) => (false, message),
    })
}

/// Runs `body` with room on the stack and no panic escaping: its result, or the message of
/// its error (or of a caught panic) as a Lua value.
fn run<T>(lua: &Lua, body: impl FnOnce() -> Result<T>) -> std::result::Result<T, Value> {
    if !crate::protected::reserve_stack(lua) {
        return Err(message(lua, &Error::OutOfMemory.to_string()));
    }
    match with_stack(|| catch_unwind(AssertUnwindSafe(body))) {
        Ok(Ok(result)) => Ok(result),
        Ok(Err(error)) => {
            let text = error.to_string();
            if text.ends_with("not enough memory") {
                // What the failed search left is garbage now; without this, raising the message
                // at the caller's position could run out of memory again (Lua 5.1 and LuaJIT
                // have no emergency collection).
                let _ = lua.gc_collect();
            }
            Err(message(lua, &text))
        }
        Err(_) => Err(message(
            lua,
            "golog: internal error: a Rust panic was caught",
        )),
    }
}

/// An error message as a Lua string, with the bytes of the Lua strings it quotes
/// (`message_text`). When Lua has no memory left to make it (a search that ran out of memory
/// leaves its half-built tables behind, and Lua 5.1 and LuaJIT have no emergency
/// collection), after a full collection; failing that, `nil`, which the wrappers raise as
/// their preloaded `golog: not enough memory`.
fn message(lua: &Lua, text: &str) -> Value {
    let bytes = crate::message_text::to_bytes(text);
    let make = || lua.create_string(&bytes).map(Value::String);
    make()
        .or_else(|_| lua.gc_collect().and_then(|()| make()))
        .unwrap_or(Value::Nil)
}

fn table_or_nil(v: &Value, n: usize, fname: &str) -> Result<()> {
    match v {
        Value::Nil | Value::Table(_) => Ok(()),
        other => Err(Error::Argument(format!(
            "bad argument #{n} to '{fname}' (table or nil expected, got {})",
            describe(other)
        ))),
    }
}

/// A search ready to run: what `Do` and `solutions` share (SPEC §15 rule 28: everything is
/// read when the call is made).
struct Prepared {
    machine: Machine,
    host: Rc<LuaHost>,
    /// Where the world goes back when the call is done with it.
    spare: Spare,
}

/// Whether `s` stands for S0 as `read_situation` reads it: `nil`, or a table of raw length 0
/// (whose other keys it does not read).
fn is_s0(s: &Value) -> bool {
    match s {
        Value::Nil => true,
        Value::Table(t) => t.raw_len() == 0,
        _ => false,
    }
}

fn prepare(lua: &Lua, args: &MultiValue, fname: &str) -> Result<Prepared> {
    let shared = shared(lua);
    if shared.axiom_depth.get() > 0 {
        return Err(Error::InsideAxiom);
    }
    let program = arg(args, 0);
    if !matches!(program, Value::Table(_)) {
        return Err(Error::Argument(format!(
            "bad argument #1 to '{fname}' (table expected, got {})",
            describe(&program)
        )));
    }
    let s = arg(args, 1);
    table_or_nil(&s, 2, fname)?;
    let opts = read_opts(lua, &arg(args, 2), fname, 3)?;
    let Value::Table(program_table) = &program else {
        unreachable!("checked above")
    };
    let helpers = shared.helpers(lua)?;
    let found = shared
        .lowerings
        .find(lua, &helpers, program_table, &opts.env)?;
    let (lowered, start) = match found {
        Found::Lowering(mut lowered) => {
            // S0 (`nil` or a list of raw length 0) needs no lowerer to read.
            let start = if is_s0(&s) {
                Vec::new()
            } else {
                let mut lowerer = Lowerer::fixed(lua, &lowered.domain, &mut lowered.interner);
                lowerer.read_situation(&s, "s")?
            };
            (lowered, start)
        }
        Found::Domain(kept) => lower_on_domain(lua, &shared, &program, program_table, &s, kept)?,
        Found::Nothing => lower_afresh(lua, &shared, &program, program_table, &s, &opts.env)?,
    };
    let Lowered {
        program,
        domain,
        interner,
        axioms,
        root,
        frame_size,
        strings,
        spare,
        ..
    } = lowered;
    let world = Rc::new(spare.world(domain, interner));
    let start_node = grow(&world, start);
    let host = Rc::new(LuaHost::new(
        lua,
        axioms,
        opts.env,
        true,
        shared,
        Some(strings),
    )?);
    let limits = Limits {
        max_steps: opts.max_steps,
        max_depth: opts.max_depth,
    };
    let machine = Machine::new(program, world, root, frame_size, start_node, limits);
    Ok(Prepared {
        machine,
        host,
        spare,
    })
}

/// The start situation a lowering read: per action, its id and arguments.
type Start = Vec<(u32, Rc<[Term]>)>;

/// Lowers a call's program and env's domain, in the reference's order (the domain, `s`, the
/// program, the procedure bodies), and keeps the lowering: its domain part (the reads of
/// `read_domain` and of the bodies) apart from its program's, so that a later call with
/// another program can lower only that (`lower_on_domain`).
fn lower_afresh(
    lua: &Lua,
    shared: &Shared,
    program: &Value,
    program_table: &Table,
    s: &Value,
    env: &Table,
) -> Result<(Lowered, Start)> {
    let recording = Recording::start();
    let axioms = lua.create_table().map_err(host)?;
    let mut interner = Interner::default();
    let mut lowerer = Lowerer::new(lua, env.clone(), axioms.clone(), &mut interner, false);
    let bodies = lowerer.read_domain()?;
    let start = unrecorded(|| lowerer.read_situation(s, "s"))?;
    let program_from = recording.mark();
    let (root, frame_size) = lowerer.lower_program(program)?;
    let program_to = recording.mark();
    lowerer.lower_bodies(bodies)?;
    let value_initially = lowerer.take_value_initially();
    let (program_arena, mut domain) = lowerer.into_parts();
    domain.axiom_params = visible_params(lua, &axioms)?;
    let reads = recording.finish();
    let lowered = Lowered::new(
        Rc::new(program_arena),
        Rc::new(domain),
        interner,
        axioms,
        (root, frame_size),
        value_initially,
    );
    if let Some(mut domain_reads) = reads {
        let body_reads = domain_reads.split_off(program_to);
        let program_reads = domain_reads.split_off(program_from);
        domain_reads.extend(body_reads);
        let kept = DomainLowering::new(lua, env.clone(), domain_reads, &lowered)?;
        shared.lowerings.keep_domain(kept.clone());
        shared.lowerings.keep(
            lua,
            program_table.clone(),
            program_reads,
            kept,
            lowered.clone(),
        )?;
    }
    Ok((lowered, start))
}

/// Lowers a call's program on env's kept domain lowering, whose reads are unchanged: `s`, then
/// the program, into arenas that continue its arenas and a copy of its interner, as a fresh
/// lowering would after a domain and bodies that gave no error. Keeps the result with the
/// program's reads.
fn lower_on_domain(
    lua: &Lua,
    shared: &Shared,
    program: &Value,
    program_table: &Table,
    s: &Value,
    kept: Rc<DomainLowering>,
) -> Result<(Lowered, Start)> {
    let recording = Recording::start();
    let mut interner = kept.interner.clone();
    let mut lowerer = Lowerer::on_domain(lua, &kept.domain, &mut interner, kept.program.clone());
    let start = unrecorded(|| lowerer.read_situation(s, "s"))?;
    let (root, frame_size) = lowerer.lower_program(program)?;
    let (program_arena, _) = lowerer.into_parts();
    let reads = recording.finish();
    let lowered = Lowered::new(
        Rc::new(program_arena),
        kept.domain.clone(),
        interner,
        kept.axioms.clone(),
        (root, frame_size),
        kept.value_initially.clone(),
    );
    if let Some(reads) = reads {
        shared
            .lowerings
            .keep(lua, program_table.clone(), reads, kept, lowered.clone())?;
    }
    // The domain holds the table-valued `initially` values as they were when it was lowered.
    Ok((shared.lowerings.reread_values(lua, lowered)?, start))
}

/// Per axiom of the table (index 0 unused), how many arguments it can see
/// (`Domain::axiom_params`): a Lua function's declared parameters unless it is vararg;
/// `u32::MAX` (everything) for anything else.
///
/// On Lua 5.4 the parameters come from `lua_getinfo` (mlua's `Function::info`), which needs
/// no debug library: the embedded states of the CLI and of `golog::Golog` load mlua's safe
/// libraries only.
#[cfg(feature = "lua54")]
fn visible_params(_: &Lua, axioms: &Table) -> Result<Vec<u32>> {
    let mut params = vec![u32::MAX];
    for i in 1..=axioms.raw_len() {
        params.push(match axioms.raw_get::<Value>(i).map_err(host)? {
            Value::Function(f) => {
                let info = f.info();
                if info.is_vararg {
                    u32::MAX
                } else {
                    u32::from(info.num_params)
                }
            }
            _ => u32::MAX,
        });
    }
    Ok(params)
}

/// [`visible_params`] on Lua 5.1 and LuaJIT: Lua 5.1's `lua_getinfo` does not report
/// parameters, and LuaJIT reports them to `debug.getinfo` only, so the helper asks
/// `debug.getinfo` when the state has it.
#[cfg(not(feature = "lua54"))]
fn visible_params(lua: &Lua, axioms: &Table) -> Result<Vec<u32>> {
    let helpers: Table = lua.named_registry_value("golog.helpers").map_err(host)?;
    let helper: mlua::Function = helpers.raw_get("visible_params").map_err(host)?;
    let counts: Vec<i64> = helper
        .call((axioms.clone(), axioms.raw_len()))
        .map_err(host)?;
    let mut params = vec![u32::MAX];
    params.extend(
        counts
            .into_iter()
            .map(|c| u32::try_from(c).unwrap_or(u32::MAX)),
    );
    Ok(params)
}

/// Adds the actions of a given situation to the world's tree; the node they reach.
fn grow(world: &World, actions: Vec<(u32, Rc<[Term]>)>) -> NodeId {
    let mut tree = world.tree.borrow_mut();
    let mut node = ROOT;
    for (action, args) in actions {
        node = tree.child(node, action, &args);
    }
    node
}

fn do_impl(lua: &Lua, args: &MultiValue) -> Result<Vec<Value>> {
    let Prepared {
        mut machine,
        host,
        spare,
    } = prepare(lua, args, "Do")?;
    let shared = shared(lua);
    let world = machine.world().clone();
    let running = Running::start(
        &shared,
        Active {
            world: world.clone(),
            host: host.clone(),
        },
    );
    let (node, failure) = match machine.next_execution(&*host)? {
        Some(node) => (node, false),
        None => (machine.longest(), true),
    };
    let s2 = host.situation_table(lua, &world, node)?;
    // The world goes back for the next call when nothing holds it any more (an axiom
    // cannot keep it: it is held only by this call's search, host and guard).
    drop((running, machine, host));
    if let Ok(world) = Rc::try_unwrap(world) {
        spare.keep(world);
    }
    Ok(vec![Value::Table(s2), Value::Boolean(failure)])
}

fn solutions_impl(lua: &Lua, args: &MultiValue) -> Result<Vec<Value>> {
    // An iterator's world is its own until the iterator goes: it is not handed back.
    let Prepared { machine, host, .. } = prepare(lua, args, "solutions")?;
    let state = std::cell::RefCell::new(Some(machine));
    let step = lua
        // `lost` (api.lua): the wrapper's previous call of this step did not come back, so
        // it raised; unless that call is still running (a call from inside its own search,
        // refused below), the iterator has had an error and gives nil (SPEC §15 rule 28).
        .create_function(move |lua, lost: bool| {
            entry(lua, || {
                let shared = shared(lua);
                if shared.axiom_depth.get() > 0 {
                    return Err(Error::InsideAxiom);
                }
                let mut slot = state.try_borrow_mut().map_err(|_| Error::InsideAxiom)?;
                if lost {
                    *slot = None;
                }
                let Some(machine) = slot.as_mut() else {
                    return Ok(vec![Value::Nil]);
                };
                let world = machine.world().clone();
                let result = {
                    let _running = Running::start(
                        &shared,
                        Active {
                            world: world.clone(),
                            host: host.clone(),
                        },
                    );
                    machine.next_execution(&*host)
                };
                match result {
                    Ok(Some(node)) => match host.situation_table(lua, &world, node) {
                        Ok(s2) => Ok(vec![Value::Table(s2)]),
                        // Memory ran out making the situation: an error, after which the
                        // iterator gives nil (SPEC §15 rule 28).
                        Err(error) => {
                            *slot = None;
                            Err(error)
                        }
                    },
                    Ok(None) => {
                        *slot = None;
                        Ok(vec![Value::Nil])
                    }
                    Err(error) => {
                        *slot = None;
                        Err(error)
                    }
                }
            })
        })
        .map_err(self::host)?;
    Ok(vec![Value::Function(step)])
}

/// The env `holds`/`has_fval` resolve names in when `opts.env` does not say.
fn default_env(lua: &Lua, shared: &Shared) -> Table {
    shared
        .axiom_envs
        .borrow()
        .last()
        .and_then(|env| env.as_deref().cloned())
        .unwrap_or_else(|| lua.globals())
}

/// A world for a helper call on a situation table that no running axiom was handed: the
/// declarations are read as the formula or atom names them.
struct Fresh {
    axioms: Table,
    env: Table,
    interner: Interner,
}

fn fresh(lua: &Lua, env: Table) -> Result<Fresh> {
    Ok(Fresh {
        axioms: lua.create_table().map_err(host)?,
        env,
        interner: Interner::default(),
    })
}

fn holds_impl(lua: &Lua, (f, s, opts): (Value, Value, Value)) -> Result<Value> {
    if f.is_nil() {
        return Err(Error::Argument(
            "bad argument #1 to 'holds' (formula expected, got nil)".into(),
        ));
    }
    table_or_nil(&s, 2, "holds")?;
    let shared = shared(lua);
    let env = helper_env(&opts, "holds", default_env(lua, &shared))?;
    if let Value::Table(t) = &s {
        if let Some((active, node)) = shared.recognized_in(t, &env) {
            let world = &active.world;
            let (program, formula, frame) = {
                let mut interner = world.interner.borrow_mut();
                let mut lowerer = Lowerer::fixed(lua, &world.domain, &mut interner);
                let (formula, frame) = lowerer.condition_public(&f, "formula")?;
                (lowerer.into_parts().0, formula, frame)
            };
            let ctx = Ctx {
                program: &program,
                world,
                host: &*active.host,
            };
            return Ok(Value::Boolean(check(
                formula,
                node,
                &vec![None; frame],
                ctx,
            )?));
        }
    }
    in_fresh_world(
        lua,
        &shared,
        env,
        &s,
        |lowerer| lowerer.condition_public(&f, "formula"),
        |program, world, host, node, (formula, frame)| {
            let ctx = Ctx {
                program,
                world,
                host,
            };
            Ok(Value::Boolean(check(
                formula,
                node,
                &vec![None; frame],
                ctx,
            )?))
        },
    )
}

fn has_fval_impl(lua: &Lua, (atom, s, opts): (Value, Value, Value)) -> Result<Value> {
    let atom = match atom {
        Value::Table(t) => t,
        other => {
            return Err(Error::Argument(format!(
                "bad argument #1 to 'has_fval' (table expected, got {})",
                describe(&other)
            )))
        }
    };
    table_or_nil(&s, 2, "has_fval")?;
    let shared = shared(lua);
    let env = helper_env(&opts, "has_fval", default_env(lua, &shared))?;
    if let Value::Table(t) = &s {
        if let Some((active, node)) = shared.recognized_in(t, &env) {
            let world = &active.world;
            let query = {
                let mut interner = world.interner.borrow_mut();
                match crate::raw_lua::atom_query(lua, &atom, &world.domain, &mut interner) {
                    Some(query) => query,
                    None => atom_query_in(&atom, &world.domain, &mut interner)?,
                }
            };
            return answer(lua, world, &active.host, node, query);
        }
    }
    in_fresh_world(
        lua,
        &shared,
        env,
        &s,
        |lowerer| lowerer.atom_query(&atom),
        |_, world, host, node, query| answer(lua, world, host, node, query),
    )
}

/// A top-level `holds`/`has_fval` (on a situation table no running axiom was handed): reads
/// `s` and what `read` lowers into a fresh world whose declarations are read as they are
/// named, then runs `answer_with` in it while it is the active call, so that helpers called
/// by its axioms find it.
fn in_fresh_world<Q, R>(
    lua: &Lua,
    shared: &Rc<Shared>,
    env: Table,
    s: &Value,
    read: impl FnOnce(&mut Lowerer<'_>) -> Result<Q>,
    answer_with: impl FnOnce(&Program, &World, &LuaHost, NodeId, Q) -> Result<R>,
) -> Result<R> {
    let Fresh {
        axioms,
        env,
        mut interner,
    } = fresh(lua, env)?;
    let mut lowerer = Lowerer::new(lua, env.clone(), axioms.clone(), &mut interner, true);
    let start = lowerer.read_situation(s, "s")?;
    let query = read(&mut lowerer)?;
    let (program, domain) = lowerer.into_parts();
    let world = Rc::new(World::new(Rc::new(domain), interner));
    let node = grow(&world, start);
    let host = Rc::new(LuaHost::new(lua, axioms, env, false, shared.clone(), None)?);
    let _running = Running::start(
        shared,
        Active {
            world: world.clone(),
            host: host.clone(),
        },
    );
    answer_with(&program, &world, &host, node, query)
}

/// `has_fval`'s result: a boolean when no argument is free, else the matching tuples.
fn answer(
    lua: &Lua,
    world: &World,
    host: &LuaHost,
    node: NodeId,
    query: (u32, AtomArgs),
) -> Result<Value> {
    let (fluent, args) = query;
    if let Some(tuple) = args.iter().copied().collect::<Option<Vec<Term>>>() {
        return Ok(Value::Boolean(
            world.fluents.contains(world, host, fluent, node, &tuple)?,
        ));
    }
    let matching = world.fluents.tuples_where(world, host, fluent, node, |t| {
        args.iter()
            .zip(t.iter())
            .all(|(a, b)| a.is_none_or(|a| a == *b))
    })?;
    if matching.is_empty() {
        return Ok(Value::Boolean(false));
    }
    // A new list of new tuple tables (SPEC §10), built raw.
    let list = crate::raw_lua::new_tuple_list(lua, &matching, &world.interner.borrow())
        .map_err(self::host)?;
    Ok(Value::Table(list))
}

type Impl = fn(&Lua, &MultiValue) -> Result<Vec<Value>>;
type HelperImpl = fn(&Lua, (Value, Value, Value)) -> Result<Value>;

/// Builds the module table, sets `package.loaded.golog` and the paper's globals (SPEC §1,
/// §15 rule 31), and returns the module.
pub fn register(lua: &Lua) -> mlua::Result<Table> {
    crate::protected::install(lua)?;
    let raw = lua.create_table()?;
    let searches: [(&str, Impl); 2] = [("Do", do_impl), ("solutions", solutions_impl)];
    for (name, implementation) in searches {
        let function = lua.create_function(move |lua, args: MultiValue| {
            entry(lua, || implementation(lua, &args))
        })?;
        raw.raw_set(name, function)?;
    }
    // The helpers take their three arguments as such (a missing one is nil, extra ones are
    // ignored): no list is made for the arguments or the results of a call.
    let helpers: [(&str, HelperImpl); 2] = [("holds", holds_impl), ("has_fval", has_fval_impl)];
    for (name, implementation) in helpers {
        let function = lua.create_function(move |lua, args: (Value, Value, Value)| {
            entry_one(lua, || implementation(lua, args))
        })?;
        raw.raw_set(name, function)?;
    }
    // On LuaJIT the Lua loop, which the JIT compiles, is faster than a C function (which
    // it cannot compile); benches/README.md, "Where the time goes".
    if !cfg!(feature = "luajit") {
        raw.raw_set("retract_simple", crate::raw_lua::retract_function(lua)?)?;
    }
    let (module, helpers): (Table, Table) = lua.load(WRAPPERS).set_name("=golog").call(raw)?;
    lua.set_named_registry_value("golog.helpers", helpers)?;
    module.raw_set("version", env!("CARGO_PKG_VERSION"))?;
    module.raw_set("backend", "native")?;
    let globals = lua.globals();
    for name in ["Do", "holds", "has_fval", "Set", "Retract", "Member"] {
        globals.raw_set(name, module.raw_get::<Value>(name)?)?;
    }
    let package: Value = globals.raw_get("package")?;
    if let Value::Table(package) = package {
        if let Value::Table(loaded) = package.raw_get::<Value>("loaded")? {
            loaded.raw_set("golog", module.clone())?;
        }
    }
    shared(lua);
    Ok(module)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A state with mlua's safe libraries has no `debug` library (the CLI's, `golog::Golog`'s):
    /// on Lua 5.4 the declared parameters are still known; elsewhere every axiom gets all.
    #[test]
    fn visible_params_without_the_debug_library() -> mlua::Result<()> {
        let lua = Lua::new();
        register(&lua)?;
        assert!(lua.globals().get::<Value>("debug")?.is_nil());
        let axioms: Table = lua
            .load(
                "return {function(n) end, function(n, prev, s) end, function(...) end, print, {}}",
            )
            .eval()?;
        let params = visible_params(&lua, &axioms).map_err(mlua::Error::external)?;
        let all = u32::MAX;
        let expected = if cfg!(feature = "lua54") {
            vec![all, 1, 3, all, all, all]
        } else {
            vec![all; 6]
        };
        assert_eq!(params, expected);
        Ok(())
    }
}
