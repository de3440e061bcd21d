//! A Lua number written as the host's `tostring` writes it, for the trace notation of the
//! Rust API and for every number an error message names (COMPATIBILITY.md item 15: numbers
//! as `tostring` gives them).
//!
//! In: an `f64` (or an `i64` mlua read). Out: C's `%.14g` of it (Lua's `LUAI_NUMFFORMAT`), with Lua 5.4's `.0` after a
//! float that looks like an integer; NaN as the C library writes it (`-nan` when its sign bit
//! is set) on Lua 5.1 and 5.4, and `nan` on LuaJIT, whose formatter ignores the sign.
//! Invariant: the same text as the embedded Lua's `tostring`, which the tests check.

/// Significant digits of `%.14g`.
const DIGITS: i32 = 14;

/// `tostring(n)` for a float `n` on the Lua this crate is built for.
pub fn float_text(n: f64) -> String {
    if n.is_nan() {
        let negative = n.is_sign_negative() && !cfg!(feature = "luajit");
        return if negative { "-nan" } else { "nan" }.to_string();
    }
    if n.is_infinite() {
        return if n < 0.0 { "-inf" } else { "inf" }.to_string();
    }
    let text = percent_g(n);
    // Lua 5.4 (lobject.c, tostringbuff): a float that reads like an integer gets ".0".
    if cfg!(feature = "lua54") && text.bytes().all(|b| b == b'-' || b.is_ascii_digit()) {
        return text + ".0";
    }
    text
}

/// `tostring(i)` for a number that mlua read as the integer `i`. On Lua 5.4 it is an integer;
/// on Lua 5.1 and LuaJIT every number is a float (mlua reads one with an integral value as an
/// integer), which `tostring` writes as `%.14g`: 1e15 as `1e+15`.
pub fn integer_text(i: i64) -> String {
    if cfg!(feature = "lua54") {
        return i.to_string();
    }
    float_text(i as f64)
}

/// C's `%.14g` of a finite `n`: fixed notation when the exponent of its rounded value is
/// from -4 to 13, scientific otherwise, without trailing zeros.
fn percent_g(n: f64) -> String {
    // Rust's `{:e}` rounds exactly, as glibc's printf does.
    let scientific = format!("{:.*e}", (DIGITS - 1) as usize, n);
    let (mantissa, exponent) = scientific
        .split_once('e')
        .expect("the {:e} format has an exponent");
    let exponent: i32 = exponent.parse().expect("the exponent is an integer");
    if (-4..DIGITS).contains(&exponent) {
        let fixed = format!("{:.*}", (DIGITS - 1 - exponent) as usize, n);
        return without_trailing_zeros(&fixed).to_string();
    }
    let sign = if exponent < 0 { '-' } else { '+' };
    format!(
        "{}e{sign}{:02}",
        without_trailing_zeros(mantissa),
        exponent.abs()
    )
}

/// `text` without the zeros that end its fraction, and without a `.` left bare.
fn without_trailing_zeros(text: &str) -> &str {
    if !text.contains('.') {
        return text;
    }
    text.trim_end_matches('0').trim_end_matches('.')
}

#[cfg(test)]
mod tests {
    use super::float_text;

    /// Floats whose text is decided by every branch: fixed and scientific notation at both
    /// ends of the exponent range, rounding that carries into a new digit, signed zero, the
    /// smallest subnormal, the integers past 2^53.
    const FLOATS: &[f64] = &[
        0.0,
        -0.0,
        1.0,
        -2.0,
        0.1,
        0.30000000000000004,
        1.0 / 3.0,
        123.456,
        1e-4,
        1e-5,
        0.000123456789012345,
        99999999999999.0,
        999999999999999.0,
        99999999999999.5,
        1e13,
        1e14,
        1e15,
        123456789012345678.0,
        9.223_372_036_854_776e18,
        1e300,
        -1e-300,
        5e-324,
        f64::MAX,
        f64::MIN_POSITIVE,
        2.5,
        0.5e-4,
        9.99999999999995e-5,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];

    #[test]
    fn floats_read_as_the_embedded_luas_tostring_writes_them() {
        let lua = mlua::Lua::new();
        let tostring: mlua::Function = lua.globals().get("tostring").expect("tostring");
        let mut checked = 0;
        for &n in FLOATS {
            let lua_text: String = tostring.call(n).expect("tostring of a number");
            assert_eq!(float_text(n), lua_text, "tostring({n:e})");
            checked += 1;
        }
        // The NaNs Lua makes itself (0/0 has its sign bit set on x86-64), and their negation.
        let nans: (f64, f64) = lua.load("local n = 0/0 return n, -n").eval().expect("NaNs");
        for n in [nans.0, nans.1] {
            let lua_text: String = tostring.call(n).expect("tostring of NaN");
            assert_eq!(
                float_text(n),
                lua_text,
                "tostring of a NaN, sign {}",
                n.is_sign_negative()
            );
            checked += 1;
        }
        assert_eq!(checked, FLOATS.len() + 2);
    }

    #[test]
    fn a_sweep_of_floats_reads_as_the_embedded_luas_tostring_writes_them() {
        // Values spread over the whole range, by a fixed linear congruential sequence of bit
        // patterns: every exponent, random mantissas.
        let lua = mlua::Lua::new();
        let tostring: mlua::Function = lua.globals().get("tostring").expect("tostring");
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut checked = 0;
        for _ in 0..20_000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let n = f64::from_bits(state);
            if n.is_nan() {
                continue;
            }
            let lua_text: String = tostring.call(n).expect("tostring of a number");
            assert_eq!(float_text(n), lua_text, "tostring({n:e}), bits {state:#x}");
            checked += 1;
        }
        assert!(checked > 19_000, "only {checked} floats checked");
    }
}
