//! Terms: the Lua strings, numbers and booleans that programs, situations and fluent values
//! hold, kept natively.
//!
//! In: values read by the lowering (strings are interned into [`Interner`]). Out: [`Term`]s
//! that compare and hash as Lua's raw `==` does (`3 == 3.0`, `"3" ~= 3`), order as Lua's `<`
//! does, and remember their number kind so that each one goes back to Lua exactly as given
//! (SPEC §15 rule 14). Invariant: a [`Term`] is never NaN and never names anything but a
//! string of the interner it was made with.

use std::cmp::Ordering;
use std::hash::{Hash, Hasher};
use std::rc::Rc;

use ahash::AHashMap;

/// An interned byte string: an index into the [`Interner`] of the current call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct StrId(pub u32);

/// A term. `Int` and `Num` are the host's integer and float subtypes; they are equal when
/// their values are, as in Lua.
#[derive(Clone, Copy, Debug)]
pub enum Term {
    Bool(bool),
    Int(i64),
    Num(f64),
    Str(StrId),
}

/// 2^63, the first float beyond the i64 range.
pub(crate) const TWO_POW_63: f64 = 9_223_372_036_854_775_808.0;

/// A float with an integral value in i64 range, as that integer.
fn integral(f: f64) -> Option<i64> {
    if f.fract() == 0.0 && (-TWO_POW_63..TWO_POW_63).contains(&f) {
        Some(f as i64)
    } else {
        None
    }
}

impl PartialEq for Term {
    fn eq(&self, other: &Term) -> bool {
        match (*self, *other) {
            (Term::Bool(a), Term::Bool(b)) => a == b,
            (Term::Str(a), Term::Str(b)) => a == b,
            (Term::Int(a), Term::Int(b)) => a == b,
            (Term::Num(a), Term::Num(b)) => a == b,
            (Term::Int(a), Term::Num(b)) | (Term::Num(b), Term::Int(a)) => integral(b) == Some(a),
            _ => false,
        }
    }
}

impl Eq for Term {}

impl Hash for Term {
    fn hash<H: Hasher>(&self, state: &mut H) {
        match *self {
            Term::Bool(b) => (0u8, b).hash(state),
            Term::Str(s) => (1u8, s.0).hash(state),
            Term::Int(i) => (2u8, i).hash(state),
            Term::Num(f) => match integral(f) {
                Some(i) => (2u8, i).hash(state),
                None => (3u8, f.to_bits()).hash(state),
            },
        }
    }
}

impl Term {
    /// The very same value: equal and of the same subtype (`3` and `3.0` are equal terms but
    /// not identical; rule 14 makes each come back as given).
    pub fn identical(&self, other: &Term) -> bool {
        match (*self, *other) {
            (Term::Num(a), Term::Num(b)) => a.to_bits() == b.to_bits(),
            (Term::Int(a), Term::Int(b)) => a == b,
            (Term::Bool(a), Term::Bool(b)) => a == b,
            (Term::Str(a), Term::Str(b)) => a == b,
            _ => false,
        }
    }

    /// Lua's type name of the term, for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Term::Bool(_) => "boolean",
            Term::Int(_) | Term::Num(_) => "number",
            Term::Str(_) => "string",
        }
    }
}

/// Compares an integer with a float exactly, as Lua 5.4 does.
fn cmp_int_float(i: i64, f: f64) -> Ordering {
    if f >= TWO_POW_63 {
        Ordering::Less
    } else if f < -TWO_POW_63 {
        Ordering::Greater
    } else {
        let floor = f.floor();
        match i.cmp(&(floor as i64)) {
            Ordering::Equal if f > floor => Ordering::Less,
            other => other,
        }
    }
}

/// Lua's order of two terms, or the message Lua would give when they cannot be ordered.
pub fn compare(a: Term, b: Term, interner: &Interner) -> Result<Ordering, String> {
    match (a, b) {
        (Term::Int(x), Term::Int(y)) => Ok(x.cmp(&y)),
        (Term::Num(x), Term::Num(y)) => Ok(x.partial_cmp(&y).unwrap_or(Ordering::Equal)),
        (Term::Int(x), Term::Num(y)) => Ok(cmp_int_float(x, y)),
        (Term::Num(x), Term::Int(y)) => Ok(cmp_int_float(y, x).reverse()),
        (Term::Str(x), Term::Str(y)) => Ok(interner.bytes(x).cmp(interner.bytes(y))),
        _ if a.type_name() == b.type_name() => {
            Err(format!("attempt to compare two {} values", a.type_name()))
        }
        _ => Err(format!(
            "attempt to compare {} with {}",
            a.type_name(),
            b.type_name()
        )),
    }
}

