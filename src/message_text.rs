//! Lua strings inside error messages, byte for byte.
//!
//! In: the bytes of a Lua string (a name, an axiom's error message) that a message quotes.
//! Out: Rust text that stands for exactly those bytes, and, at the API's edge, the bytes of a
//! whole message again. Lua strings are bytes and need not be UTF-8 (a domain written in
//! Latin-1 names a fluent `caf\233`); the reference quotes them as they are, so the message
//! Lua receives must hold the same bytes, not U+FFFD in their place.
//!
//! Invariant: [`to_bytes`]`(&`[`from_bytes`]`(b)) == b` for every `b`, and a message made of
//! Rust literals and `from_bytes` pieces gives back the bytes its pieces stood for. A byte that
//! is not part of valid UTF-8 is written as [`MARK`] followed by the char of the same number
//! (U+0080 to U+00FF), and `MARK` itself as `MARK MARK`. `MARK` is U+FFFF, a noncharacter,
//! which no message of the crate writes itself. Valid UTF-8 without `MARK` (every message
//! of a domain written in ASCII or UTF-8) is copied unchanged.

use std::borrow::Cow;

/// The escape of [`from_bytes`]: U+FFFF, a Unicode noncharacter.
pub const MARK: char = '\u{FFFF}';

/// [`MARK`] in UTF-8.
const MARK_UTF8: [u8; 3] = [0xEF, 0xBF, 0xBF];

fn has_mark(bytes: &[u8]) -> bool {
    bytes.windows(3).any(|w| w == MARK_UTF8)
}

/// Text that stands for `bytes` in a message (see the module's invariant).
pub fn from_bytes(bytes: &[u8]) -> String {
    match std::str::from_utf8(bytes) {
        Ok(text) if !has_mark(bytes) => text.to_owned(),
        _ => escaped(bytes),
    }
}

/// [`from_bytes`] of bytes that are not UTF-8 or hold [`MARK`].
#[cold]
fn escaped(bytes: &[u8]) -> String {
    let mut text = String::with_capacity(bytes.len() + 8);
    for chunk in bytes.utf8_chunks() {
        for c in chunk.valid().chars() {
            if c == MARK {
                text.push(MARK);
            }
            text.push(c);
        }
        for &b in chunk.invalid() {
            text.push(MARK);
            text.push(char::from(b));
        }
    }
    text
}

/// The bytes a message's text stands for: [`from_bytes`]'s escapes undone. Text without
/// [`MARK`] is its own UTF-8, borrowed.
pub fn to_bytes(text: &str) -> Cow<'_, [u8]> {
    let b = text.as_bytes();
    if !has_mark(b) {
        return Cow::Borrowed(b);
    }
    let mut bytes = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(&MARK_UTF8) {
            match b[i + 3..] {
                // MARK MARK: MARK itself.
                [0xEF, 0xBF, 0xBF, ..] => {
                    bytes.extend_from_slice(&MARK_UTF8);
                    i += 6;
                    continue;
                }
                // MARK and U+0080 to U+00FF (C2 80 to C3 BF in UTF-8): that byte.
                [lead @ (0xC2 | 0xC3), next, ..] => {
                    bytes.push(((lead & 0x1F) << 6) | (next & 0x3F));
                    i += 5;
                    continue;
                }
                // A MARK that no escape made (none of the crate's messages writes one).
                _ => {}
            }
        }
        bytes.push(b[i]);
        i += 1;
    }
    Cow::Owned(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn utf8_without_the_mark_is_copied() {
        for text in ["", "turnoff", "caf\u{e9}", "golog: a.Poss(3): no"] {
            assert_eq!(from_bytes(text.as_bytes()), text);
            assert!(matches!(to_bytes(text), Cow::Borrowed(b) if b == text.as_bytes()));
        }
    }

    #[test]
    fn bytes_that_are_not_utf8_come_back() {
        let cases: [&[u8]; 6] = [
            b"caf\xe9",
            b"\xff",
            b"b\xffc\xc3",
            "\u{FFFF}".as_bytes(),
            "\u{FFFF}\u{e9}".as_bytes(),
            b"\xef\xbf\xbf\xe9",
        ];
        for bytes in cases {
            let text = from_bytes(bytes);
            assert_eq!(&*to_bytes(&text), bytes, "{text:?}");
            // Inside a message, between literals.
            let message = format!("golog: D_fluents.{text}: no table named '{text}'");
            let mut expected = b"golog: D_fluents.".to_vec();
            expected.extend_from_slice(bytes);
            expected.extend_from_slice(b": no table named '");
            expected.extend_from_slice(bytes);
            expected.extend_from_slice(b"'");
            assert_eq!(&*to_bytes(&message), &expected[..]);
        }
    }

    proptest! {
        #[test]
        fn any_bytes_round_trip(bytes in proptest::collection::vec(any::<u8>(), 0..64)) {
            let text = from_bytes(&bytes);
            prop_assert_eq!(&*to_bytes(&text), &bytes[..]);
        }

        #[test]
        fn pieces_round_trip(a in proptest::collection::vec(any::<u8>(), 0..16),
                             b in proptest::collection::vec(any::<u8>(), 0..16)) {
            let message = format!("x{}y{}", from_bytes(&a), from_bytes(&b));
            let mut expected = b"x".to_vec();
            expected.extend_from_slice(&a);
            expected.push(b'y');
            expected.extend_from_slice(&b);
            prop_assert_eq!(&*to_bytes(&message), &expected[..]);
        }
    }
}
