//! `has_fval`'s atom `{F, {t1, ..., tk}}` (SPEC §10, §15 rule 24): its fluent and its
//! arguments, `None` where free.
//!
//! In: the atom table and a domain (a lowering's, or a running search's). Out: the fluent's
//! id and its `k` arguments, or an error naming `atom[...]`. Invariant: `atom[2]` is read by
//! index; a non-nil element beyond `k` is an error.

use mlua::{Table, Value};

use crate::domain::{Domain, Named};
use crate::error::{Error, Result};
use crate::lua_host::host_error as host;
use crate::term::{AtomArgs, Interner, StrId};

use super::read::{describe, expect_length, integer_value, raw, show_value, to_term};
use super::Lowerer;

/// `has_fval`'s atom against a domain already read (a running search's): the fluent and
/// the arguments, `None` where free (SPEC §10, §15 rule 24).
pub fn atom_query_in(
    atom: &Table,
    domain: &Domain,
    interner: &mut Interner,
) -> Result<(u32, AtomArgs)> {
    let (len, name) = atom_name(atom, interner)?;
    let Some(Named::Fluent(fluent)) = domain.lookup(name) else {
        return Err(unknown_fluent(&interner.text(name)));
    };
    let k = domain.fluents[fluent as usize].arity;
    let args = atom_args(atom, len, k, name, interner)?;
    Ok((fluent, args))
}

pub(super) fn unknown_fluent(name: &str) -> Error {
    Error::at(
        "atom[1]",
        format!("unknown fluent '{name}' (not in D_fluents)"),
    )
}

/// An atom's length (1 or 2) and fluent name.
pub(super) fn atom_name(atom: &Table, interner: &mut Interner) -> Result<(usize, StrId)> {
    let len = expect_length(atom, "atom", 1, 2, "an atom is {F, {args}}")?;
    match raw(atom, 1)? {
        Value::String(s) => Ok((len, interner.intern(&s.as_bytes()))),
        other => Err(Error::at(
            "atom[1]",
            format!("a fluent name must be a string, got {}", describe(&other)),
        )),
    }
}

/// An atom's `k` arguments, `None` where nil (free); a non-nil element beyond `k` is an error.
pub(super) fn atom_args(
    atom: &Table,
    len: usize,
    k: usize,
    name: StrId,
    interner: &mut Interner,
) -> Result<AtomArgs> {
    let args_value = if len == 2 { raw(atom, 2)? } else { Value::Nil };
    let mut args: AtomArgs = smallvec::smallvec![None; k];
    match args_value {
        Value::Nil => {}
        Value::Table(t) => {
            for pair in t.pairs::<Value, Value>() {
                let (key, value) = pair.map_err(host)?;
                if let Some(i) = integer_value(&key) {
                    if i >= 1 && i as usize > k && !value.is_nil() {
                        return Err(Error::at(
                            format!("atom[2][{}]", show_value(&key)),
                            format!("fluent '{}' has arity {k}", interner.text(name)),
                        ));
                    }
                }
            }
            for (i, slot) in args.iter_mut().enumerate() {
                let v = raw(&t, i + 1)?;
                if v.is_nil() {
                    continue;
                }
                match to_term(&v, interner) {
                    Some(term) => *slot = Some(term),
                    None => {
                        return Err(Error::at(
                            format!("atom[2][{}]", i + 1),
                            format!("not a term ({})", describe(&v)),
                        ))
                    }
                }
            }
        }
        other => {
            return Err(Error::at(
                "atom[2]",
                format!("arguments must be a list, got {}", describe(&other)),
            ))
        }
    }
    Ok(args)
}

impl Lowerer<'_> {
    /// The fluent and arguments of a `has_fval` atom (SPEC §10, §15 rule 24): `None` for a
    /// free argument.
    pub fn atom_query(&mut self, atom: &Table) -> Result<(u32, AtomArgs)> {
        let (len, name) = atom_name(atom, self.interner)?;
        let Some(fluent) = self.fluent_named(name)? else {
            return Err(unknown_fluent(&self.name_text(name)));
        };
        let k = self.domain.get().fluents[fluent as usize].arity;
        let args = atom_args(atom, len, k, name, self.interner)?;
        Ok((fluent, args))
    }
}