/// An atom's arguments as a query gives them (`None` where free): inline for the usual few.
pub type AtomArgs = smallvec::SmallVec<[Option<Term>; 4]>;

/// The hasher state of the maps and sets a call makes: one per thread, copied into each.
/// `ahash::RandomState::new()` takes some 160 instructions, and one paper-elevator `Do`
/// made about twenty maps and sets (the lowering of `s`, fluent cursors, edits).
pub fn hash_state() -> ahash::RandomState {
    thread_local! {
        static STATE: ahash::RandomState = ahash::RandomState::new();
    }
    STATE.with(|state| state.clone())
}

/// Byte strings by id and ids by content. Grows during a call as values bring new strings.
#[derive(Clone)]
pub struct Interner {
    ids: AHashMap<Rc<[u8]>, StrId>,
    strings: Vec<Rc<[u8]>>,
}

impl Default for Interner {
    fn default() -> Interner {
        Interner {
            ids: AHashMap::with_hasher(hash_state()),
            strings: Vec::new(),
        }
    }
}

impl Interner {
    pub fn intern(&mut self, bytes: &[u8]) -> StrId {
        if let Some(&id) = self.ids.get(bytes) {
            return id;
        }
        let id = StrId(self.strings.len() as u32);
        let shared: Rc<[u8]> = Rc::from(bytes);
        self.strings.push(shared.clone());
        self.ids.insert(shared, id);
        id
    }

    /// The id of a string already interned, without adding it.
    pub fn lookup(&self, bytes: &[u8]) -> Option<StrId> {
        self.ids.get(bytes).copied()
    }

    pub fn bytes(&self, id: StrId) -> &[u8] {
        &self.strings[id.0 as usize]
    }

    /// The string as text for messages (lossy for bytes that are not UTF-8).
    /// Makes this interner a copy of `other`, reusing its room.
    pub fn copy_from(&mut self, other: &Interner) {
        self.strings.clone_from(&other.strings);
        (*self.ids).clone_from(&*other.ids);
    }

    /// How many strings are interned (their ids are `0..len`).
    pub fn len(&self) -> usize {
        self.strings.len()
    }

    pub fn is_empty(&self) -> bool {
        self.strings.is_empty()
    }

    /// The bytes of `id`, shared with the interner.
    pub fn shared_bytes(&self, id: StrId) -> Rc<[u8]> {
        self.strings[id.0 as usize].clone()
    }

    /// The string `id` as message text: every byte kept, UTF-8 or not (`message_text`).
    pub fn text(&self, id: StrId) -> String {
        crate::message_text::from_bytes(self.bytes(id))
    }

    /// A term written as Lua's `tostring` would write it (the trace notation, COMPATIBILITY
    /// item 15).
    pub fn show(&self, term: Term) -> String {
        match term {
            Term::Bool(b) => b.to_string(),
            Term::Int(i) => crate::lua_number::integer_text(i),
            Term::Num(f) => crate::lua_number::float_text(f),
            Term::Str(s) => self.text(s),
        }
    }
}

/// A tuple of a fluent's value: shared, never modified.
pub type Tuple = Rc<[Term]>;

/// Whether two tuples hold identical terms (see [`Term::identical`]).
pub fn identical(a: &[Term], b: &[Term]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.identical(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_equal_across_subtypes() {
        assert_eq!(Term::Int(3), Term::Num(3.0));
        assert_ne!(Term::Int(3), Term::Num(3.5));
        let mut interner = Interner::default();
        let three = Term::Str(interner.intern(b"3"));
        assert_ne!(three, Term::Int(3));
        assert_eq!(
            compare(Term::Int(2), Term::Num(2.5), &interner),
            Ok(Ordering::Less)
        );
        assert!(compare(Term::Int(2), three, &interner).is_err());
    }
}
