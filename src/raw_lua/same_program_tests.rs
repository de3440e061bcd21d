//! `same_program` (the lowering cache's test of whether a new program table is a copy of a
//! kept one) on tables made in Lua: copies are, anything that a lowering could read
//! differently is not, and an old program with more keys than a lowering reads is not
//! decided.

use mlua::{Lua, Table};

use super::same_program;

/// `same_program(old, new)` for the two tables the chunk returns.
fn compare(chunk: &str) -> Option<bool> {
    let lua = Lua::new();
    let (old, new): (Table, Table) = lua.load(chunk).eval().expect("chunk");
    same_program(&lua, &old, &new)
}

#[test]
fn a_copy_is_the_same_program() {
    assert_eq!(
        compare("return {{'proc_serve', {'5', 3, true}}}, {{'proc_serve', {'5', 3, true}}}"),
        Some(true)
    );
    assert_eq!(compare("local t = {'open'}; return {t}, {t}"), Some(true));
    assert_eq!(
        compare("local a, b = {'open'}, {'open'}; return {a, {'close'}, a}, {b, {'close'}, b}"),
        Some(true)
    );
    assert_eq!(
        compare("return setmetatable({{'open'}}, {__index = print}), {{'open'}}"),
        Some(true)
    );
}

#[test]
fn other_values_keys_or_kinds_are_not() {
    for chunk in [
        "return {{'open'}}, {{'close'}}",
        "return {{'open'}}, {{'open'}, {'close'}}",
        "return {{'open'}, {'close'}}, {{'open'}}",
        "return {{'open'}}, {{'open'}, x = 1}",
        "return {{'open'}}, {'open'}",
        "return {'open'}, {{'open'}}",
        // Minus zero made at run time: Lua 5.1 folds the constant -0.0 into 0.
        "local zero = 0.0; return {{'up', {0}}}, {{'up', {-zero}}}",
        "local zero = 0.0; return {{'up', {zero}}}, {{'up', {-zero}}}",
        "return {{'up', {0/0}}}, {{'up', {0/0}}}",
        "return {{'f', {print}}}, {{'f', {tostring}}}",
    ] {
        assert_eq!(compare(chunk), Some(false), "{chunk}");
    }
    if cfg!(feature = "lua54") {
        assert_eq!(
            compare("return {{'up', {5}}}, {{'up', {5.0}}}"),
            Some(false)
        );
    }
}

#[test]
fn tables_shared_otherwise_are_not() {
    for chunk in [
        "local a = {'open'}; return {a, {'close'}, a}, {{'open'}, {'close'}, {'open'}}",
        "local a = {'open'}; return {{'open'}, {'close'}, {'open'}}, {a, {'close'}, a}",
        "local a, b = {'open'}, {'close'}; return {a, b}, {a, a}",
    ] {
        assert_eq!(compare(chunk), Some(false), "{chunk}");
    }
}

#[test]
fn an_old_program_with_more_keys_than_a_lowering_reads_is_not_decided() {
    let big = crate::read_log::MAX_READS + 1;
    let chunk = format!(
        "local big = {{}}; for i = 1, {big} do big[i] = i end
         return {{{{'open'}}, x = big}}, {{{{'open'}}, x = big}}"
    );
    assert_eq!(compare(&chunk), None);
    let small = crate::read_log::MAX_READS - 10;
    let chunk = format!(
        "local t = {{}}; for i = 1, {small} do t[i] = i end
         return {{{{'open'}}, x = t}}, {{{{'open'}}, x = t}}"
    );
    assert_eq!(compare(&chunk), Some(true));
}
