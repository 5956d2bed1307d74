//! A logger message as the C string an importer's logger takes, built on a stack buffer (no
//! allocation), for either standard: FMI 2.0 loggers format it with printf, FMI 3.0 ones take
//! plain text.

use core::ffi::CStr;

/// How the importer's logger reads the message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A printf format (FMI 2.0's `fmi2CallbackLogger`): `%` is doubled.
    Printf,
    /// Plain text (FMI 3.0's `fmi3LogMessageCallback`).
    Plain,
}

/// The longest message, in bytes after escaping, that reaches the master; a longer one is cut
/// at a character boundary and ends in "...". Messages are built on a stack buffer so that a
/// warning from a step allocates nothing.
pub const MESSAGE_CAPACITY: usize = 1024;

/// `message` with interior NULs dropped and, for a printf-formatting logger, `%` doubled, cut to
/// fit `buffer` with its terminating NUL; the C string returned lives in `buffer`.
pub fn c_message<'b>(
    message: &str,
    format: Format,
    buffer: &'b mut [u8; MESSAGE_CAPACITY],
) -> &'b CStr {
    let printf = format == Format::Printf;
    const ELLIPSIS: &[u8] = b"...";
    let escaped_len = |c: char| if printf && c == '%' { 2 } else { c.len_utf8() };
    let chars = || message.chars().filter(|&c| c != '\0');
    let room = MESSAGE_CAPACITY - 1; // the terminating NUL
    let fits = chars().map(escaped_len).sum::<usize>() <= room;
    let limit = if fits { room } else { room - ELLIPSIS.len() };
    let mut len = 0;
    for c in chars() {
        let mut utf8 = [0u8; 4];
        let encoded: &[u8] = if printf && c == '%' {
            b"%%"
        } else {
            c.encode_utf8(&mut utf8).as_bytes()
        };
        if len + encoded.len() > limit {
            break;
        }
        if let Some(slot) = buffer.get_mut(len..len + encoded.len()) {
            slot.copy_from_slice(encoded);
            len += encoded.len();
        }
    }
    if !fits {
        if let Some(slot) = buffer.get_mut(len..len + ELLIPSIS.len()) {
            slot.copy_from_slice(ELLIPSIS);
            len += ELLIPSIS.len();
        }
    }
    if let Some(nul) = buffer.get_mut(len) {
        *nul = 0;
    }
    CStr::from_bytes_until_nul(buffer.as_slice()).unwrap_or(c"")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn escaped(message: &str) -> String {
        let mut buffer = [0u8; MESSAGE_CAPACITY];
        c_message(message, Format::Printf, &mut buffer)
            .to_string_lossy()
            .into_owned()
    }

    #[test]
    fn percent_is_doubled_and_nul_dropped() {
        assert_eq!(escaped("100% of u\0_max"), "100%% of u_max");
    }

    #[test]
    fn plain_text_keeps_percent() {
        let mut buffer = [0u8; MESSAGE_CAPACITY];
        let text = c_message("100% of u\0_max", Format::Plain, &mut buffer);
        assert_eq!(text.to_str(), Ok("100% of u_max"));
    }

    #[test]
    fn a_message_that_fits_exactly_is_not_cut() {
        let m = "a".repeat(MESSAGE_CAPACITY - 1);
        assert_eq!(escaped(&m), m);
    }

    #[test]
    fn a_long_message_is_cut_at_a_character_boundary_with_an_ellipsis() {
        let m = "é".repeat(MESSAGE_CAPACITY);
        let e = escaped(&m);
        assert!(e.len() < MESSAGE_CAPACITY, "{}", e.len());
        assert!(e.ends_with("é..."), "{e}");
        let p = "%".repeat(MESSAGE_CAPACITY);
        let e = escaped(&p);
        assert!(e.ends_with("%%..."));
        assert_eq!(e.len(), MESSAGE_CAPACITY - 1);
    }
}
