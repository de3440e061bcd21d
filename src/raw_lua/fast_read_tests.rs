//! The fast read of a returned `prev` ([`Fast`]: `api.lua`'s `snapshot` and `ours_prefix`)
//! against the C API's alone: the same tuples, the same verdict on whether the value is still
//! ours, for every way an axiom can change its `prev`; and a loop whose answer `fast_prefix`
//! cannot go on from is not believed. Run on whichever Lua the build embeds (the loop is
//! plain Lua; only LuaJIT's backend uses it).

use std::rc::Rc;

use mlua::{Function, Lua, Table, Value};

use super::{flatten, new_list, BadValue, Fast, Given, ReadValue, Room};
use crate::term::{Interner, Term, Tuple};

struct Setup {
    lua: Lua,
    snapshot: Function,
    ours_prefix: Function,
}

fn setup() -> Setup {
    let lua = Lua::new();
    crate::api::register(&lua).expect("register");
    let helpers: Table = lua.named_registry_value("golog.helpers").expect("helpers");
    Setup {
        snapshot: helpers.get("snapshot").expect("snapshot"),
        ours_prefix: helpers.get("ours_prefix").expect("ours_prefix"),
        lua,
    }
}

/// `{0}, {1}, ..., {n - 1}` (integers), or with `arity` 2, `{i, "s"}`.
fn numbered(n: i64, arity: usize, interner: &mut Interner) -> Vec<Tuple> {
    let s = interner.intern(b"s");
    (0..n)
        .map(|i| match arity {
            1 => Rc::from([Term::Int(i)]),
            _ => Rc::from([Term::Int(i), Term::Str(s)]),
        })
        .collect()
}

/// What a read gave, comparable across reads of different lists: each tuple's terms, when
/// the value is still ours the positions in prev of its tables, and whether the tuples are
/// prev's own.
type Outcome = Result<(Vec<Vec<Term>>, Option<Vec<Option<usize>>>, bool), BadValue>;

fn outcome(read: Result<ReadValue, BadValue>, prev_tables: &[usize]) -> Outcome {
    read.map(|r| {
        let tuples = r.tuples.iter().map(|t| t.to_vec()).collect();
        let positions = r.ours.map(|addresses| {
            addresses
                .iter()
                .map(|a| prev_tables.iter().position(|b| a == b))
                .collect()
        });
        (tuples, positions, r.within_prev)
    })
}

fn same(a: &Outcome, b: &Outcome) -> bool {
    match (a, b) {
        (Ok((ta, oa, wa)), Ok((tb, ob, wb))) => {
            oa == ob
                && wa == wb
                && ta.len() == tb.len()
                && ta.iter().zip(tb).all(|(x, y)| {
                    x.len() == y.len() && x.iter().zip(y).all(|(s, t)| s.identical(t))
                })
        }
        (Err(a), Err(b)) => a == b,
        _ => false,
    }
}

/// Hands a new prev of `prev` to the Lua function `change` and reads what it returns, with
/// `loop_` as the fast loop (`None`: the C API alone).
fn read_back(
    s: &Setup,
    prev: &[Tuple],
    arity: usize,
    change: &str,
    loop_: Option<&Function>,
    interner: &mut Interner,
) -> Outcome {
    let (list, ours) = new_list(&s.lua, prev, interner).expect("new_list");
    let snapshot: Table = s
        .snapshot
        .call((list.clone(), prev.len(), arity, Value::Nil))
        .expect("snapshot");
    let change: Function = s.lua.load(change).eval().expect("change compiles");
    let value: Table = change.call(list).expect("change runs");
    let fast = loop_.map(|ours_prefix| Fast {
        ours_prefix,
        snapshot: &snapshot,
    });
    let given = Given {
        ours: &ours,
        tuples: prev,
        fast,
    };
    let read = flatten(
        &s.lua,
        &value,
        arity,
        interner,
        Some(given),
        &|_| None,
        Room::default(),
    )
    .expect("flatten");
    outcome(read, &ours.tuples)
}

const CHANGES: [&str; 16] = [
    "return function(p) return p end",
    "return function(p) table.remove(p, 1); return p end",
    "return function(p) table.remove(p, 5); table.remove(p, 9); return p end",
    "return function(p) p[#p] = nil; return p end",
    "return function(p) p[7][1] = 100; return p end",
    "return function(p) p[1][1] = -0.0; return p end",
    "return function(p) p[3][1] = p[3][1] + 0.0; return p end",
    "return function(p) p[2][1] = 'x'; return p end",
    "return function(p) p[3], p[4] = p[4], p[3]; return p end",
    "return function(p) local n = #p; for i = 1, math.floor(n / 2) do p[i], p[n + 1 - i] = p[n + 1 - i], p[i] end; return p end",
    "return function(p) p[#p + 1] = p[2]; return p end",
    "return function(p) table.insert(p, 6, {50}); return p end",
    "return function(p) p[8].x = true; return p end",
    "return function(p) setmetatable(p[11], {}); return p end",
    "return function(p) p.note = 1; p[0] = {1}; return p end",
    "return function(p) p[4][0] = 'z'; return p end",
];

#[test]
fn the_fast_read_gives_what_the_c_api_gives() {
    let s = setup();
    let mut interner = Interner::default();
    for arity in [1, 2] {
        let prev = numbered(20, arity, &mut interner);
        for change in CHANGES {
            let plain = read_back(&s, &prev, arity, change, None, &mut interner);
            let fast = read_back(
                &s,
                &prev,
                arity,
                change,
                Some(&s.ours_prefix),
                &mut interner,
            );
            assert!(
                same(&plain, &fast),
                "arity {arity}, {change}: the C API read {plain:?}, the fast loop {fast:?}"
            );
        }
    }
}

#[test]
fn a_loop_whose_answer_cannot_be_gone_on_from_is_not_believed() {
    let s = setup();
    let mut interner = Interner::default();
    let prev = numbered(20, 1, &mut interner);
    // Each: the fake loop (what it returns: the position after the last one taken, whether
    // that was the end, the positions passed over), and the change it answers for.
    let cases = [
        // it fails
        ("error('boom')", "return function(p) return p end"),
        // takes more than the value holds, or positions beyond the copy
        (
            "return 21, true, nil",
            "return function(p) table.remove(p, 1); return p end",
        ),
        ("return 30, false, nil", "return function(p) return p end"),
        // positions passed over out of order, not before the position, or not numbers
        ("return 5, false, {3, 2}", "return function(p) return p end"),
        ("return 3, false, {3}", "return function(p) return p end"),
        ("return 4, false, {'a'}", "return function(p) return p end"),
        // goes on from a key that is not there (lua_next would raise)
        (
            "return 4, false, nil",
            "return function(p) p[3] = nil; return p end",
        ),
    ];
    for (fake, change) in cases {
        let loop_: Function = s
            .lua
            .load(format!("return function() {fake} end"))
            .eval()
            .expect("fake compiles");
        let plain = read_back(&s, &prev, 1, change, None, &mut interner);
        let faked = read_back(&s, &prev, 1, change, Some(&loop_), &mut interner);
        assert!(
            same(&plain, &faked),
            "{fake} for {change}: the C API read {plain:?}, with the fake loop {faked:?}"
        );
    }
}
